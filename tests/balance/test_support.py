"""Support polygon (convex hull of the soles in contact) and signed distance to its border."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from matplotlib.path import Path

from passo.balance import (
    signed_distance,
    sole_polygon_from_pose,
    sole_polygons_world,
    support_polygon,
    zmp_multibody,
)
from passo.errors import InvalidArgument

SOLE = np.array([[0.05, 0.03], [-0.05, 0.03], [-0.05, -0.03], [0.05, -0.03]])


def _area(poly: np.ndarray) -> float:
    x, y = poly[:, 0], poly[:, 1]
    return 0.5 * float(x @ np.roll(y, -1) - y @ np.roll(x, -1))


def _segment_distance(p: np.ndarray, poly: np.ndarray) -> float:
    best = np.inf
    for a, b in zip(poly, np.roll(poly, -1, axis=0)):
        t = np.clip((p - a) @ (b - a) / ((b - a) @ (b - a)), 0, 1)
        best = min(best, float(np.linalg.norm(p - (a + t * (b - a)))))
    return best


def test_double_support_hull():
    left = sole_polygon_from_pose(SOLE, (0.0, 0.05, 0.0))
    right = sole_polygon_from_pose(SOLE, (0.1, -0.05, 0.0))
    hull = support_polygon({"left": left, "right": right})
    assert _area(hull) > 0  # counter-clockwise
    assert len(hull) == 6
    assert np.isclose(_area(hull), 0.2 * 0.16 - 2 * 0.5 * 0.1 * 0.1)  # box minus two corners
    inside = Path(np.vstack([hull, hull[:1]]))
    assert inside.contains_points(
        np.vstack([left, right]) * 0.999 + 0.001 * hull.mean(axis=0)
    ).all()
    assert np.isclose(_area(support_polygon([left])), 0.1 * 0.06)


def test_any_number_of_feet():
    feet = [
        sole_polygon_from_pose(SOLE, (np.cos(a), np.sin(a), a))
        for a in np.linspace(0, 2 * np.pi, 5)[:-1]
    ]
    hull = support_polygon(feet)
    assert _area(hull) > 1.9  # the four feet span a square of diagonal 2
    assert signed_distance([0.0, 0.0], hull) > 0.7


@settings(max_examples=25, deadline=None)
@given(seed=st.integers(0, 2**31 - 1))
def test_signed_distance_matches_brute_force(seed):
    rng = np.random.default_rng(seed)
    hull = support_polygon(rng.uniform(-1, 1, size=(12, 2)))
    pts = rng.uniform(-1.5, 1.5, size=(50, 2))
    sd = signed_distance(pts, hull)
    path = Path(np.vstack([hull, hull[:1]]))
    inside = path.contains_points(pts)
    for p, d, ins in zip(pts, sd, inside):
        ref = _segment_distance(p, hull)
        assert np.isclose(abs(d), ref, atol=1e-12)
        if ref > 1e-9:
            assert (d > 0) == ins


@settings(max_examples=25, deadline=None)
@given(seed=st.integers(0, 2**31 - 1), n_feet=st.integers(1, 4))
def test_hull_holds_every_sole_corner(seed, n_feet):
    rng = np.random.default_rng(seed)
    feet = [
        sole_polygon_from_pose(SOLE, (*rng.uniform(-0.3, 0.3, 2), rng.uniform(-np.pi, np.pi)))
        for _ in range(n_feet)
    ]
    hull = support_polygon(feet)
    assert _area(hull) > 0
    corners = np.vstack(feet)
    assert np.all(signed_distance(corners, hull) >= -1e-12)
    # the same polygon clockwise gives the same distances
    pts = rng.uniform(-0.5, 0.5, size=(20, 2))
    np.testing.assert_allclose(
        signed_distance(pts, hull[::-1]), signed_distance(pts, hull), atol=1e-15
    )


def test_degenerate_polygons():
    seg = support_polygon(np.array([[0.0, 0.0], [1.0, 0.0], [0.5, 0.0]]))
    assert len(seg) == 2
    assert signed_distance([0.5, 0.0], seg) == 0.0
    assert np.isclose(signed_distance([0.5, 0.2], seg), -0.2)
    pt = support_polygon(np.array([[1.0, 1.0]]))
    assert np.isclose(signed_distance([1.0, 2.0], pt), -1.0)
    with pytest.raises(InvalidArgument, match="at least one sole"):
        support_polygon([])
    with pytest.raises(InvalidArgument, match="NaN"):
        support_polygon([np.full((4, 2), np.nan)])


def test_standing_robot_zmp_inside_its_soles(robovie, mini):
    for robot in (robovie, mini):
        q = robot.q_standing
        soles = sole_polygons_world(robot, q)
        hull = support_polygon(soles)
        zero = np.zeros(robot.model.nv)
        margin = signed_distance(zmp_multibody(robot, q, zero, zero), hull)
        assert margin > 0.005, (robot.name, margin)
        single = support_polygon(sole_polygons_world(robot, q, ["left"]))
        assert _area(single) < _area(hull)
        with pytest.raises(InvalidArgument, match="unknown leg"):
            sole_polygons_world(robot, q, ["tail"])
