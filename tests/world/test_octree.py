"""OccupancyOctree: .bt round trip, free/unknown semantics, sensor updates, boxes, coarse queries."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from passo.errors import FileMissing, InvalidArgument, OctreeError, UnsupportedFormat
from passo.world import OccupancyOctree, load_world
from passo.world.octree import FREE, OCCUPIED, UNKNOWN


def _all_leaf_labels(o: OccupancyOctree) -> tuple[np.ndarray, np.ndarray]:
    c, s, occ = o.leaves()
    order = np.lexsort((s, c[:, 2], c[:, 1], c[:, 0]))
    return np.concatenate([c[order], s[order, None], occ[order, None]], axis=1), o.occupancy(c)


def test_bt_round_trip_keeps_every_node(tmp_path: Path, room) -> None:
    path = tmp_path / "room.bt"
    room.save(path)
    back = OccupancyOctree.read(path)
    assert back.tree.size() == room.octree.tree.size()
    a, la = _all_leaf_labels(room.octree)
    b, lb = _all_leaf_labels(back)
    np.testing.assert_allclose(a, b)
    np.testing.assert_array_equal(la, lb)
    # Every node, inner ones too: OctoMap's own serialization of both trees is identical.
    assert back.to_bytes() == room.octree.to_bytes()


def test_leaves_from_numpy_match_octomap_iteration(room) -> None:
    from passo.world.octree import _read_leaves

    a = room.octree.leaves()
    b = _read_leaves(room.octree.tree)
    ka = np.lexsort((a[1], a[0][:, 2], a[0][:, 1], a[0][:, 0]))
    kb = np.lexsort((b[1], b[0][:, 2], b[0][:, 1], b[0][:, 0]))
    np.testing.assert_allclose(a[0][ka], b[0][kb])
    np.testing.assert_allclose(a[1][ka], b[1][kb])
    np.testing.assert_array_equal(a[2][ka], b[2][kb])


def test_mark_free_inside_bounds_unknown_outside() -> None:
    w = load_world("corridor", resolution=0.05, mark_free=True)
    w0 = load_world("corridor", resolution=0.05)
    inside_air = np.array([[1.0, 0.4, 0.3], [3.0, 0.6, 0.6]])
    outside = np.array([[1.0, 0.4, 2.0], [-3.0, 0.0, 0.2]])
    wall = np.array([[1.0, -0.05, 0.3]])
    assert (w.octree.occupancy(inside_air) == FREE).all()
    assert (w.octree.occupancy(outside) == UNKNOWN).all()
    assert (w.octree.occupancy(wall) == OCCUPIED).all()
    assert (w0.octree.occupancy(inside_air) == UNKNOWN).all()
    # The same occupied voxels either way.
    np.testing.assert_array_equal(w.octree.occupied_voxels(), w0.octree.occupied_voxels())


def test_point_cloud_clears_the_ray_and_marks_the_hit() -> None:
    o = OccupancyOctree.empty(0.05)
    o.add_box((0.0, 0.0, 0.0), (1.0, 0.05, 0.05))  # an obstacle on the ray, to be seen through
    origin = np.array([-1.0, 0.025, 0.025])
    hit = np.array([[2.0, 0.025, 0.025]])
    for _ in range(20):  # repeated scans: misses outweigh the old hits
        o.insert_point_cloud(hit, origin)
    along = np.stack([np.linspace(-0.9, 1.9, 30), np.full(30, 0.025), np.full(30, 0.025)], axis=1)
    assert (o.occupancy(along) == FREE).all()
    assert o.occupancy(hit)[0] == OCCUPIED
    assert o.occupancy([[2.5, 0.025, 0.025]])[0] == UNKNOWN


def test_add_and_clear_box() -> None:
    o = OccupancyOctree.from_voxels(np.zeros((0, 3), dtype=np.int64), 0.1)
    o.add_box((0.0, 0.0, 0.0), (0.5, 0.3, 0.2))
    pts = np.array([[0.25, 0.15, 0.1], [0.45, 0.25, 0.15]])
    assert (o.occupancy(pts) == OCCUPIED).all()
    _, s = o.occupied_leaves()
    assert np.isclose((s**3).sum(), 0.5 * 0.3 * 0.2)
    o.clear_box((0.0, 0.0, 0.0), (0.3, 0.3, 0.2))
    assert o.occupancy(pts[:1])[0] == FREE
    assert o.occupancy(pts[1:])[0] == OCCUPIED
    with pytest.raises(InvalidArgument, match="exceeds"):
        o.add_box((1, 1, 1), (0, 2, 2))


def test_coarse_depth_queries_match_octomap(room) -> None:
    tree = room.octree.tree
    rng = np.random.default_rng(0)
    pts = rng.uniform(room.bounds[0] - 0.2, room.bounds[1] + 0.2, (400, 3))
    for depth in (16, 15, 13, 11):
        got = room.octree.occupancy(pts, depth=depth)
        for p, g in zip(pts, got, strict=True):
            try:
                node = tree.search(p, depth=depth)
                occ = node.getOccupancy()
                want = OCCUPIED if occ > 0.5 else FREE
            except Exception:  # no node there: unknown
                want = UNKNOWN
            assert g == want, (p, depth)


def test_occupied_centers_at_coarser_depth_cover_every_voxel(room) -> None:
    fine, r = room.octree.occupied_centers()
    coarse, size = room.octree.occupied_centers(depth=14)
    assert np.isclose(size, 4 * r)
    cells = {tuple(k) for k in np.floor(coarse / size).astype(int)}
    assert all(tuple(k) in cells for k in np.floor(fine / size).astype(int))


def test_missing_bt(tmp_path: Path) -> None:
    with pytest.raises(FileMissing, match="not found"):
        OccupancyOctree.read(tmp_path / "nope.bt")


def test_wrong_extension(tmp_path: Path) -> None:
    p = tmp_path / "map.ot"
    p.write_bytes(b"x")
    with pytest.raises(UnsupportedFormat, match=r"\.bt"):
        OccupancyOctree.read(p)


def test_truncated_bt(tmp_path: Path, room) -> None:
    data = room.octree.to_bytes()
    p = tmp_path / "cut.bt"
    p.write_bytes(data[: len(data) * 2 // 3])
    with pytest.raises(OctreeError, match="truncated or corrupt"):
        OccupancyOctree.read(p)
    with pytest.raises(OctreeError, match="truncated or corrupt"):
        load_world(p)


def test_corrupt_bt(tmp_path: Path) -> None:
    p = tmp_path / "bad.bt"
    p.write_bytes(b"# Octomap OcTree binary file\nid OcTree\nsize banana\nres 0.1\ndata\n\x00\x01")
    with pytest.raises(OctreeError, match="corrupt"):
        OccupancyOctree.read(p)
    q = tmp_path / "garbage.bt"
    q.write_bytes(b"\x89PNG not an octree at all")
    with pytest.raises(OctreeError, match="not an OctoMap"):
        OccupancyOctree.read(q)


def test_octomaps_own_tool_reads_our_bt(tmp_path: Path, room) -> None:
    """OctoMap's bt2vrml (shipped with octomap) reads the file and finds every occupied leaf."""
    import re
    import shutil
    import subprocess
    import sys

    tool = Path(sys.executable).parent / "bt2vrml"
    if not tool.exists() and shutil.which("bt2vrml") is None:
        pytest.skip("octomap's bt2vrml is not installed")
    path = tmp_path / "room.bt"
    room.save(path)
    run = subprocess.run([str(tool if tool.exists() else "bt2vrml"), str(path)], capture_output=True,
                         text=True, timeout=60, cwd=tmp_path)
    m = re.search(r"Finished writing (\d+) voxels", run.stdout + run.stderr)
    assert m is not None, run.stdout + run.stderr
    assert int(m.group(1)) == room.octree.stats()["occupied_leaves"]
