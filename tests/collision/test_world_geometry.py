"""Occupied voxels from merged boxes, the floor cut, and the coal octree built from them."""

from __future__ import annotations

import coal
import numpy as np
import pytest

from passo.collision.world_geometry import WorldGeometry
from passo.errors import InvalidArgument


def test_boxes_expand_to_grid_voxels():
    # a 0.1 × 0.04 × 0.02 box at the origin corner, resolution 0.02: 5 × 2 × 1 voxels
    wg = WorldGeometry.from_boxes(np.array([[0.05, 0.02, 0.01, 0.1, 0.04, 0.02]]), 0.02)
    assert len(wg) == 10
    assert np.allclose(np.sort(np.unique(wg.centers[:, 0])), [0.01, 0.03, 0.05, 0.07, 0.09])
    assert np.allclose(wg.bounds, [[0, 0, 0], [0.1, 0.04, 0.02]])


def test_overlapping_boxes_do_not_duplicate_voxels():
    b = np.array([[0.02, 0.02, 0.02, 0.04, 0.04, 0.04], [0.02, 0.02, 0.02, 0.04, 0.04, 0.04]])
    assert len(WorldGeometry.from_boxes(b, 0.02)) == 8


def test_above_drops_the_floor():
    wg = WorldGeometry.from_boxes(np.array([[0.1, 0.1, 0.0, 0.2, 0.2, 0.04]]), 0.02)
    kept = wg.above(0.0)
    assert len(kept) == len(wg) // 2
    assert kept.centers[:, 2].min() > 0


def test_octree_collides_exactly_where_voxels_are():
    wg = WorldGeometry.from_boxes(np.array([[0.05, 0.05, 0.05, 0.1, 0.1, 0.1]]), 0.02)
    tree = wg.coal_octree()
    small = coal.Box(0.01, 0.01, 0.01)
    req = coal.CollisionRequest()
    for x, expect in [(0.05, True), (0.099, True), (0.12, False), (-0.03, False)]:
        res = coal.CollisionResult()
        T = coal.Transform3s(np.eye(3), np.array([x, 0.05, 0.05]))
        assert bool(coal.collide(tree, coal.Transform3s(), small, T, req, res)) == expect, x


def test_bad_inputs():
    with pytest.raises(InvalidArgument, match="resolution"):
        WorldGeometry.from_boxes(np.zeros((1, 6)), 0.0)
    with pytest.raises(InvalidArgument, match="World"):
        WorldGeometry.from_world(object())
    with pytest.raises(InvalidArgument, match="finite"):
        WorldGeometry.from_boxes(np.zeros((1, 6)), 0.02).above(float("nan"))
