"""State spaces: metrics, wrapping, interpolation, sampling, bounds."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from passo.planning import JointGroupSpace, RealVectorSpace, SE2Space, SE3Space, SO2Space, SO3Space
from passo.planning.nearest import StateArray
from passo.planning.spaces.so3 import quat_from_axis_angle, quat_random

SPACES = [
    RealVectorSpace([0, 0, 0], [1, 2, 3]),
    SO2Space(),
    SO3Space(),
    SE2Space([-1, -1], [1, 1]),
    SE3Space([-1, -1, -1], [1, 1, 1]),
    JointGroupSpace(["a", "b", "c"], [-1, -2, 0], [1, 2, 0], continuous=[False, False, True]),
]

angles = st.floats(-np.pi, np.pi - 1e-9)


def test_extents_as_ompl() -> None:
    assert np.isclose(SPACES[0].max_extent, np.sqrt(1 + 4 + 9))
    assert np.isclose(SO2Space().max_extent, np.pi)
    assert np.isclose(SO3Space().max_extent, np.pi / 2)
    assert np.isclose(SE3Space([-1] * 3, [1] * 3).max_extent, np.sqrt(12) + np.pi / 2)


def test_every_space_samples_inside_and_interpolates_to_its_ends() -> None:
    rng = np.random.default_rng(0)
    for sp in SPACES:
        a, b = sp.sample_uniform(rng, 50), sp.sample_uniform(rng, 50)
        assert np.all(sp.satisfies_bounds(a))
        assert np.allclose(sp.distance(sp.interpolate(a, b, 0.0), a), 0, atol=1e-6)
        assert np.allclose(sp.distance(sp.interpolate(a, b, 1.0), b), 0, atol=1e-6)
        m = sp.interpolate(a, b, 0.5)
        # the midpoint halves the distance (geodesic interpolation)
        assert np.allclose(sp.distance(a, m), 0.5 * sp.distance(a, b), atol=1e-6)
        near = sp.sample_uniform_near(rng, a, 0.05)
        assert np.all(sp.satisfies_bounds(near))
        assert np.all(sp.distance(a, near) <= 0.05 * np.sqrt(sp.dim) * 2 + 1e-9)
        assert np.all(sp.distance(a, b) <= sp.max_extent + 1e-9)
        assert np.all(sp.satisfies_bounds(sp.sample_gaussian(rng, a, 0.1)))


@settings(deadline=None)
@given(angles, angles)
def test_so2_distance_is_the_short_way_round(x: float, y: float) -> None:
    sp = SO2Space()
    d = float(sp.distance(np.array([x]), np.array([y])))
    assert 0 <= d <= np.pi + 1e-12
    assert np.isclose(np.cos(d), np.cos(x - y))


def test_wrapping_nearest_neighbour_crosses_the_seam() -> None:
    sp = JointGroupSpace(["j"], [-np.pi], [np.pi], continuous=[True])
    arr = StateArray(sp)
    arr.add(np.array([[3.0], [-0.5]]))
    # -3.0 is 0.28 from 3.0 across ±pi, but 2.5 from -0.5
    assert arr.nearest(np.array([[-3.0]]))[0] == 0
    mid = sp.interpolate(np.array([3.0]), np.array([-3.0]), 0.5)
    assert abs(abs(mid[0]) - np.pi) < 1e-9


@settings(max_examples=50, deadline=None)
@given(st.integers(0, 10_000), st.floats(0.0, 1.0))
def test_so3_slerp_stays_unit_and_on_the_geodesic(seed: int, t: float) -> None:
    sp = SO3Space()
    rng = np.random.default_rng(seed)
    a, b = quat_random(rng, 1)[0], quat_random(rng, 1)[0]
    q = sp.interpolate(a, b, t)
    assert np.isclose(np.linalg.norm(q), 1.0)
    assert np.isclose(sp.distance(a, q) + sp.distance(q, b), sp.distance(a, b), atol=1e-7)


def test_so3_distance_is_half_the_rotation_angle_and_sign_blind() -> None:
    sp = SO3Space()
    q = quat_from_axis_angle(np.array([0, 0, 1.0]), 0.8)
    e = np.array([0, 0, 0, 1.0])
    assert np.isclose(sp.distance(e, q), 0.4)
    assert np.isclose(sp.distance(e, -q), 0.4)
    near = sp.sample_uniform_near(np.random.default_rng(1), np.tile(q, (200, 1)), 0.1)
    assert np.all(sp.distance(q, near) <= 0.1 + 1e-9)


def test_k_nearest_and_within_match_sorting() -> None:
    sp = SE2Space([-1, -1], [1, 1])
    rng = np.random.default_rng(3)
    arr = StateArray(sp, capacity=4)
    x = sp.sample_uniform(rng, 300)
    arr.add(x)
    q = sp.sample_uniform(rng, 1)
    d = sp.distance(x, q[0])
    assert list(arr.k_nearest(q, 5)[0]) == list(np.argsort(d)[:5])
    assert set(arr.within(q, 0.5)[0]) == set(np.nonzero(d <= 0.5)[0])
