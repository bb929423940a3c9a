"""Heuristics: consistency of the Euclidean kinds (with the turn bound), walls in path_cost."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from passo.errors import UnknownName
from passo.footsteps import FootstepPlanner, Heuristic

START, GOAL = (0.25, 0.45, 0.0), (1.05, 0.45, 1.0)


@pytest.mark.parametrize("kind", ["euclidean", "euclidean_step"])
@pytest.mark.parametrize("forward", [True, False])
def test_consistent_on_every_sampled_edge(kind, forward, map_factory, nao, nao_set, small_params):
    fm = map_factory(1.3, 0.9, 0.02, ((0.55, 0.30, 0.66, 0.62),))
    params = replace(small_params, heuristic=kind, forward_search=forward)
    graph = FootstepPlanner(fm, nao, params, footstep_set=nao_set).build(START, GOAL)
    rng = np.random.default_rng(1)
    frontier = [graph.root]
    h = {graph.root: graph.heuristic_of_root(), graph.target: 0.0}
    checked = 0
    for _ in range(300):
        s = frontier[int(rng.integers(len(frontier)))]
        ids, costs, hs = graph.expand(s)
        for n, c, hn in zip(ids, costs, hs):
            assert h[s] <= c + hn + 1e-9, (s, n, h[s], c, hn)
            h[n] = hn
            checked += 1
        frontier += [n for n in ids if n >= 0]
    assert checked > 1000


def test_turn_bound_counts_steps(map_factory):
    h = Heuristic("euclidean", [(0.0, 0.0)], step_cost=0.05, max_step=0.2, target_yaw=0.0,
                  max_turn=0.5, min_step_cost=0.14)
    assert h.turn_bound([0.0, 0.4, 0.6, -1.4, np.pi]).tolist() == pytest.approx(
        [0.0, 0.14, 0.28, 0.42, 7 * 0.14])
    assert h.with_turn([0.0], [0.0], [np.pi])[0] == pytest.approx(7 * 0.14)


def test_path_cost_sees_the_wall(map_factory):
    fm = map_factory(2.0, 1.0, 0.02, ((0.98, 0.0, 1.02, 0.8),))  # wall with a gap at the top
    h = Heuristic("path_cost", [(1.5, 0.2)], step_cost=0.0, max_step=0.2, floor_map=fm,
                  inradius=0.04, cell=0.02, root=(0.5, 0.2))
    e = Heuristic("euclidean", [(1.5, 0.2)], step_cost=0.0, max_step=0.2)
    around = h([0.5], [0.2])[0]
    assert around > e([0.5], [0.2])[0] + 0.5  # up through the gap and back down: ~1.64 m
    assert h([1.5], [0.25])[0] == pytest.approx(e([1.5], [0.25])[0], abs=0.03)


def test_unknown_heuristic():
    with pytest.raises(UnknownName, match="heuristic"):
        Heuristic("bogus", [(0, 0)], step_cost=0.0, max_step=0.1)
