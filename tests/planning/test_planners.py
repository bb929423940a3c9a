"""Every registered planner gets the whole suite (parametrized over the registry)."""

from __future__ import annotations

import numpy as np
import planning_problems as problems
import pytest

from passo.errors import InvalidArgument, UnknownName
from passo.planning import PlannerStatus, Termination, make_planner, planner_names

NAMES = planner_names()


def test_registry_has_the_thesis_planners_and_the_optimal_ones() -> None:
    assert set(NAMES) == {"PRM", "RRT", "RRTConnect", "pRRT", "LazyRRT", "KPIECE1", "BKPIECE1",
                          "LBKPIECE1", "EST", "SBL", "RRTstar", "PRMstar"}


def _assert_solves(case: problems.Case, name: str, seed: int = 1) -> np.ndarray:
    r = make_planner(name, rng=seed).solve(case.problem, case.time_limit)
    assert r.status is PlannerStatus.EXACT, f"{name}: {r.status} on {case.problem.name}"
    p = r.path
    assert p is not None
    sp = case.problem.space
    assert sp.distance(p[0], case.problem.start) < 1e-9
    assert sp.distance(p[-1], case.problem.goal) <= case.problem.goal_tolerance + 1e-9
    assert problems.exactly_valid(case, p), f"{name} returned a path the exact check rejects"
    assert r.stats.state_checks > 0 and r.stats.time_s > 0
    assert np.isclose(r.length, sp.path_length(p))
    return p


@pytest.mark.parametrize("name", NAMES)
def test_narrow_passage(name: str, narrow: problems.Case) -> None:
    p = _assert_solves(narrow, name)
    # the path really goes through the gap: some state is inside the wall's x-range
    inside = (p[:, 0] > 0.45) & (p[:, 0] < 0.55)
    crosses = np.any(np.diff(np.sign(p[:, 0] - 0.5)) != 0)
    assert inside.any() or crosses


@pytest.mark.parametrize("name", NAMES)
def test_arm_around_a_table(name: str, arm: problems.Case) -> None:
    _assert_solves(arm, name)


@pytest.mark.parametrize("name", NAMES)
def test_se3_rigid_body(name: str, rod: problems.Case) -> None:
    p = _assert_solves(rod, name)
    assert np.allclose(np.linalg.norm(p[:, 3:], axis=1), 1.0)


@pytest.mark.parametrize("name", NAMES)
def test_infeasible_problem_ends_without_a_path(name: str, caged: problems.Case) -> None:
    r = make_planner(name, rng=0).solve(caged.problem, caged.time_limit)
    assert r.status is PlannerStatus.TIMEOUT
    assert r.path is None
    assert not r.solved


@pytest.mark.parametrize("name", NAMES)
def test_same_seed_same_path(name: str, narrow: problems.Case) -> None:
    term = Termination(time_limit=30.0)
    a = make_planner(name, rng=7).solve(narrow.problem, term)
    b = make_planner(name, rng=7).solve(narrow.problem, Termination(time_limit=30.0))
    assert a.status is b.status is PlannerStatus.EXACT
    assert a.path is not None and b.path is not None
    assert a.path.shape == b.path.shape and np.array_equal(a.path, b.path)


@pytest.mark.parametrize("name", NAMES)
def test_invalid_start_and_goal_are_statuses(name: str, narrow: problems.Case) -> None:
    pl = make_planner(name)
    p = narrow.problem
    bad = problems.MotionProblem(p.space, p.is_valid, [0.5, 0.2], p.goal)
    assert pl.solve(bad, 0.1).status is PlannerStatus.INVALID_START
    bad = problems.MotionProblem(p.space, p.is_valid, p.start, [0.5, 0.2])
    assert pl.solve(bad, 0.1).status is PlannerStatus.INVALID_GOAL
    out = problems.MotionProblem(p.space, p.is_valid, [1.5, 0.2], p.goal)
    assert pl.solve(out, 0.1).status is PlannerStatus.INVALID_START


def test_iteration_limit_terminates() -> None:
    case = problems.infeasible()
    r = make_planner("RRT").solve(case.problem, Termination(time_limit=None, max_iterations=40))
    assert r.status is PlannerStatus.TIMEOUT
    assert 40 <= r.stats.iterations < 60


def test_approximate_solution_when_allowed() -> None:
    case = problems.infeasible()
    case.problem.allow_approximate = True
    try:
        r = make_planner("RRT", rng=0).solve(case.problem, 0.2)
    finally:
        case.problem.allow_approximate = False
    assert r.status is PlannerStatus.APPROXIMATE and r.path is not None
    assert case.problem.space.distance(r.path[-1], case.problem.goal) > 0


def test_unknown_planner_lists_the_known_ones() -> None:
    with pytest.raises(UnknownName, match="RRTConnect") as e:
        make_planner("RRTfoo")
    assert "PRMstar" in str(e.value)
    assert make_planner("rrtconnect").name == "RRTConnect"


def test_zero_time_limit_is_an_error() -> None:
    with pytest.raises(InvalidArgument, match="time limit"):
        Termination(time_limit=0.0)
    with pytest.raises(InvalidArgument, match="time limit"):
        make_planner("RRT").solve(problems.narrow_passage().problem, 0.0)


def test_unknown_option_is_an_error() -> None:
    with pytest.raises(InvalidArgument, match="goal_bias"):
        make_planner("RRT", goal_bais=0.1)
    with pytest.raises(InvalidArgument):
        make_planner("RRT", goal_bias=2.0)


def test_optimizing_planners_improve_with_time(narrow: problems.Case) -> None:
    p = narrow.problem
    quick = make_planner("RRTstar", rng=2).solve(p, 5.0)
    p2 = problems.MotionProblem(p.space, p.is_valid, p.start, p.goal, cost_threshold=0.0)
    more = Termination(None, max_iterations=quick.stats.iterations + 400)
    longer = make_planner("RRTstar", rng=2).solve(p2, more)  # same seed: same tree, then more
    assert longer.solved and quick.solved
    assert longer.length <= quick.length + 1e-9


def test_prrt_runs_worker_processes(narrow: problems.Case) -> None:
    r = make_planner("pRRT", rng=3, thread_count=2).solve(narrow.problem, 10.0)
    assert r.solved and r.stats.extra["workers"] == 2
    assert r.stats.validity_calls > 1  # the workers' calls are counted
    one = make_planner("pRRT", rng=3, thread_count=1).solve(narrow.problem, 10.0)
    assert one.solved and problems.exactly_valid(narrow, one.path)
