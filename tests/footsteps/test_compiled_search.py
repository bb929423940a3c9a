"""The compiled ARA* (passo.footsteps.search_kernel) against the Python loop of ara_star on the
same footstep graphs: the same solutions (ε, cost, expansions), paths, statuses, resumption —
with the dense state table (small maps) and with the hash table (large maps) alike."""

from __future__ import annotations

from dataclasses import replace

import pytest

from passo.footsteps import FootstepPlanner, compiled_search

START, GOAL = (0.16, 0.30, 0.0), (0.66, 0.26, 0.6)
BOX = ((0.36, 0.18, 0.44, 0.40),)


@pytest.fixture(scope="module")
def tiny_map(map_factory):
    return map_factory(0.84, 0.56, 0.02, BOX)


@pytest.fixture(params=["dense", "hash"], autouse=True)
def table(request, monkeypatch):
    """Every test with both state tables of the compiled search (hash: as on a large map; dense:
    a tiny hash table moved to the dense one within the first expansions, as in a large search)."""
    if request.param == "hash":
        monkeypatch.setattr(compiled_search, "DENSE_MAX_BYTES", 0)
    else:
        monkeypatch.setattr(compiled_search, "INITIAL_SLOTS", 1 << 6)
        monkeypatch.setattr(compiled_search, "DENSE_FROM_SLOTS", 0)
    return request.param


def _both(fm, nao, nao_set, params, start=START, goal=GOAL):
    out = []
    for compiled in (True, False):
        planner = FootstepPlanner(fm, nao, params, footstep_set=nao_set)
        planner.compiled = compiled
        planner.slack_thread = False  # the slack field before the search starts, as the Python loop has it
        out.append((planner, planner.plan(start, goal)))
    return out


@pytest.mark.parametrize("kind,forward", [("heading_lattice", False), ("path_cost", True),
                                          ("stance_heading", False), ("euclidean", True)])
def test_same_solutions_as_the_python_loop(kind, forward, table, tiny_map, nao, nao_set, small_params):
    params = replace(small_params, heuristic=kind, forward_search=forward, initial_epsilon=3.0,
                     epsilon_decrease=0.5, collision_check="recursive")
    (pa, a), (_, b) = _both(tiny_map, nao, nao_set, params)
    assert (len(pa.last_result.tree.tab[0]) == 0) == (table == "dense")  # the table under test
    assert a.status == b.status == "exact"
    key = [(s.epsilon, round(s.cost, 9), s.expansions) for s in a.solutions]
    assert key == [(s.epsilon, round(s.cost, 9), s.expansions) for s in b.solutions]
    assert [f.to_dict() for f in a.footsteps] == [f.to_dict() for f in b.footsteps]


def test_infeasible_and_timeout_like_the_python_loop(map_factory, nao, nao_set, small_params):
    wall = map_factory(0.84, 0.56, 0.02, ((0.40, 0.0, 0.46, 0.56),))
    (_, a), (_, b) = _both(wall, nao, nao_set, small_params)
    assert a.status == b.status == "infeasible" and a.expansions == b.expansions


def test_resumed_search_like_the_python_loop(tiny_map, nao, nao_set, small_params):
    params = replace(small_params, heuristic="heading_lattice", forward_search=False, initial_epsilon=1.0)
    res = []
    for planner, _ in _both(tiny_map, nao, nao_set, params):
        again = planner.replan(start_pose=(0.2, 0.32, 0.1))
        assert planner.last_resumed
        res.append(again)
    a, b = res
    assert a.status == b.status == "exact"
    assert a.cost == pytest.approx(b.cost, rel=1e-12) and a.expansions == b.expansions


def test_switching_loops_does_not_resume_the_other_tree(tiny_map, nao, nao_set, small_params):
    planner = FootstepPlanner(tiny_map, nao, replace(small_params, forward_search=False), footstep_set=nao_set)
    first = planner.plan(START, GOAL)
    planner.compiled = False
    again = planner.replan(start_pose=(0.2, 0.32, 0.1))
    assert not planner.last_resumed and first.status == again.status == "exact"


def test_pooled_buffers_are_never_shared(tiny_map, nao, nao_set, small_params):
    """The state table and open list of a finished search serve the next one (compiled_search's
    pool) only once its tree is gone: interleaved planners, a kept tree and a resumed replan
    all give what fresh planners give."""
    params = replace(small_params, heuristic="stance_path", initial_epsilon=2.0, epsilon_decrease=0.5,
                     forward_search=False)
    goals = [GOAL, (0.62, 0.40, 0.0)]

    def fresh(goal, start=START):
        p = FootstepPlanner(tiny_map, nao, params, footstep_set=nao_set)
        p.slack_thread = False
        return p.plan(start, goal)

    ref = [fresh(g) for g in goals]
    a = FootstepPlanner(tiny_map, nao, params, footstep_set=nao_set)
    b = FootstepPlanner(tiny_map, nao, params, footstep_set=nao_set)
    for p in (a, b):
        p.slack_thread = False
    kept = None
    for _ in range(2):
        for p, g, r in ((a, goals[0], ref[0]), (b, goals[1], ref[1])):
            plan = p.plan(START, g)
            assert [f.to_dict() for f in plan.footsteps] == [f.to_dict() for f in r.footsteps]
            assert plan.expansions == r.expansions
        kept = a._tree if kept is None else kept  # a tree held elsewhere keeps its buffers
    moved = (START[0] + 0.04, START[1], START[2])
    resumed = a.replan(start_pose=moved)
    assert a.last_resumed and resumed.cost == pytest.approx(fresh(goals[0], moved).cost, rel=1e-9)
    assert kept is not None and len(kept.tab[1]) > 0
