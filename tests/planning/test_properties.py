"""Invariants over random worlds: whatever the obstacles, a returned path is collision-free
under the independent exact check, starts at the start and ends at the goal."""

from __future__ import annotations

import numpy as np
import planning_problems as problems
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from passo.planning import MotionProblem, PlannerStatus, RealVectorSpace, make_planner, simplify
from passo.planning.validity import MotionValidator

MARGIN = 0.015


def _world(seed: int, n: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    lo = rng.uniform(0.2, 0.7, size=(n, 2))
    return np.hstack([lo, lo + rng.uniform(0.05, 0.25, size=(n, 2))])


@settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.integers(0, 10_000), st.integers(1, 6),
       st.sampled_from(["RRTConnect", "PRM", "KPIECE1", "LazyRRT", "SBL"]))
def test_paths_are_collision_free_in_random_worlds(seed: int, n: int, planner: str) -> None:
    boxes = _world(seed, n)
    sp = RealVectorSpace([0, 0], [1, 1])

    def valid(x: np.ndarray) -> np.ndarray:
        return problems.boxes_free(np.atleast_2d(x), boxes, MARGIN)

    def exact(x: np.ndarray) -> np.ndarray:
        return problems.boxes_free(np.atleast_2d(x), boxes, 0.0)

    start, goal = np.array([0.05, 0.05]), np.array([0.95, 0.95])
    p = MotionProblem(sp, valid, start, goal, cost_threshold=np.inf)
    r = make_planner(planner, rng=seed).solve(p, 1.0)
    assert r.status in (PlannerStatus.EXACT, PlannerStatus.TIMEOUT)
    if r.path is None:
        return
    fine = MotionValidator(sp, exact, resolution=0.001, first_chunk=None)
    assert np.allclose(r.path[0], start) and np.allclose(r.path[-1], goal)
    assert fine.path_valid(r.path)
    short = simplify(r.path, MotionValidator(sp, valid), np.random.default_rng(seed))
    assert fine.path_valid(short)
    assert sp.path_length(short) <= sp.path_length(r.path) + 1e-9
