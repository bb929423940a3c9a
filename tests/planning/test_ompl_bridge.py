"""The OMPL cross-check: OMPL's planners on the same problems, with the same validity."""

from __future__ import annotations

import numpy as np
import planning_problems as problems
import pytest

from passo.planning import PlannerStatus, SE2Space
from passo.planning.ompl_bridge import OMPL_PLANNERS, ompl_space, solve_with_ompl


@pytest.mark.parametrize("name", ["RRTConnect", "KPIECE1", "PRM"])
def test_ompl_solves_the_same_problems_and_passes_the_same_check(
    name: str, narrow: problems.Case, arm: problems.Case, rod: problems.Case
) -> None:
    for case in (narrow, arm, rod):
        r = solve_with_ompl(case.problem, name, 5.0, seed=1)
        assert r.status is PlannerStatus.EXACT, (name, case.problem.name)
        assert r.path is not None and problems.exactly_valid(case, r.path)
        assert r.stats.state_checks > 0


def test_ompl_states_round_trip() -> None:
    sp = SE2Space([-1, -1], [1, 1])
    osp, to_np, set_state = ompl_space(sp)
    s = osp.allocState()
    set_state(s, np.array([0.3, -0.2, 1.0]))
    assert np.allclose(to_np(s), [0.3, -0.2, 1.0])
    assert set(OMPL_PLANNERS) <= {"PRM", "RRT", "RRTConnect", "KPIECE1", "BKPIECE1",
                                  "LBKPIECE1", "RRTstar", "PRMstar"}


def test_ompl_unknown_planner() -> None:
    from passo.errors import UnknownName

    with pytest.raises(UnknownName, match="RRTConnect"):
        solve_with_ompl(problems.narrow_passage().problem, "SBL", 1.0)
