"""Every control planner on problems (a)-(c): solved over seeds, and every plan replayed open
loop from the start stays within the limits at every step, collision-free, and ends in the goal."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from passo.planning.control import ControlProblem, control_planner_names, make_control_planner
from passo.planning.control.replay import verify_plan
from passo.planning.problem import Termination
from passo.planning.result import PlannerStatus

SEEDS = (0, 1, 2)
#: generous: the runs typically take 0.1-2 s on a loaded two-core machine
TIME_LIMIT = 12.0


@pytest.mark.parametrize("problem_name", ["kino_car", "kino_arm_torque", "kino_swing"])
@pytest.mark.parametrize("planner", control_planner_names())
def test_planner_solves_and_plans_replay(planner: str, problem_name: str,
                                         kino_problems: dict[str, ControlProblem]) -> None:
    p = kino_problems[problem_name]
    p.cost_threshold = np.inf  # SST: stop at the first plan
    setup = p.meta.get("setup")
    exact = setup.collision_free_exact if setup is not None else None
    solved = 0
    for seed in SEEDS:
        r = make_control_planner(planner, rng=seed).solve(p, Termination(TIME_LIMIT))
        if r.status is not PlannerStatus.EXACT:
            continue
        solved += 1
        assert r.states is not None and r.controls is not None and r.durations is not None
        assert len(r.controls) == len(r.durations) == len(r.states) - 1
        assert np.all((r.durations >= 1) & (r.durations <= p.max_steps))
        check = verify_plan(p, r, exact)
        assert check.matches_plan, "replay from the start differs from the planned states"
        assert check.within_limits and check.collision_free and check.controls_in_bounds
        assert check.in_goal, f"replay ends {check.goal_distance:.3f} from the goal"
    assert solved / len(SEEDS) >= 0.9


def test_same_seed_same_plan(kino_problems: dict[str, ControlProblem]) -> None:
    p = kino_problems["kino_swing"]
    a = make_control_planner("RRT", rng=5).solve(p, Termination(None, max_iterations=400))
    b = make_control_planner("RRT", rng=5).solve(p, Termination(None, max_iterations=400))
    assert a.status == b.status and a.stats.graph_states == b.stats.graph_states
    if a.states is not None:
        assert np.array_equal(a.states, b.states) and np.array_equal(a.controls, b.controls)


def test_sst_duration_decreases_with_time(kino_problems: dict[str, ControlProblem]) -> None:
    """SST keeps improving on (a): each recorded plan is shorter than the one before and
    found later, and the best is shorter than the first (an iteration budget: deterministic)."""
    p = kino_problems["kino_car"]
    p.cost_threshold = 0.0
    r = make_control_planner("SST", rng=1).solve(p, Termination(None, max_iterations=8000))
    assert r.status is PlannerStatus.EXACT
    costs = [c for _, c in r.solutions]
    times = [t for t, _ in r.solutions]
    assert len(costs) >= 2
    assert all(b < a for a, b in itertools.pairwise(costs))
    assert all(b >= a for a, b in itertools.pairwise(times))
    assert r.duration == pytest.approx(costs[-1]) and costs[-1] < costs[0]
    assert verify_plan(p, r).ok


def test_invalid_start_is_a_status(kino_problems: dict[str, ControlProblem]) -> None:
    import dataclasses

    p = kino_problems["kino_car"]
    bad = dataclasses.replace(p, start=np.array([2.0, 1.0, 0.0, 0.0, 0.0]))  # inside the wall
    r = make_control_planner("RRT").solve(bad, 0.5)
    assert r.status is PlannerStatus.INVALID_START and r.states is None
