"""The slack field (passo.footsteps.slack_field): admissible at every state against an exhaustive
backward Dijkstra, consistent on sampled edges (as the stance bound it raises), strictly above
the bound without it where a path must turn, ε = 1 still the Dijkstra optimum — with the field
computed before the search and in the compiled search's thread alike."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from passo.errors import InvalidArgument
from passo.footsteps import FootstepPlanner, FootstepPlannerParams
from passo.footsteps.slack_field import slack_edges

START, GOAL = (0.16, 0.30, 0.0), (0.66, 0.26, 0.6)
BOX = ((0.36, 0.18, 0.44, 0.40),)
THIN_WALL = ((0.40, 0.10, 0.42, 0.56),)  # one cell thick: the start's side only is reachable
BEND = ((0.40, 0.24, 0.44, 0.56),)  # a partition open below: the route bends round its end
KINDS = ["stance_path", "heading_lattice"]
CELL = 0.04  # the abstraction's coarse cell on these small maps


def _graph(fm, nao, nao_set, params):
    """The backward search graph with the slack field computed (not left to the search)."""
    planner = FootstepPlanner(fm, nao, replace(params, slack_cell=CELL), footstep_set=nao_set)
    planner.slack_thread = False
    return planner.build(START, GOAL)


MAPS = {"box": BOX, "thin wall": THIN_WALL, "bend": BEND}


@pytest.fixture(scope="module", params=list(MAPS))
def exact_to_start(request, map_factory, nao, nao_set, small_params, exhaustive_costs):
    """A map and the exact cost from every state to the start stance (a forward search's
    cost from START, i.e. the backward search's cost-to-target)."""
    fm = map_factory(0.84, 0.56, 0.02, MAPS[request.param])
    graph = FootstepPlanner(fm, nao, replace(small_params, forward_search=True),
                            footstep_set=nao_set).build(START, GOAL)
    return request.param, fm, exhaustive_costs(graph)


@pytest.mark.parametrize("kind", KINDS)
def test_admissible_and_above_the_bound_without_it(kind, nao, nao_set, small_params, exact_to_start):
    name, fm, exact_of = exact_to_start
    params = replace(small_params, heuristic=kind, forward_search=False)
    graph = _graph(fm, nao, nao_set, params)
    assert graph.heuristic.slack is not None and graph.heuristic.slack.ready
    ids = [s for s in exact_of if s >= 0]
    assert len(ids) > 4000
    h = np.array(graph.heuristic_of(ids))
    exact = np.array([exact_of[s] for s in ids])
    assert np.all(h <= exact + 1e-9), float(np.max(h - exact))
    plain = _graph(fm, nao, nao_set, replace(params, slack=False))
    assert plain.heuristic.slack is None
    h0 = np.array(plain.heuristic_of(ids))
    assert np.all(h >= h0 - 1e-12)
    # the slack is real: a share of the states get a strictly larger bound, closer to exact
    lifted = h > h0 + 1e-6
    if name == "thin wall":  # only the start's side is reachable: no bend, little to add
        assert lifted.any()
        return
    assert lifted.mean() > 0.1, float(lifted.mean())
    assert float(np.mean(exact - h)) < 0.995 * float(np.mean(exact - h0))


@pytest.mark.parametrize("kind", KINDS)
def test_consistent_on_sampled_edges(kind, map_factory, nao, nao_set, small_params):
    """The 2D path part allows 5 % (see test_stance_bound). The slack part is counted beyond
    the octile metric's 8 % over-count, so it adds violations only where the bilinear grid
    drops faster still: rarely, and by little."""
    fm = map_factory(0.84, 0.56, 0.02, BEND)
    graph = _graph(fm, nao, nao_set, replace(small_params, heuristic=kind, forward_search=False))
    plain = _graph(fm, nao, nao_set, replace(small_params, heuristic=kind, forward_search=False, slack=False))
    rng = np.random.default_rng(5)
    frontier = [graph.root]
    checked = worse = 0
    extra = 0.0
    for _ in range(400):
        s = frontier[int(rng.integers(len(frontier)))]
        ids, costs, hs = graph.expand(s)
        if s != graph.root:
            hs_ = graph.heuristic_of([s])[0]
            h0 = plain.heuristic_of([s] + [n for n in ids if n >= 0])
            for n, c, hn in zip(ids, costs, hs):
                assert hs_ <= 1.05 * c + hn + 1e-9, (s, n, hs_, c, hn)
                checked += 1
            # the slack's own part S(s) - S(s') never exceeds the step's slack: violations no
            # larger than the plain bound's own
            for c, hn, hn0 in zip(costs, hs, h0[1:]):
                more = (hs_ - c - hn) - max(h0[0] - c - hn0, 0.0)
                if more > 1e-9:
                    worse += 1
                    extra = max(extra, more / c)
        frontier += [n for n in ids if n >= 0]
    assert checked > 2000
    assert worse <= 0.01 * checked and extra < 0.03, (worse, extra)


def test_slacks_are_the_steps_excess_over_alpha(map_factory, nao, nao_set, small_params):
    planner = FootstepPlanner(map_factory(0.84, 0.56, 0.02, BOX), nao, replace(small_params, heuristic="stance_path"), footstep_set=nao_set)
    alpha, w = planner._stance_factors()[0]
    start, _src, _dix, _diy, slack = slack_edges(planner.table, False, alpha, w)
    assert len(slack) == start[-1] > 0 and np.all(slack >= 0)
    assert np.all(np.diff(start) >= 0)
    # the straight forward step at the best w costs exactly α·|Δm|: some slack is (nearly) 0,
    # and a turning step has a positive one
    assert slack.min() < 1e-6 and slack.max() > 0.01


@pytest.mark.parametrize("thread", [True, False])
@pytest.mark.parametrize("kind", KINDS)
def test_eps_one_is_the_dijkstra_optimum(kind, thread, map_factory, nao, nao_set, small_params,
                                         reference_dijkstra):
    fm = map_factory(0.84, 0.56, 0.02, BEND)
    params = replace(small_params, heuristic=kind, initial_epsilon=3.0, epsilon_decrease=0.5,
                     forward_search=False, slack_cell=CELL)
    planner = FootstepPlanner(fm, nao, params, footstep_set=nao_set)
    planner.slack_thread = thread
    plan = planner.plan(START, GOAL)
    opt = reference_dijkstra(planner.build(START, GOAL))
    assert plan.status == "exact" and plan.cost == pytest.approx(opt, rel=1e-9)
    costs = [s.cost for s in plan.solutions]
    assert costs == sorted(costs, reverse=True)
    assert all(s.cost <= s.epsilon * opt + 1e-9 for s in plan.solutions)
    # the field was used: fewer expansions at ε = 1 than without it
    plain = FootstepPlanner(fm, nao, replace(params, slack=False), footstep_set=nao_set).plan(START, GOAL)
    assert plain.cost == pytest.approx(opt, rel=1e-9)
    assert plan.expansions < plain.expansions


def test_first_solution_only_does_not_compute_it(map_factory, nao, nao_set, small_params):
    params = replace(small_params, heuristic="stance_path", until_first_solution=True, forward_search=False)
    planner = FootstepPlanner(map_factory(0.84, 0.56, 0.02, BOX), nao, params, footstep_set=nao_set)
    plan = planner.plan(START, GOAL)
    assert plan.status == "exact"
    assert not planner.last_graph.heuristic.slack.ready


@pytest.mark.parametrize("bad", [0.0, -0.1, float("nan"), float("inf")])
def test_bad_slack_cell(bad):
    with pytest.raises(InvalidArgument, match="slack_cell"):
        FootstepPlannerParams(slack_cell=bad)
