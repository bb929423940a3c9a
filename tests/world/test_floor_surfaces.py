"""Standing surfaces: a band above each cell's own surface (stairs, platforms) vs the global band."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import trimesh
from hypothesis import example, given, settings
from hypothesis import strategies as st

from passo.errors import InvalidArgument
from passo.world import FREE, OCCUPIED, OccupancyOctree, World, load_world
from passo.world.floor_projection import SurfaceBand, project_floor

BAND = SurfaceBand(clearance=0.02, body_height=1.5, max_height=1.0)
# name: (x0, x1, z0, z1) of boxes spanning y ∈ [0, 1]; no floor in the model (ground z = 0).
BOXES = {
    "platform": (0.5, 1.0, 0.0, 0.15),  # free on top at 0.15
    "wall": (1.5, 1.6, 0.0, 2.0),  # its top is above max_height: an obstacle
    "shelf": (2.0, 2.5, 1.2, 1.25),  # floating inside the body band above the floor: blocks it
    "slab": (3.0, 3.5, 2.0, 2.05),  # above the body band: the floor under it is free
}


@pytest.fixture(scope="module")
def scene(tmp_path_factory: pytest.TempPathFactory) -> World:
    parts = []
    for x0, x1, z0, z1 in BOXES.values():
        b = trimesh.creation.box(extents=(x1 - x0, 1.0, z1 - z0))
        b.apply_translation(((x0 + x1) / 2, 0.5, (z0 + z1) / 2))
        parts.append(b)
    path = Path(tmp_path_factory.mktemp("surfaces")) / "scene.obj"
    trimesh.util.concatenate(parts).export(path)
    return load_world(path, resolution=0.05, fill=True)


def _cell(fm, x: float, y: float = 0.5) -> tuple[int, float]:
    iy, ix = fm.world_to_cell([x, y])
    return int(fm.occupancy[iy, ix]), float(fm.height[iy, ix])


def test_tops_free_at_their_height_obstacles_in_the_band_occupied(scene: World) -> None:
    fm = scene.floor_map(0.05, surfaces=BAND, margin=0.3)
    assert not scene.has_floor and scene.floor_z == 0.0
    assert _cell(fm, 0.3) == (FREE, 0.0)  # the margin: ground
    assert _cell(fm, 0.75) == (FREE, pytest.approx(0.15))  # platform top
    assert _cell(fm, 1.55)[0] == OCCUPIED  # wall
    assert _cell(fm, 2.25)[0] == OCCUPIED  # floor under the shelf
    assert _cell(fm, 3.25) == (FREE, 0.0)  # floor under the high slab
    assert _cell(fm, 1.25) == (FREE, 0.0)


def test_occupied_exactly_where_something_is_in_the_cells_band(scene: World) -> None:
    """Independent check: every cell's band against the boxes themselves."""
    fm = scene.floor_map(0.05, surfaces=BAND, margin=0.3)
    h, w = fm.shape
    centres = fm.cell_to_world(np.stack(np.mgrid[0:h, 0:w], -1).reshape(-1, 2)).reshape(h, w, 2)
    inner = (centres[..., 1] > 0.05) & (centres[..., 1] < 0.95)  # away from the y faces
    for x0, x1, z0, z1 in BOXES.values():
        col = inner & (centres[..., 0] > x0) & (centres[..., 0] < x1)
        hh = fm.height[col]
        in_band = (z1 > hh + BAND.clearance) & (z0 < hh + BAND.body_height)
        assert ((fm.occupancy[col] == OCCUPIED) == in_band).all()


def test_global_band_unchanged_by_default(scene: World) -> None:
    """Without ``surfaces`` the platform lies in the (0, 0.4) band: occupied, as before."""
    fm = scene.floor_map(0.05)
    assert _cell(fm, 0.75)[0] == OCCUPIED and _cell(fm, 3.25) == (FREE, 0.0)
    assert fm.shape == scene.floor_map(0.05, margin=0.0).shape


@pytest.mark.parametrize("kwargs", [{"clearance": -0.1}, {"body_height": float("nan")},
                                    {"clearance": 0.5, "body_height": 0.4}])
def test_bad_surface_band(kwargs: dict[str, float]) -> None:
    with pytest.raises(InvalidArgument, match="surface band"):
        SurfaceBand(**kwargs)


def test_bad_margin(scene: World) -> None:
    with pytest.raises(InvalidArgument, match="margin"):
        scene.floor_map(0.05, margin=-1.0)


def _brute(solid: np.ndarray, v: float, band: SurfaceBand, f: int) -> tuple[np.ndarray, np.ndarray]:
    """Expected heights and blocked cells of a dense voxel grid ``solid[ix, iy, iz]`` (z from 0)
    on cells of ``f × f`` voxels (``f`` odd), cell by cell: the height is the highest top with
    nothing on it, up to ``max_height``, of the voxel column under the cell centre; the cell is
    blocked when a voxel of its footprint lies in the band above that height."""
    nx, ny, nz = solid.shape[0] // f, solid.shape[1] // f, solid.shape[2]
    height = np.zeros((ny, nx))
    blocked = np.zeros((ny, nx), dtype=bool)
    z_lo, z_hi = np.arange(nz) * v, np.arange(1, nz + 1) * v
    for ix in range(nx):
        for iy in range(ny):
            col = solid[f * ix + f // 2, f * iy + f // 2]
            tops = [(k + 1) * v for k in range(nz) if col[k] and (k + 1 == nz or not col[k + 1])]
            h = max([t for t in tops if t <= band.max_height + 1e-9], default=0.0)
            height[iy, ix] = h
            foot = solid[f * ix:f * ix + f, f * iy:f * iy + f].any(axis=(0, 1))
            in_band = (z_hi > h + band.clearance + 1e-9) & (z_lo < h + band.body_height - 1e-9)
            blocked[iy, ix] = bool((foot & in_band).any())
    if band.max_step is not None:  # both sides of a height jump
        for ix in range(nx):
            for iy in range(ny):
                for jx, jy in ((ix + 1, iy), (ix - 1, iy), (ix, iy + 1), (ix, iy - 1)):
                    if 0 <= jx < nx and 0 <= jy < ny and abs(height[iy, ix] - height[jy, jx]) > band.max_step + 1e-9:
                        blocked[iy, ix] = True
    return height, blocked


@settings(max_examples=30, deadline=None)
@given(st.lists(st.tuples(st.integers(0, 14), st.integers(1, 5), st.integers(0, 8), st.integers(1, 4),
                          st.integers(0, 14), st.integers(1, 6)), min_size=1, max_size=6),
       st.sampled_from([SurfaceBand(0.05, 0.3, 0.4), SurfaceBand(0.0, 0.2, 0.6, None), SurfaceBand(0.1, 0.5, 0.25),
                        SurfaceBand(0.02, 0.3, 0.6, 0.1)]),
       st.sampled_from([1, 3]))
@example([(0, 3, 0, 3, 0, 2), (2, 1, 0, 3, 0, 3)], SurfaceBand(0.05, 0.3, 0.4, None), 3)  # a voxel-high bump
@example([(0, 3, 0, 3, 0, 2), (2, 1, 0, 3, 0, 4)], SurfaceBand(0.05, 0.3, 0.4, None), 3)  # two: blocks
def test_surfaces_match_brute_force(boxes: list[tuple[int, ...]], band: SurfaceBand, f: int) -> None:
    """Random boxes of voxels (pruned into larger octree leaves) against a per-cell brute force,
    on cells of one voxel and of 3 × 3 voxels (where the clearance decides partial overlaps)."""
    v = 0.05
    solid = np.zeros((15, 9, 22), dtype=bool)
    for x, dx, y, dy, z, dz in boxes:
        solid[x:x + dx, y:y + dy, z:z + dz] = True
    oct_ = OccupancyOctree.from_voxels(np.argwhere(solid), v)
    c, s, o = oct_.leaves()
    fm = project_floor(c, s, o, resolution=f * v, xy_bounds=np.array([[0.0, 0.0], [15 * v, 9 * v]]),
                       z_band=(0.0, 0.4), ground_z=0.0, surfaces=band)
    height, blocked = _brute(solid, v, band, f)
    np.testing.assert_allclose(fm.height, height, atol=1e-9)
    np.testing.assert_array_equal(fm.occupancy == OCCUPIED, blocked)
    assert ((fm.occupancy == FREE) == ~blocked).all()


def test_known_free_space_gives_the_same_map_inside_the_bounds(tmp_path: Path, scene: World) -> None:
    """With ``mark_free`` the bands must be known free: inside the bounds they are."""
    known = load_world(Path(scene.source), resolution=0.05, fill=True, mark_free=True)
    a = scene.floor_map(0.05, surfaces=BAND)
    b = known.floor_map(0.05, surfaces=BAND)
    assert a.shape == b.shape and (b.occupancy != -1).all()
    np.testing.assert_array_equal(a.occupancy, b.occupancy)
    np.testing.assert_array_equal(a.height, b.height)
    c = known.floor_map(0.05, surfaces=BAND, margin=0.2)  # outside the known box: unknown
    assert (c.occupancy[:, :4] == -1).all()
