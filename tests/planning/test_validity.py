"""Batched motion validation, samplers."""

from __future__ import annotations

import numpy as np
import planning_problems as problems

from passo.planning import (
    GaussianValidSampler,
    MotionValidator,
    ObstacleBasedValidSampler,
    RealVectorSpace,
    UniformValidSampler,
    vectorize_validity,
)
from passo.planning.validity import bisection_order


def test_bisection_order_is_a_permutation_starting_at_the_end() -> None:
    for n in range(1, 70):
        o = bisection_order(n)
        assert sorted(o.tolist()) == list(range(1, n + 1))
        assert o[0] == n


def test_batched_motion_check_agrees_with_one_at_a_time(narrow: problems.Case) -> None:
    p = narrow.problem
    rng = np.random.default_rng(0)
    a, b = p.space.sample_uniform(rng, 200), p.space.sample_uniform(rng, 200)
    a = a[p.is_valid(a)]
    b = b[: len(a)]
    batched = MotionValidator(p.space, p.is_valid)
    chunked_all = MotionValidator(p.space, p.is_valid, first_chunk=None)
    single = MotionValidator(p.space, vectorize_validity(lambda s: bool(p.is_valid(s[None])[0])))
    got = batched.motions_valid(a, b)
    assert np.array_equal(got, chunked_all.motions_valid(a, b))
    ref = np.array([single.motion_valid(x, y) for x, y in zip(a, b)])
    assert np.array_equal(got, ref)
    assert batched.calls < len(a)  # many motions per call


def test_motion_resolution_is_a_fraction_of_the_extent() -> None:
    sp = RealVectorSpace([0, 0], [3, 4])
    v = MotionValidator(sp, lambda x: np.ones(len(x), bool))
    assert np.isclose(v.segment, 0.05)
    assert int(v.segment_count(np.zeros(2), np.array([3.0, 4.0]))) == 100
    v.motion_valid(np.zeros(2), np.array([3.0, 4.0]))
    assert v.state_checks == 100


def test_last_valid_stops_before_the_obstacle(narrow: problems.Case) -> None:
    p = narrow.problem
    v = MotionValidator(p.space, p.is_valid)
    ok, last, frac = v.last_valid(np.array([0.1, 0.2]), np.array([0.9, 0.2]))
    assert not ok and 0 < frac < 1
    assert 0.40 < last[0] < 0.45 and p.is_valid(last[None])[0]


def test_samplers_return_valid_states_near_obstacles(narrow: problems.Case) -> None:
    p = narrow.problem
    v = MotionValidator(p.space, p.is_valid)
    rng = np.random.default_rng(0)
    u = UniformValidSampler(v, rng).sample(100)
    g = GaussianValidSampler(v, rng).sample(100)
    o = ObstacleBasedValidSampler(v, rng).sample(100)
    for x in (u, g, o):
        assert len(x) > 50 and np.all(p.is_valid(x))

    def wall_gap(x: np.ndarray) -> np.ndarray:
        return np.abs(x[:, 0] - 0.5) - 0.05 - 0.015

    # obstacle-aware samplers concentrate near the wall
    assert np.median(wall_gap(g)) < np.median(wall_gap(u))
    assert np.median(wall_gap(o)) < np.median(wall_gap(u))


def test_prm_with_obstacle_aware_samplers(narrow: problems.Case) -> None:
    from passo.planning import PlannerStatus, make_planner

    for sampler in ("gaussian", "obstacle_based"):
        r = make_planner("PRM", rng=0, sampler=sampler).solve(narrow.problem, 10.0)
        assert r.status is PlannerStatus.EXACT and problems.exactly_valid(narrow, r.path)
