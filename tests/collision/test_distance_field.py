"""The distance field is a lower bound of the true distance to the occupied voxels."""

from __future__ import annotations

import numpy as np
import pytest

from passo.collision.distance_field import VoxelDistanceField
from passo.collision.world_geometry import WorldGeometry
from passo.errors import InvalidArgument, ResourceLimit


def _true_distance(points, wg):
    h = wg.resolution / 2
    excess = np.maximum(np.abs(points[:, None, :] - wg.centers[None]) - h, 0)
    return np.sqrt((excess**2).sum(axis=2)).min(axis=1)


@pytest.mark.parametrize("res,max_cell", [(0.05, 0.01), (0.02, 0.01), (0.03, 0.03)])
def test_lower_bound_is_conservative_and_close(res, max_cell):
    boxes = np.array([[0.2, 0.0, 0.1, 0.1, 0.4, 0.2], [-0.3, 0.2, 0.3, 0.2, 0.2, 0.2]])
    wg = WorldGeometry.from_boxes(boxes, res)
    f = VoxelDistanceField(wg, pad=0.15, max_cell=max_cell)
    rng = np.random.default_rng(0)
    pts = rng.uniform([-0.5, -0.3, -0.1], [0.4, 0.4, 0.6], (1500, 3))
    lb = f.lower_bound(pts.T)
    true = _true_distance(pts, wg)
    assert np.all(lb <= true + 1e-6)
    near = true < 0.12
    assert np.all(lb[near] >= true[near] - 2 * np.sqrt(3) * f.cell - 1e-6)


def test_outside_a_cropped_region_counts_as_colliding():
    wg = WorldGeometry.from_boxes(np.array([[0, 0, 0, 0.1, 0.1, 0.1]]), 0.02)
    f = VoxelDistanceField(wg, (np.array([-0.5, -0.5, -0.5]), np.array([0.5, 0.5, 0.5])), pad=0.1)
    assert f.lower_bound(np.array([[3.0], [0.0], [0.0]]))[0] == -np.inf
    g = VoxelDistanceField(wg, pad=0.1)  # whole world: far points are at least pad away
    assert g.lower_bound(np.array([[3.0], [0.0], [0.0]]))[0] > 0


def test_bad_inputs():
    wg = WorldGeometry.from_boxes(np.array([[0, 0, 0, 40, 40, 4]]), 0.5)
    with pytest.raises(ResourceLimit, match="region"):
        VoxelDistanceField(wg, max_cell=0.01)
    with pytest.raises(InvalidArgument):
        VoxelDistanceField(wg, pad=0)
