"""The stance-centre bound: admissible (against an exhaustive backward Dijkstra at every
state) and consistent on every sampled edge; ε = 1 with it still finds the Dijkstra optimum."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from passo.footsteps import FootstepPlanner
from passo.footsteps.heuristics import stance_factor

START, GOAL = (0.16, 0.30, 0.0), (0.66, 0.26, 0.6)
BOX = ((0.36, 0.18, 0.44, 0.40),)


@pytest.fixture(scope="module")
def tiny_map(map_factory):
    return map_factory(0.84, 0.56, 0.02, BOX)


THIN_WALL = ((0.40, 0.10, 0.42, 0.56),)  # one cell thick: a sideways step can cross it


@pytest.fixture(scope="module", params=["box", "thin wall"])
def exact_to_start(request, tiny_map, map_factory, nao, nao_set, small_params, exhaustive_costs):
    """A map and the exact cost from every state to the start stance (a forward search's
    cost from START); the thin wall is the case the 2D path could get wrong."""
    fm = tiny_map if request.param == "box" else map_factory(0.84, 0.56, 0.02, THIN_WALL)
    graph = FootstepPlanner(fm, nao, replace(small_params, forward_search=True),
                            footstep_set=nao_set).build(START, GOAL)
    return request.param, fm, exhaustive_costs(graph)


def test_factor_beats_the_sole_centre_bound(tiny_map, nao, nao_set, small_params):
    planner = FootstepPlanner(tiny_map, nao, small_params, footstep_set=nao_set)
    alpha, w = stance_factor(planner.table, nao.separation)
    assert 0 < w <= nao.separation
    assert alpha > 1.5 * (1 + small_params.step_cost / planner.table.max_step)


@pytest.mark.parametrize("kind", ["stance", "stance_path", "stance_heading", "heading_lattice"])
def test_admissible_at_every_state(kind, nao, nao_set, small_params, exact_to_start):
    # backward search: h estimates the cost to the start stance, the exact one is known
    name, fm, exact_of = exact_to_start
    params = replace(small_params, heuristic=kind, forward_search=False)
    graph = FootstepPlanner(fm, nao, params, footstep_set=nao_set).build(START, GOAL)
    ids = [s for s in exact_of if s >= 0]
    assert len(ids) > 4000
    h = np.array(graph.heuristic_of(ids))
    exact = np.array([exact_of[s] for s in ids])
    assert np.all(h <= exact + 1e-9), float(np.max(h - exact))
    if name != "box":
        return  # the thin wall checks admissibility only; tightness is compared on the box
    # and tighter than the sole-centre bound of the same kind
    weak = {"stance": "euclidean_step", "stance_path": "path_cost", "stance_heading": "stance_path",
            "heading_lattice": "stance_path"}[kind]
    ref = FootstepPlanner(fm, nao, replace(params, heuristic=weak), footstep_set=nao_set)
    h_weak = np.array(ref.build(START, GOAL).heuristic_of(ids))
    if kind in ("stance_heading", "heading_lattice"):  # never below the stance bound, strictly above somewhere
        assert np.all(h >= h_weak - 1e-12) and float(np.mean(h)) > 1.02 * float(np.mean(h_weak))
    else:
        assert float(np.mean(h)) > 1.2 * float(np.mean(h_weak))


@pytest.mark.parametrize("kind", ["stance", "stance_path", "stance_heading", "heading_lattice"])
@pytest.mark.parametrize("forward", [True, False])
def test_consistent_on_sampled_edges(kind, forward, tiny_map, nao, nao_set, small_params):
    """``stance`` is consistent by construction. ``stance_path`` interpolates a grid Dijkstra,
    which is not exactly 1-Lipschitz in the Euclidean metric (octile steps, bilinear cells):
    measured violations reach 2.4 % of the edge cost; 5 % is asserted for it (ARA*'s last search
    re-opens states, so ε = 1 stays optimal under an admissible h)."""
    tol = 0.0 if kind == "stance" else 0.05
    params = replace(small_params, heuristic=kind, forward_search=forward)
    graph = FootstepPlanner(tiny_map, nao, params, footstep_set=nao_set).build(START, GOAL)
    rng = np.random.default_rng(3)
    frontier = [graph.root]
    checked = 0
    for _ in range(400):
        s = frontier[int(rng.integers(len(frontier)))]
        ids, costs, hs = graph.expand(s)
        if s != graph.root:  # the root's h is never used in a bound (it is expanded first)
            hs_ = graph.heuristic_of([s])[0]
            for n, c, hn in zip(ids, costs, hs):
                assert hs_ <= (1 + tol) * c + hn + 1e-9, (s, n, hs_, c, hn)
                checked += 1
        frontier += [n for n in ids if n >= 0]
    assert checked > 2000


@pytest.mark.parametrize("kind", ["stance", "stance_path", "stance_heading", "heading_lattice"])
def test_eps_one_is_the_dijkstra_optimum(kind, tiny_map, nao, nao_set, small_params, reference_dijkstra):
    params = replace(small_params, heuristic=kind, initial_epsilon=1.0, forward_search=False)
    planner = FootstepPlanner(tiny_map, nao, params, footstep_set=nao_set)
    plan = planner.plan(START, GOAL)
    opt = reference_dijkstra(planner.build(START, GOAL))
    assert plan.status == "exact" and plan.cost == pytest.approx(opt, rel=1e-9)


def test_heading_factors_bound_every_step(tiny_map, nao, nao_set, small_params):
    """``c ≥ α_j·|Δm| + β_j·|Δθ|`` on every step of the table, recomputed here directly."""
    from passo.footsteps.heading_bound import heading_factors
    from passo.footsteps.heuristics import stance_offsets
    table = FootstepPlanner(tiny_map, nao, small_params, footstep_set=nao_set).table
    _, w = stance_factor(table, nao.separation)
    pairs = heading_factors(table, w)
    assert len(pairs) >= 2 and all(a > 0 and b > 0 for a, b in pairs)
    lat = table.lattice
    for k, (dix, diy, nb, cost, _) in enumerate(table.forward):
        b, swing = divmod(k, 2)
        t0, t1 = b * lat.angle_step, nb * lat.angle_step
        x0, y0 = stance_offsets(np.array(t0), np.array(1 - swing), w)
        x1, y1 = stance_offsets(t1, np.full(len(nb), swing), w)
        dm = np.hypot(dix * lat.cell_size + x1 - x0, diy * lat.cell_size + y1 - y0)
        dt = np.abs(np.angle(np.exp(1j * (t1 - t0))))
        for a, be in pairs:
            assert np.all(cost >= a * dm + be * dt - 1e-9)
