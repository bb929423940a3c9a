"""World pictures: the slice grid agrees with octree queries; the PNGs are written."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from passo.world import builtin_world_route
from passo.world.report import _max_pool, octree_slice, write_world_pictures


def test_slice_matches_point_queries(room) -> None:
    z = 0.12
    grid, ext = octree_slice(room, z)
    r = room.resolution
    iy, ix = np.mgrid[0 : grid.shape[0], 0 : grid.shape[1]]
    pts = np.stack([ext[0] + (ix + 0.5) * r, ext[2] + (iy + 0.5) * r, np.full(ix.shape, z)], -1).reshape(-1, 3)
    occ = room.octree.occupancy(pts).reshape(grid.shape)
    np.testing.assert_array_equal(grid == 1, occ == 1)


def test_max_pool_keeps_thin_walls() -> None:
    g = np.full((1000, 1000), -1, dtype=np.int8)
    g[:, 501] = 1
    p = _max_pool(g, max_px=100)
    assert p.shape == (100, 100) and (p[:, 50] == 1).all() and (p == 1).sum() == 100


def test_pictures_written(tmp_path: Path, room) -> None:
    paths = write_world_pictures(room, room.floor_map(0.05), tmp_path, route=builtin_world_route("room"))
    assert [p.name for p in paths] == ["floor_map.png", "octree_slices.png"]
    for p in paths:
        assert p.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and p.stat().st_size > 10_000
