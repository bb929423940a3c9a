"""ARA* on small graphs against Dijkstra: optimality at ε = 1, the ε bound, infeasibility."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest

from passo.errors import InvalidArgument
from passo.footsteps import ARAStarOptions, ara_star


class GridGraph:
    """8-connected grid with random blocked cells; root top-left, target bottom-right."""

    def __init__(self, n: int, blocked: np.ndarray) -> None:
        self.n, self.blocked = n, blocked
        self.root, self.target = 0, n * n - 1

    def h(self, s: int) -> float:
        y, x = divmod(s, self.n)
        return math.hypot(self.n - 1 - x, self.n - 1 - y)

    def heuristic_of_root(self) -> float:
        return self.h(self.root)

    def expand(self, s):
        y, x = divmod(s, self.n)
        ids, costs, hs = [], [], []
        for dx in (-1, 0, 1):
            for dy in (-1, 0, 1):
                nx, ny = x + dx, y + dy
                if (dx or dy) and 0 <= nx < self.n and 0 <= ny < self.n and not self.blocked[ny, nx]:
                    k = ny * self.n + nx
                    ids.append(k)
                    costs.append(math.hypot(dx, dy))
                    hs.append(self.h(k))
        return ids, costs, hs


def dijkstra(graph) -> float:
    import heapq

    dist, heap, done = {graph.root: 0.0}, [(0.0, graph.root)], set()
    while heap:
        d, s = heapq.heappop(heap)
        if s in done:
            continue
        if s == graph.target:
            return d
        done.add(s)
        for k, c, _ in zip(*graph.expand(s)):
            if d + c < dist.get(k, math.inf):
                dist[k] = d + c
                heapq.heappush(heap, (d + c, k))
    return math.inf


@pytest.fixture(scope="module", params=range(6))
def graph(request):
    rng = np.random.default_rng(request.param)
    n = 40
    blocked = rng.random((n, n)) < 0.3
    blocked[0, 0] = blocked[-1, -1] = False
    return GridGraph(n, blocked)


def test_eps_one_is_optimal(graph):
    opt = dijkstra(graph)
    r = ara_star(graph, ARAStarOptions(initial_epsilon=1.0, time_limit=30))
    if math.isinf(opt):
        assert r.status == "infeasible" and r.path == []
    else:
        assert r.status == "exact" and r.cost == pytest.approx(opt)
        assert r.path[0] == graph.root and r.path[-1] == graph.target


def test_anytime_costs_decrease_within_bound(graph):
    opt = dijkstra(graph)
    seen = []
    r = ara_star(graph, ARAStarOptions(initial_epsilon=3.0, epsilon_decrease=0.5, time_limit=30), seen.append)
    if math.isinf(opt):
        assert r.status == "infeasible"
        return
    assert seen == r.solutions and len(seen) >= 2
    costs = [s.cost for s in seen]
    assert all(b <= a + 1e-9 for a, b in itertools.pairwise(costs))
    for s in seen:
        assert s.cost <= s.epsilon * opt + 1e-9
    assert seen[-1].epsilon == 1.0 and seen[-1].cost == pytest.approx(opt)
    assert all(b.expansions >= a.expansions for a, b in itertools.pairwise(seen))


def test_weighted_astar_single_search(graph):
    r = ara_star(graph, ARAStarOptions(initial_epsilon=2.0, until_first_solution=True, time_limit=30))
    assert len(r.solutions) <= 1


def test_bad_options():
    with pytest.raises(InvalidArgument):
        ARAStarOptions(initial_epsilon=0.5)
    with pytest.raises(InvalidArgument):
        ARAStarOptions(time_limit=float("nan"))
    with pytest.raises(InvalidArgument):
        ARAStarOptions(time_limit=-1)
