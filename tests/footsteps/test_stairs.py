"""3D footsteps up the NIST stairs (``../shared/worlds/nist_stairs_120``): five 3 cm boards at a
0.2 m rise, no floor in the model (Gazebo's ground plane, z = 0, in front of them).

The robot is built by hand: the humanoids of ``example-robot-data`` step up at most 0.16 m
(Talos) and 0.14 m (Romeo), and the first tread's top is 0.23 m above the ground (0.24 m in
0.02 m voxels), so the spec steps up to 0.25 m. Stairs need steps as long as a tread is deep
(0.22–0.24 m between sole centres): the default set's 0.3 m and 0.15 m steps do not fit,
so the stair set adds 0.20–0.26 m forward steps.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
import trimesh

from passo.footsteps import (
    FootSpec,
    FootstepPlanner,
    FootstepPlannerParams,
    FootstepSet,
    footstep_set_from_limits,
)
from passo.footsteps.plot import plot_footstep_plan
from passo.progress import set_quiet
from passo.world import FREE, OCCUPIED, load_world
from passo.world.floor_projection import SurfaceBand
from passo.world.mesh_io import load_mesh

set_quiet(True)
VOXEL = 0.02
BAND = SurfaceBand(clearance=0.02, body_height=1.5, max_height=1.5, max_step=0.25)
START, GOAL = (0.0, -0.85, math.pi / 2), (0.0, 0.46, math.pi / 2)  # facing up the stairs (+y)
TREAD_Y = (-0.48, -0.25, -0.02, 0.22, 0.47)  # middles of the five treads' visible parts [m]
TALL = FootSpec(sole_length=0.2, sole_width=0.1, separation=0.2, max_forward=0.3, max_backward=0.1,
                max_inward=0.16, max_outward=0.3, max_turn_in=0.3, max_turn_out=0.3,
                max_step_up=0.25, max_step_down=0.25, name="tall biped")
PARAMS = FootstepPlannerParams(cell_size=0.02, num_angle_bins=16, three_d=True, time_limit=20.0)


@pytest.fixture(scope="module")
def world(nist_stairs_mesh: Path):
    return load_world(nist_stairs_mesh, resolution=VOXEL)


@pytest.fixture(scope="module")
def stairs_map(world):
    return world.floor_map(0.02, surfaces=BAND, margin=0.6)


@pytest.fixture(scope="module")
def mesh(nist_stairs_mesh: Path) -> trimesh.Trimesh:
    return load_mesh(nist_stairs_mesh)


def stair_set(spec: FootSpec) -> FootstepSet:
    base = footstep_set_from_limits(spec)
    extra = [[d, spec.separation, 0.0] for d in (0.2, 0.22, 0.24, 0.26)]
    return FootstepSet(np.concatenate([base.steps, extra]))


def mesh_top(mesh: trimesh.Trimesh, xy: np.ndarray) -> np.ndarray:
    """Highest upward-facing mesh triangle over each point (exact 2-D point-in-triangle and
    its plane's height), else the ground (0). Independent of the voxels and the floor map."""
    tri = mesh.triangles[mesh.face_normals[:, 2] > 1e-6]  # (T, 3, 3)
    a, b, c = (tri[None, :, k, :2] for k in range(3))
    p = np.asarray(xy, dtype=float)[:, None, :]

    def cross(u: np.ndarray, v: np.ndarray) -> np.ndarray:
        return u[..., 0] * v[..., 1] - u[..., 1] * v[..., 0]

    area = cross(b - a, c - a)
    l1, l2 = cross(c - b, p - b) / area, cross(a - c, p - c) / area
    l3 = 1.0 - l1 - l2
    inside = (l1 >= -1e-9) & (l2 >= -1e-9) & (l3 >= -1e-9)
    z = l1 * tri[None, :, 0, 2] + l2 * tri[None, :, 1, 2] + l3 * tri[None, :, 2, 2]
    return np.where(inside, z, 0.0).max(axis=1, initial=0.0)


def sole_points(f, spec: FootSpec, inset: float = 0.0, n: tuple[int, int] = (41, 21)) -> np.ndarray:
    a, b = 0.5 * spec.sole_length - inset, 0.5 * spec.sole_width - inset
    u, v = (g.ravel() for g in np.meshgrid(np.linspace(-a, a, n[0]), np.linspace(-b, b, n[1])))
    c, s = math.cos(f.yaw), math.sin(f.yaw)
    return np.column_stack([f.x + c * u - s * v, f.y + s * u + c * v])


def test_treads_free_at_their_heights(stairs_map, world, mesh) -> None:
    xy = np.array([[x, y] for y in TREAD_Y for x in (-0.4, 0.0, 0.4)])
    iy, ix = stairs_map.world_to_cell(xy).T
    assert (stairs_map.occupancy[iy, ix] == FREE).all()
    h = stairs_map.height[iy, ix].reshape(5, 3)
    assert np.ptp(h, axis=1).max() == 0.0  # each tread level across its width
    np.testing.assert_allclose(np.diff(h[:, 0]), 0.2, atol=1e-9)  # 0.2 m rise
    top = mesh_top(mesh, xy).reshape(5, 3)
    assert ((h - top >= -1e-6) & (h - top < VOXEL + 1e-6)).all()  # the voxel top of the board
    # in front of the stairs: the ground; the global band (default) blocks the lower treads
    assert stairs_map.height_at([[0.0, -0.9]])[0] == 0.0 and not stairs_map.occupied_at([[0.0, -0.9]])[0]
    flat = world.floor_map(0.02, z_band=(0.0, 1.5), margin=0.6)
    assert (flat.occupancy[iy, ix] == OCCUPIED).all()


def test_climbs_the_stairs(stairs_map, mesh, tmp_path: Path) -> None:
    plan = FootstepPlanner(stairs_map, TALL, PARAMS, footstep_set=stair_set(TALL)).plan(START, GOAL)
    assert plan.status in ("exact", "timeout") and plan.found
    feet = plan.footsteps
    assert feet[0].z == 0.0 and feet[-1].z == pytest.approx(stairs_map.height_at([GOAL[:2]])[0])
    assert {round(f.z, 6) for f in feet} >= {0.0, 0.24, 0.44, 0.64, 0.84, 1.04}  # every tread
    for a, b in itertools.pairwise(feet):
        if a.side != b.side:
            assert -TALL.max_step_down - 1e-9 <= b.z - a.z <= TALL.max_step_up + 1e-9
    assert all(a.side != b.side for a, b in itertools.pairwise(feet[1:-1]))  # alternate
    for f in feet:
        # against the height map, densely: flat within the tolerance, z its top
        under = stairs_map.height_at(sole_points(f, TALL))
        assert np.isfinite(under).all() and np.ptp(under) <= PARAMS.flat_tolerance + 1e-12, f
        assert f.z == pytest.approx(under.max())
        # against the mesh: nothing higher under the sole, and the sole rests on one board
        # (up to the voxels: its points a voxel in from the border are on it)
        top_all = mesh_top(mesh, sole_points(f, TALL, n=(21, 11)))
        top_in = mesh_top(mesh, sole_points(f, TALL, inset=VOXEL, n=(21, 11)))
        assert top_all.max() <= f.z + 1e-6, f
        assert np.ptp(top_in) <= 1e-6 and 0.0 <= f.z - top_in.max() < VOXEL + 1e-6, f
    plot_footstep_plan(plan, stairs_map, tmp_path / "stairs.png", start=START, goal=GOAL, title="NIST stairs")
    assert (tmp_path / "stairs.png").stat().st_size > 10_000


@pytest.mark.parametrize("step_up", [0.18, 0.1])
def test_low_step_limit_cannot_climb(stairs_map, step_up: float) -> None:
    spec = replace(TALL, max_step_up=step_up, max_step_down=step_up)
    plan = FootstepPlanner(stairs_map, spec, PARAMS, footstep_set=stair_set(spec)).plan(START, GOAL)
    assert plan.status == "infeasible" and not plan.found
    # two-d mode ignores the heights and walks straight up
    flat = FootstepPlanner(stairs_map, spec, replace(PARAMS, three_d=False, until_first_solution=True),
                           footstep_set=stair_set(spec)).plan(START, GOAL)
    assert flat.found


def _cli(capsys, mesh_path: Path, out: Path, *extra: str) -> tuple[int, str, str]:
    from passo.cli import main

    code = main(["footsteps", "--world", str(mesh_path), "--robot", "passo-mini", "--start", "0,-0.8,1.5708",
                 "--goal", "0,-0.47,1.5708", "-o", str(out), "--3d", "--margin", "0.4", "--cell-size", "0.02",
                 "--angle-bins", "16", "--time-limit", "20", "--no-png", *extra])
    cap = capsys.readouterr()
    return code, cap.out, cap.err


def test_cli_3d_onto_the_first_tread(nist_stairs_mesh: Path, tmp_path: Path, capsys) -> None:
    import json

    out = tmp_path / "up.json"
    code, stdout, _ = _cli(capsys, nist_stairs_mesh, out, "--max-step-height", "0.25")
    assert code == 0, stdout
    steps = json.loads(out.read_text())["footsteps"]
    assert steps[0]["z"] == 0.0 and steps[-1]["z"] == pytest.approx(0.24)
    # the robot's own limit (0.04 m) cannot climb 0.24 m: exit 1, the file says infeasible
    code, stdout, _ = _cli(capsys, nist_stairs_mesh, out)
    assert code == 1 and json.loads(out.read_text())["status"] == "infeasible"


@pytest.mark.parametrize(("extra", "needle"), [(("--margin", "-1"), "--margin"),
                                               (("--max-step-height", "nan"), "--max-step-height"),
                                               (("--flat-tolerance", "0"), "--flat-tolerance")])
def test_cli_bad_3d_options(nist_stairs_mesh: Path, tmp_path: Path, capsys, extra, needle) -> None:
    out = tmp_path / "bad.json"
    code, _, err = _cli(capsys, nist_stairs_mesh, out, *extra)
    assert code == 2 and needle in err and len(err.strip().splitlines()) == 1
    assert not out.exists()
