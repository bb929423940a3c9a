"""The OMPL cross-check: OMPL's control RRT on problem (a) with passo's propagator and goal."""

from __future__ import annotations

import numpy as np

from passo.planning.control import ControlProblem
from passo.planning.control.ompl_control import solve_with_ompl_control
from passo.planning.control.replay import verify_plan
from passo.planning.result import PlannerStatus


def test_ompl_control_rrt_plan_replays_in_passo(kino_problems: dict[str, ControlProblem]) -> None:
    p = kino_problems["kino_car"]
    r = solve_with_ompl_control(p, "RRT", 60.0, seed=3)
    assert r.status is PlannerStatus.EXACT and r.planner == "ompl.RRT"
    assert r.durations is not None and np.all((r.durations >= 1) & (r.durations <= p.max_steps))
    check = verify_plan(p, r)
    assert check.matches_plan and check.ok
