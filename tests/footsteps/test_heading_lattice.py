"""The heading-lattice bound: reduced costs ≥ 0, exactly consistent on every edge of a small
graph, admissible at every state (against an exhaustive Dijkstra, in test_stance_bound), and
tighter than the stance bound where headings differ; ε = 1 with it is the Dijkstra optimum."""

from __future__ import annotations

import itertools
from dataclasses import replace

import numpy as np
import pytest

from passo.footsteps import FootstepPlanner
from passo.footsteps.heading_lattice import HeadingLattice, relaxed_edges
from passo.footsteps.heuristics import stance_factor

START, GOAL = (0.16, 0.30, 0.0), (0.66, 0.26, 0.6)
BOX = ((0.36, 0.18, 0.44, 0.40),)


@pytest.fixture(scope="module")
def tiny_map(map_factory):
    return map_factory(0.84, 0.56, 0.02, BOX)


@pytest.mark.parametrize("forward", [True, False])
def test_reduced_costs_are_non_negative_and_exact(forward, tiny_map, nao, nao_set, small_params):
    table = FootstepPlanner(tiny_map, nao, small_params, footstep_set=nao_set).table
    alpha, w = stance_factor(table, nao.separation)
    edges = relaxed_edges(table, forward, w)
    hl = HeadingLattice(edges, alpha, 2 * table.lattice.bins, n_dirs=12)
    assert hl.L.shape == (12, 2 * table.lattice.bins)
    src, _dst, dmx, dmy, cost = edges
    assert len(src) == sum(len(t[3]) for t in table.forward)  # one relaxed edge per lattice step
    assert np.all(hl.alpha_u >= alpha * (1 - 1e-9))
    raw = cost[None] + hl.alpha_u[:, None] * (hl.ux[:, None] * dmx + hl.uy[:, None] * dmy)
    assert raw.min() >= -1e-9
    # a straight step along some direction is (nearly) free in the reduced costs, a turn is not
    assert hl.reduced.min() < 0.05 * cost.min()


@pytest.mark.parametrize("forward", [True, False])
def test_directional_part_is_consistent_on_every_edge(forward, tiny_map, nao, nao_set, small_params):
    """``h_u(s) ≤ c(s, s') + h_u(s')`` on every edge reached from the root, ``h_u ≤ c`` into the
    target: exactly (up to rounding), as the potential-plus-abstraction argument says."""
    params = replace(small_params, heuristic="heading_lattice", forward_search=forward)
    graph = FootstepPlanner(tiny_map, nao, params, footstep_set=nao_set).build(START, GOAL)
    hl = graph.heuristic.abstract
    assert hl is not None
    lat = graph.lattice

    def h_dir(ids):
        a = np.asarray(ids, dtype=np.int64)
        ix, iy, b, side = lat.decode_array(a)
        mx, my = graph.heuristic._stance_points(ix, iy, b, side)
        return hl.at(mx, my, 2 * b + side)

    seen, frontier, checked = {graph.root}, [graph.root], 0
    while frontier and checked < 60000:
        s = frontier.pop()
        ids, costs, _ = graph.expand(s)
        if s >= 0:
            hs = h_dir([s])[0]
            lat_ids = [n for n in ids if n >= 0]
            hn = dict(zip(lat_ids, h_dir(lat_ids))) if lat_ids else {}
            for n, c in zip(ids, costs):
                assert hs <= c + hn.get(n, 0.0) + 1e-9, (s, n, hs, c)
                checked += 1
        for n in ids:
            if n >= 0 and n not in seen:
                seen.add(n)
                frontier.append(n)
    assert checked > 20000


def test_lifts_the_wrong_headings(tiny_map, nao, nao_set, small_params):
    """At one cell, the headings facing away from the target cost more than those facing it."""
    params = replace(small_params, heuristic="heading_lattice", forward_search=True)
    graph = FootstepPlanner(tiny_map, nao, params, footstep_set=nao_set).build(START, GOAL)
    lat = graph.lattice
    b = np.arange(lat.bins)
    ix, iy = lat.discretize(0.25, 0.3, 0.0)[:2]
    h = graph.heuristic.at_cells(np.full(lat.bins, ix), np.full(lat.bins, iy), b, np.zeros(lat.bins, np.int64))
    toward = h[[0, 1, lat.bins - 1]].mean()
    away = h[[lat.bins // 2 - 1, lat.bins // 2, lat.bins // 2 + 1]].mean()
    assert away > toward + 0.05


@pytest.mark.parametrize("forward", [True, False])
def test_eps_one_and_anytime_bound(forward, tiny_map, nao, nao_set, small_params, reference_dijkstra):
    params = replace(small_params, heuristic="heading_lattice", initial_epsilon=3.0, epsilon_decrease=0.5,
                     forward_search=forward)
    planner = FootstepPlanner(tiny_map, nao, params, footstep_set=nao_set)
    plan = planner.plan(START, GOAL)
    opt = reference_dijkstra(planner.build(START, GOAL))
    assert plan.status == "exact" and plan.epsilon == 1.0
    assert plan.cost == pytest.approx(opt, rel=1e-9)
    costs = [s.cost for s in plan.solutions]
    assert all(b <= a + 1e-12 for a, b in itertools.pairwise(costs))
    assert all(s.cost <= s.epsilon * opt + 1e-9 for s in plan.solutions)
