"""Display helpers: map colours, geometry of markers, ray picking."""

from __future__ import annotations

import numpy as np

from passo.viewer.app import ray_floor_hit
from passo.viewer.displays import floor_map_image, sole_outline
from passo.world.floor_map import FloorMap


def test_map_colours_follow_rviz():
    occ = np.zeros((4, 5), dtype=np.int8)
    occ[0, 0] = 1   # row 0 = lowest y
    occ[3, 4] = -1  # top row
    img = floor_map_image(FloorMap(occ, 0.1))
    # image row 0 is the top of the map (largest y)
    assert tuple(img[3, 0]) == (0, 0, 0)
    assert tuple(img[0, 4]) == (128, 128, 128)
    assert tuple(img[1, 1]) == (255, 255, 255)


def test_distance_shading_only_on_free_cells():
    occ = np.zeros((20, 20), dtype=np.int8)
    occ[10, 10] = 1
    img = floor_map_image(FloorMap(occ, 0.1), show_distance=True)
    assert tuple(img[::-1][10, 10]) == (0, 0, 0)
    near, far = img[::-1][10, 11].astype(int), img[::-1][0, 0].astype(int)
    assert near.sum() < far.sum()  # darker near the obstacle


def test_sole_outline_is_rotated_and_closed():
    sole = np.array([[0.05, 0.02], [-0.05, 0.02], [-0.05, -0.02], [0.05, -0.02]])
    out = sole_outline(1.0, 2.0, 0.0, np.pi / 2, sole)
    assert out.shape == (5, 3)
    np.testing.assert_allclose(out[0], out[-1])
    np.testing.assert_allclose(out[0, :2], [1.0 - 0.02, 2.0 + 0.05], atol=1e-12)


def test_ray_floor_hit():
    hit = ray_floor_hit(np.array([1.0, 2.0, 3.0]), np.array([0.0, 0.0, -1.0]))
    np.testing.assert_allclose(hit, [1, 2, 0])
    assert ray_floor_hit(np.array([0, 0, 1.0]), np.array([1.0, 0, 0])) is None
    assert ray_floor_hit(np.array([0, 0, 1.0]), np.array([0, 0, 1.0])) is None
