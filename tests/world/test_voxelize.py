"""Exact surface voxelization: no holes, no voxel the surface does not touch, clear limits."""

from __future__ import annotations

import numpy as np
import pytest
import trimesh

from passo.errors import InvalidArgument, ResourceLimit
from passo.world.voxelize import estimate_voxels, triangle_box_overlap, voxelize_surface

from .conftest import clip_polygon_to_box


def _touching_by_clipping(tri: np.ndarray, r: float) -> set[tuple[int, int, int]]:
    """Every voxel whose box (shrunk by 1e-9 on every side) the triangle, moved 1e-6 voxel against
    its normal, meets: by polygon clipping."""
    t = tri * (1.0 / r)
    n = np.cross(t[1] - t[0], t[2] - t[0])
    if np.linalg.norm(n) > 1e-12:
        t = t - 1e-6 * n / np.linalg.norm(n)
    lo = np.floor(t.min(axis=0)).astype(int)
    hi = np.floor(t.max(axis=0)).astype(int)
    res = set()
    for i in range(lo[0], hi[0] + 1):
        for j in range(lo[1], hi[1] + 1):
            for k in range(lo[2], hi[2] + 1):
                c = np.array([i, j, k], dtype=float)
                if len(clip_polygon_to_box(t, c + 1e-9, c + 1 - 1e-9)):
                    res.add((i, j, k))
    return res


def test_random_triangles_match_independent_clipping() -> None:
    rng = np.random.default_rng(3)
    for _ in range(40):
        tri = rng.uniform(-0.3, 0.3, (3, 3))
        if rng.random() < 0.3:  # axis-aligned, possibly on a voxel face
            tri[:, rng.integers(3)] = rng.choice([0.0, 0.1, rng.uniform(-0.3, 0.3)])
        got = {tuple(v) for v in voxelize_surface(tri[None], 0.1)}
        assert got == _touching_by_clipping(tri, 0.1)


def test_boxes_fill_exactly_their_voxels() -> None:
    from passo.world.builtin import boxes_to_mesh

    mesh = boxes_to_mesh([(-0.1, -0.1, 0.0, 0.0, 0.0, 0.1), (0.2, 0.2, 0.2, 0.3, 0.45, 0.3)])
    got = {tuple(v) for v in voxelize_surface(mesh.triangles, 0.05)}
    want = {(i, j, k) for i in (-2, -1) for j in (-2, -1) for k in (0, 1)}
    want |= {(i, j, k) for i in (4, 5) for j in range(4, 9) for k in (4, 5)}
    assert got == want  # faces on grid lines spill into no neighbour


def test_degenerate_triangles_touch_their_segment() -> None:
    tri = np.array([[[0.01, 0.02, 0.03], [0.51, 0.22, 0.13], [0.51, 0.22, 0.13]]])
    got = {tuple(v) for v in voxelize_surface(tri, 0.1)}
    assert got == _touching_by_clipping(tri[0], 0.1)


def test_no_holes_points_on_every_triangle_fall_in_occupied_voxels() -> None:
    mesh = trimesh.creation.icosphere(subdivisions=3, radius=0.73)
    mesh.apply_transform(trimesh.transformations.random_rotation_matrix(seed=1))
    r = 0.037
    vox = voxelize_surface(mesh.triangles, r)
    pts, _ = trimesh.sample.sample_surface(mesh, 50_000, seed=2)
    pts = np.concatenate([pts, mesh.vertices, mesh.triangles.mean(axis=1)])
    keys = np.floor(pts * (1.0 / r)).astype(np.int64)
    have = {tuple(v) for v in vox}
    assert all(tuple(k) in have for k in keys)


def test_sat_agrees_with_clipping_on_single_boxes() -> None:
    rng = np.random.default_rng(5)
    tris = rng.uniform(-1.5, 1.5, (300, 3, 3))
    centre = np.zeros((300, 3))
    sat = triangle_box_overlap(tris, centre, 0.5)
    clip = np.array([len(clip_polygon_to_box(t, -0.5 * np.ones(3), 0.5 * np.ones(3))) > 0 for t in tris])
    assert sat.any() and (~sat).any()
    np.testing.assert_array_equal(sat, clip)


def test_output_is_sorted_unique() -> None:
    mesh = trimesh.creation.box(extents=(1.0, 0.6, 0.4))
    vox = voxelize_surface(mesh.triangles, 0.1)
    assert len(np.unique(vox, axis=0)) == len(vox)
    assert np.array_equal(np.unique(vox, axis=0), vox)


@pytest.mark.parametrize("r", [0.0, -0.1, float("nan"), float("inf")])
def test_bad_resolution(r: float) -> None:
    with pytest.raises(InvalidArgument, match="resolution"):
        voxelize_surface(np.zeros((1, 3, 3)), r)


def test_nan_vertices() -> None:
    tri = np.array([[[0, 0, 0], [1, 0, 0], [np.nan, 1, 0]]], dtype=float)
    with pytest.raises(InvalidArgument, match="NaN"):
        voxelize_surface(tri, 0.1)


def test_too_fine_resolution_is_estimated_first() -> None:
    mesh = trimesh.creation.box(extents=(10.0, 10.0, 3.0))
    assert estimate_voxels(mesh.triangles, 1e-4) > 1e10
    with pytest.raises(ResourceLimit, match=r"GiB.*coarser --resolution"):
        voxelize_surface(mesh.triangles, 1e-4)


def test_world_beyond_octomap_keys() -> None:
    tri = np.array([[[0, 0, 0], [5000.0, 0, 0], [0, 1, 0]]])
    with pytest.raises(ResourceLimit, match="16-bit keys"):
        voxelize_surface(tri, 0.1, max_bytes=1 << 40)


def test_repeated_and_two_sided_triangles() -> None:
    from passo.world.voxelize import drop_repeated_triangles

    up = np.array([[[0.0, 0.0, 0.0], [0.3, 0.0, 0.0], [0.0, 0.3, 0.0]]])  # normal +z, on z = 0
    down = up[:, ::-1]
    same = up[:, [1, 2, 0]]
    tri, two = drop_repeated_triangles(np.concatenate([up, same, down]))
    assert len(tri) == 1 and two.tolist() == [True]
    tri, two = drop_repeated_triangles(np.concatenate([up, same]))
    assert len(tri) == 1 and two.tolist() == [False]
    # A solid's top face fills the voxel below it; a two-sided sheet the one above (coordToKey).
    assert set(voxelize_surface(up, 0.1)[:, 2]) == {-1}
    assert set(voxelize_surface(down, 0.1)[:, 2]) == {0}
    assert set(voxelize_surface(np.concatenate([up, down]), 0.1)[:, 2]) == {0}
