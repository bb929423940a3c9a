"""The cut bound (heading_lattice with ``cuts=True``) on a wall with a doorway: a real cut is
found at the doorway, the bound is admissible at every state against an exhaustive Dijkstra,
never below the bound without cuts, the compiled heuristic equals the numpy one, and ε = 1
with it is the Dijkstra optimum."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from passo.footsteps import FootstepPlanner
from passo.footsteps.search_kernel import heuristic as kernel_heuristic

START, GOAL = (0.16, 0.14, 0.0), (0.70, 0.14, 0.0)
WALL = ((0.40, 0.0, 0.46, 0.30),)  # the doorway: y in [0.30, 0.56], above the start and goal


@pytest.fixture(scope="module")
def door_map(map_factory):
    return map_factory(0.86, 0.56, 0.02, WALL)


@pytest.fixture(scope="module")
def exact_to_start(door_map, nao, nao_set, small_params, exhaustive_costs):
    graph = FootstepPlanner(door_map, nao, replace(small_params, forward_search=True),
                            footstep_set=nao_set).build(START, GOAL)
    return exhaustive_costs(graph)


def _graph(door_map, nao, nao_set, small_params, cuts):
    params = replace(small_params, heuristic="heading_lattice", forward_search=False, cuts=cuts)
    return FootstepPlanner(door_map, nao, params, footstep_set=nao_set).build(START, GOAL)


def test_admissible_at_every_state_and_not_weaker(door_map, nao, nao_set, small_params, exact_to_start):
    graph = _graph(door_map, nao, nao_set, small_params, True)
    assert graph.heuristic.cuts.levels, "the doorway should give a cut"
    ids = [s for s in exact_to_start if s >= 0]
    assert len(ids) > 4000
    h = np.array(graph.heuristic_of(ids))
    exact = np.array([exact_to_start[s] for s in ids])
    assert np.all(h <= exact + 1e-9), float(np.max(h - exact))
    h0 = np.array(_graph(door_map, nao, nao_set, small_params, False).heuristic_of(ids))
    assert np.all(h >= h0 - 1e-12)
    # the compiled heuristic is the same function
    H = graph.heuristic.kernel_pack()
    ix, iy, b, side = graph.lattice.decode_array(np.asarray(ids[::37], dtype=np.int64))
    hk = np.array([kernel_heuristic(int(i), int(j), int(k), int(s), H) for i, j, k, s in zip(ix, iy, b, side)])
    hn = graph.heuristic.at_cells(ix, iy, b, side)
    assert np.allclose(hk, hn, rtol=1e-12, atol=1e-9)


def test_eps_one_is_the_dijkstra_optimum(door_map, nao, nao_set, small_params, reference_dijkstra):
    params = replace(small_params, heuristic="heading_lattice", initial_epsilon=1.0, forward_search=False,
                     cuts=True)
    planner = FootstepPlanner(door_map, nao, params, footstep_set=nao_set)
    plan = planner.plan(START, GOAL)
    opt = reference_dijkstra(planner.build(START, GOAL))
    assert plan.status == "exact" and plan.cost == pytest.approx(opt, rel=1e-9)
