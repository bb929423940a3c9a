"""The world mesh in MuJoCo as convex pieces, for any mesh a voxelizer accepts
(``passo.simulation.mesh_pieces``): degenerate, flat, open and tiny pieces, and a real building
(Willow Garage's collision mesh, where the import used to die in Qhull)."""

from __future__ import annotations

from pathlib import Path
from types import SimpleNamespace

import mujoco
import numpy as np
import pytest
import trimesh
from scipy.spatial import ConvexHull

from passo.simulation import SimulationParams
from passo.simulation.mesh_pieces import convex_pieces, split_triangles
from passo.simulation.model import build_sim_model


def _inside_any(points: np.ndarray, pieces: list[np.ndarray], tol: float) -> np.ndarray:
    """Per point: is it within ``tol`` of some piece's hull (by its worst face plane)?"""
    hit = np.zeros(len(points), dtype=bool)
    for pts in pieces:
        eq = ConvexHull(pts).equations
        hit |= (points @ eq[:, :3].T + eq[:, 3]).max(axis=1) <= tol
    return hit


def _area(tri: np.ndarray) -> float:
    return float(0.5 * np.linalg.norm(np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]), axis=1).sum())


def test_split_triangles_keeps_area_and_sides() -> None:
    rng = np.random.default_rng(3)
    tri = rng.uniform(-1.0, 1.0, size=(200, 3, 3))
    tri[:5, :, 0] = 0.25  # in the plane
    tri[5:10, 0, 0] = 0.25  # one vertex on it
    label = np.arange(len(tri))
    out, lab = split_triangles(tri, label, 0, 0.25)
    assert _area(out) == pytest.approx(_area(tri), rel=1e-12)
    for k in range(len(tri)):  # each triangle's pieces have its area
        assert _area(out[lab == k]) == pytest.approx(_area(tri[k : k + 1]), rel=1e-9, abs=1e-14)
    d = out[:, :, 0] - 0.25
    assert np.all((d.max(axis=1) <= 1e-12) | (d.min(axis=1) >= -1e-12))
    n_in = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    n_out = np.cross(out[:, 1] - out[:, 0], out[:, 2] - out[:, 0])
    assert np.all(np.einsum("ij,ij->i", n_out, n_in[lab]) > 0)  # orientation kept


def _messy_world() -> trimesh.Trimesh:
    """What real building meshes hold: a wall as one open quad, a needle, a collinear triangle,
    a lone triangle, an open box (no lid), a tiny cube and a thin plate."""
    v = np.array([[0.5, -0.5, 0.0], [0.5, 0.5, 0.0], [0.5, 0.5, 1.0], [0.5, -0.5, 1.0]])
    wall = trimesh.Trimesh(v, [[0, 1, 2], [0, 2, 3]], process=False)
    needle = trimesh.Trimesh([[0, 0.3, 0.5], [0.2, 0.3, 0.5], [0.2, 0.30001, 0.5]], [[0, 1, 2]], process=False)
    collinear = trimesh.Trimesh([[0, -0.3, 0.4], [0.1, -0.3, 0.4], [0.2, -0.3, 0.4]], [[0, 1, 2]], process=False)
    lone = trimesh.Trimesh([[-0.5, 0, 0.2], [-0.4, 0, 0.2], [-0.5, 0.1, 0.3]], [[0, 1, 2]], process=False)
    box = trimesh.creation.box(extents=[0.3, 0.3, 0.3])
    open_box = trimesh.Trimesh(np.asarray(box.vertices) + np.array([-0.6, -0.6, 0.15]), box.faces[box.face_normals[:, 2] < 0.5])
    assert not open_box.is_watertight  # no lid
    tiny = trimesh.creation.box(extents=[1e-3, 1e-3, 1e-3])
    tiny.apply_translation([0.0, 0.6, 0.3])
    plate = trimesh.creation.box(extents=[0.4, 0.4, 1e-6])
    plate.apply_translation([-0.2, 0.2, 0.6])
    return trimesh.util.concatenate([wall, needle, collinear, lone, open_box, tiny, plate])


def test_messy_pieces_are_kept_or_counted(testbot: SimpleNamespace) -> None:
    mesh = _messy_world()
    stats = convex_pieces(mesh)
    assert stats.skipped == 2  # the needle and the collinear triangle have no area
    assert stats.thickened >= 3  # the wall, the lone triangle, the plate
    assert stats.clipped >= 4  # the open box (not flat, not closed), cut into cells
    # every triangle with an area is inside the pieces: sample points on the surface
    rng = np.random.default_rng(0)
    tri = mesh.triangles
    area = np.linalg.norm(np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]), axis=1)
    tri = tri[area > 1e-5]  # not the needle's
    u, w = rng.random((2, len(tri), 20))
    flip = u + w > 1
    u, w = np.where(flip, 1 - u, u), np.where(flip, 1 - w, w)
    pts = (tri[:, None, 0] + u[..., None] * (tri[:, None, 1] - tri[:, None, 0])
           + w[..., None] * (tri[:, None, 2] - tri[:, None, 0])).reshape(-1, 3)
    assert _inside_any(pts, stats.pieces, 1e-6).all()
    world = SimpleNamespace(resolution=0.02, mesh=mesh)
    sim = build_sim_model(testbot, world, SimulationParams(obstacles="mesh"))
    assert sim.world_info["count"] >= 5 and sim.world_info["skipped_degenerate"] == stats.skipped
    m, d = sim.model, mujoco.MjData(sim.model)
    mujoco.mj_forward(m, d)
    hits = [mujoco.mj_ray(m, d, np.array([0.0, y, 0.5]), np.array([1.0, 0.0, 0.0]), None, 1, -1,
                          np.zeros(1, np.int32)) for y in (-0.4, 0.0, 0.4)]
    assert hits == pytest.approx([0.5 - 0.005] * 3, abs=1e-6)  # the open quad wall, 1 cm thick


def test_a_flat_wall_with_a_door_keeps_its_door_open() -> None:
    """One flat open component (a wall 4 m long, 2.5 m high with a 0.9 × 2 m door), triangulated
    as exporters do: a few convex parts, none over the door."""
    outline = [(0, 0), (1.5, 0), (1.5, 2.0), (2.4, 2.0), (2.4, 0), (4.0, 0), (4.0, 2.5), (0, 2.5)]
    xz = np.array(outline, dtype=float)
    faces = np.array([[0, 1, 2], [0, 2, 7], [2, 3, 7], [3, 6, 7], [3, 4, 5], [3, 5, 6]])
    wall = trimesh.Trimesh(np.column_stack([xz[:, 0], np.zeros(len(xz)), xz[:, 1]]), faces, process=False)
    assert len(wall.split(only_watertight=False, repair=False)) == 1
    stats = convex_pieces(wall)
    assert stats.flat_parts <= 4 and stats.whole == stats.clipped == 0
    door = np.array([[x, 0.0, z] for x in np.linspace(1.55, 2.35, 9) for z in np.linspace(0.05, 1.95, 9)])
    assert not _inside_any(door, stats.pieces, 1e-6).any()
    beside = np.array([[x, 0.0, z] for x in (0.5, 1.45, 2.45, 3.5) for z in (0.5, 1.5, 2.2)])
    assert _inside_any(beside, stats.pieces, 1e-6).all()


def test_a_finely_meshed_flat_platform_with_a_hole_goes_to_cells() -> None:
    """A flat component of thousands of faces (beyond the greedy merge) is clipped into cells,
    each a thin piece; the hole in its middle stays open."""
    n, size = 40, 0.1  # 4 m × 4 m in 0.1 m squares, a 1.2 m square hole in the middle
    quads = [(i, j) for i in range(n) for j in range(n) if not (14 <= i < 26 and 14 <= j < 26)]

    def idx(i: int, j: int) -> int:
        return i * (n + 1) + j

    xy = np.array([(i * size, j * size) for i in range(n + 1) for j in range(n + 1)]) - 2.0
    faces = [f for i, j in quads for f in ((idx(i, j), idx(i + 1, j), idx(i + 1, j + 1)),
                                           (idx(i, j), idx(i + 1, j + 1), idx(i, j + 1)))]
    plate = trimesh.Trimesh(np.column_stack([xy, np.full(len(xy), 0.3)]), faces)
    assert len(plate.faces) > 1000 and len(plate.split(only_watertight=False, repair=False)) == 1
    stats = convex_pieces(plate)
    assert stats.clipped > 100 and stats.thickened == stats.clipped and stats.flat_parts == 0
    assert not _inside_any(np.array([[0.0, 0.0, 0.3], [0.3, -0.3, 0.3]]), stats.pieces, 1e-6).any()
    assert _inside_any(np.array([[1.5, 1.5, 0.3], [-1.5, 0.0, 0.3]]), stats.pieces, 1e-6).all()


def test_region_keeps_only_what_reaches_into_it() -> None:
    long_wall = trimesh.creation.box(extents=[20.0, 0.1, 2.0])  # one convex solid: kept whole
    far = trimesh.creation.box(extents=[0.5, 0.5, 0.5])
    far.apply_translation([0.0, 8.0, 0.25])
    ell_xy = np.array([[0, 0], [10, 0], [10, 0.1], [0.1, 0.1], [0.1, 10], [0, 10]], dtype=float)
    corner = trimesh.creation.extrude_triangulation(
        ell_xy, np.array([[0, 1, 2], [0, 2, 3], [0, 3, 4], [0, 4, 5]]), 1.0)  # one non-convex solid
    corner.apply_translation([-0.5, -2.0, 0.0])
    assert corner.is_watertight and len(corner.split(only_watertight=False)) == 1
    region = np.array([[-1.0, -3.0], [1.0, 1.0]])
    stats = convex_pieces(trimesh.util.concatenate([long_wall, far, corner]), region=region)
    pts = np.vstack(stats.pieces)
    assert stats.whole == 1 and pts[:, 1].max() < 8.0 - 0.25  # the far box is left out
    clipped = [p for p in stats.pieces if np.ptp(p[:, 0]) < 19.0]
    assert clipped and np.vstack(clipped)[:, 0].min() >= -1.0 - 1e-9
    assert np.vstack(clipped)[:, 0].max() <= 1.0 + 1e-9  # cut at the region's border


@pytest.mark.shared_worlds
def test_willow_garage_imports_and_the_robot_stands(shared_worlds: Path, mini) -> None:
    """The thesis' building: the import runs (Qhull used to stop it on a flat piece), its walls
    are there where the octree has them, and passo-mini stands at the first office's door."""
    from passo.simulation import simulate_trajectory
    from passo.simulation.scenarios import standing
    from passo.world import load_world

    world = load_world(shared_worlds / "willowgarage" / "meshes" / "willowgarage_collision.dae",
                       resolution=0.05)
    region = np.array([[14.0, 1.5], [22.0, 3.5]])  # the route 15,2.5 → 21,2.5 with 1 m margin
    stats = convex_pieces(world.mesh, region=region)
    assert stats.thickened > 0 and len(stats.pieces) > 20
    c, size = world.occupied_centers()
    inner = np.all((c[:, :2] > region[0] + 0.3) & (c[:, :2] < region[1] - 0.3), axis=1) & (c[:, 2] > 0.2)
    assert inner.sum() > 100
    tol = float(np.sqrt(3) / 2 * size) + 0.005  # a voxel's centre is this close to its surface
    assert _inside_any(c[inner], stats.pieces, tol).all()  # every occupied voxel has its piece
    traj = standing(mini, 1.0)
    traj.base[:, 0] += 15.0
    traj.base[:, 1] += 2.5
    res, sim = simulate_trajectory(mini, traj, SimulationParams(keyframes=0, hold_time=0.0, settle_time=0.0),
                                   world=world)
    assert sim.world_info["obstacles"] == "mesh" and sim.world_info["count"] > 20
    assert not res.fell and res.max_tilt_rad < 0.02
