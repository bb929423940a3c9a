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


class TinyGraph:
    """S=0 → A=1 (1), S → B=2 (2), A → C=3 (2), B → C (0.5), C → G=4 (3); optimum S-B-C-G 5.5.

    ``h(B) = 2`` is admissible (B's cost-to-go is 3.5) but not consistent (B → C costs 0.5 and
    ``h(C) = 0``): C is expanded first through A, and only re-opening it finds the optimum.
    """

    root, target = 0, 4
    edges = {0: [(1, 1.0), (2, 2.0)], 1: [(3, 2.0)], 2: [(3, 0.5)], 3: [(4, 3.0)], 4: []}
    hv = {0: 0.0, 1: 0.0, 2: 2.0, 3: 0.0, 4: 0.0}

    def heuristic_of_root(self) -> float:
        return 0.0

    def expand(self, s):
        e = self.edges[s]
        return [n for n, _ in e], [c for _, c in e], [self.hv[n] for n, _ in e]


def test_eps_one_reopens_for_an_inconsistent_admissible_heuristic():
    res = ara_star(TinyGraph(), ARAStarOptions(initial_epsilon=1.0))
    assert res.cost == pytest.approx(5.5) and res.path == [0, 2, 3, 4]
