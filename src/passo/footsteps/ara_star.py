"""Anytime Repairing A* (Likhachev, Gordon & Thrun 2003) over integer states.

ARA* runs weighted A* searches with keys ``f(s) = g(s) + ε·h(s)`` for a decreasing ε. Within
one search a state is expanded at most once; a state whose ``g`` drops after its expansion goes
to INCONS instead of OPEN, and the next search starts from OPEN ∪ INCONS re-keyed with the new
ε, reusing every ``g`` found so far. Each search ends when ``g(target) ≤ min f(OPEN)``; with a
consistent ``h`` its solution costs at most ``ε`` times the optimum. The search at ε = 1
re-opens closed states whose ``g`` drops (as plain A* does), so its solution is optimal under
any admissible ``h``, consistent or not. ε starts at
``initial_epsilon`` and decreases by ``epsilon_decrease`` (SBPL's 0.2) down to ``final_epsilon``
while time remains. Plain A* is ``initial_epsilon = 1``; weighted A* is a single search
(``until_first_solution``). If OPEN empties without reaching the target, every reachable state
has been expanded and the problem is infeasible.

Written by hand because SBPL has no Python binding; the loop is lean (ints in a binary heap,
ties broken towards smaller ``h``, dicts for ``g`` and back pointers, lazy deletion of stale
heap entries) and the graph supplies
successors in batches (``expand`` returns all successors of a state at once, computed with numpy).
"""

from __future__ import annotations

import gc
import heapq
import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any, Protocol

import numpy as np

from passo.errors import InvalidArgument
from passo.validate import FINITE, POSITIVE, Range, check_fields

#: The default work budget of the anytime search: states expanded over all its ε iterations.
#: About 7 s of CPU on the built-in room with passo-mini (~1 M expansions/s: the anchor's 7 s
#: wall-clock limit), but the same on every machine and under any load.
DEFAULT_MAX_EXPANSIONS = 7_000_000


class SearchGraph(Protocol):
    """What ARA* searches: a root, a target and batched successors in search direction."""

    root: int
    target: int

    def expand(self, s: int) -> tuple[list[int], list[float], list[float]]:
        """Successor ids, edge costs and successor heuristic values of state ``s``."""
        ...

    def heuristic_of_root(self) -> float:
        """``h`` of the root."""
        ...

    def heuristic_of(self, ids: list[int]) -> list[float]:
        """``h`` of states (needed to resume a search after the target moved)."""
        ...

    def target_links(self) -> dict[int, float]:
        """States with an edge to the target, and its cost (needed to resume)."""
        ...


@dataclass(frozen=True)
class Solution:
    """One solution of the anytime search."""

    epsilon: float
    cost: float
    time_s: float
    expansions: int
    path: list[int] = field(default_factory=list, repr=False)  # root → target; only for on_solution


@dataclass
class SearchTree:
    """What a search leaves behind: ``g``, ``h``, back pointers, OPEN and INCONS.

    Rooted at the graph's root, it stays valid while the graph does; when only the *target*
    moves (the start under a backward search, the goal under a forward one) the search can
    resume from it (see :func:`ara_star`'s ``resume``), as AD* does after a start move.
    """

    g: dict[int, float]
    h: dict[int, float]
    bp: dict[int, int]
    in_open: dict[int, float]
    incons: set[int]


@dataclass
class SearchResult:
    """Outcome of a search: status, the path (root → target) and statistics."""

    status: str
    path: list[int]
    cost: float
    epsilon: float
    expansions: int
    time_s: float
    solutions: list[Solution] = field(default_factory=list)
    # a SearchTree, or a CompiledTree from passo.footsteps.compiled_search (the compiled search)
    tree: SearchTree | Any = None
    #: why the search ended: "final_epsilon", "first_solution", "exhausted" (every reachable
    #: state expanded), "max_expansions" (the work budget) or "time_limit" (the clock)
    stopped_by: str = ""


@dataclass(frozen=True)
class ARAStarOptions:
    """ARA* settings (defaults: Hornung's footstep_planner and SBPL's ARAPlanner).

    Attributes:
        initial_epsilon: ε of the first search (anchor: 8; ≥ 1).
        epsilon_decrease: ε decrement between searches (SBPL: 0.2).
        final_epsilon: Smallest ε (1 = optimal).
        time_limit: Wall-clock limit [s] (anchor: 7 s), or ``None``: none. A search stopped by
            the clock depends on the machine's load; one stopped by ``max_expansions`` does not.
        until_first_solution: Stop after the first solution (weighted A*).
        max_expansions: Work budget: states expanded over all the ε iterations (default
            :data:`DEFAULT_MAX_EXPANSIONS`; ``None``: no limit). The search stops at the first check (every few thousand expansions) at or
            past it, so the same budget gives the same result on any machine.
    """

    initial_epsilon: float = 8.0
    epsilon_decrease: float = 0.2
    final_epsilon: float = 1.0
    time_limit: float | None = None
    until_first_solution: bool = False
    max_expansions: int | None = DEFAULT_MAX_EXPANSIONS

    def __post_init__(self) -> None:
        check_fields(self, {"initial_epsilon": FINITE, "final_epsilon": FINITE,
                            "epsilon_decrease": POSITIVE,
                            "time_limit": Range(lo=0.0, lo_open=True, none_ok=True, unit="s"),
                            "max_expansions": Range(lo=1, integer=True, none_ok=True)})
        if self.final_epsilon < 1.0 or self.initial_epsilon < self.final_epsilon:
            raise InvalidArgument(
                f"need 1 ≤ final_epsilon ≤ initial_epsilon, got final {self.final_epsilon}, "
                f"initial {self.initial_epsilon}")

    @property
    def deadline_s(self) -> float:
        """The wall-clock limit [s] (``inf`` without one)."""
        return math.inf if self.time_limit is None else float(self.time_limit)

    @property
    def budget(self) -> float:
        """The expansion budget (``inf`` without one)."""
        return math.inf if self.max_expansions is None else float(self.max_expansions)


def ara_star(graph: SearchGraph, options: ARAStarOptions,
             on_solution: Callable[[Solution], None] | None = None, *,
             resume: SearchTree | None = None) -> SearchResult:
    """Run ARA* on ``graph`` (see :func:`_ara_star`); the cyclic garbage collector is paused
    meanwhile: the search allocates millions of small acyclic tuples, which would otherwise
    trigger full collections over the growing heap again and again.

    ``resume``: the tree of an earlier search on the same graph whose target has moved. Its
    ``g`` values (costs from the root) still hold; the target is re-linked to every state
    already reached, OPEN ∪ INCONS is re-keyed with the new heuristic and the search goes on
    from there with ε reset to ``initial_epsilon``. It is consumed (mutated).
    """
    enabled = gc.isenabled()
    gc.disable()
    try:
        return _ara_star(graph, options, on_solution, resume)
    finally:
        if enabled:
            gc.enable()


def _path(bp: dict[int, int], root: int, target: int) -> list[int]:
    """The states from ``root`` to ``target`` along the back pointers."""
    path = [target]
    while path[-1] != root:
        path.append(bp[path[-1]])
    path.reverse()
    return path


def _rekey(in_open: dict[int, float], h: dict[int, float], eps: float) -> list[tuple[float, float, float, int]]:
    """OPEN as a heap keyed ``g + ε·h``: a sorted list is a valid heap, and numpy sorts fast."""
    S = np.fromiter(in_open.keys(), dtype=np.int64, count=len(in_open))
    G = np.fromiter(in_open.values(), dtype=float, count=len(in_open))
    H = np.fromiter((h[s] for s in in_open), dtype=float, count=len(in_open))
    F = G + eps * H
    order = np.lexsort((S, G, H, F))
    return list(zip(F[order].tolist(), H[order].tolist(), G[order].tolist(), S[order].tolist()))


def _ara_star(graph: SearchGraph, options: ARAStarOptions,
              on_solution: Callable[[Solution], None] | None = None,
              resume: SearchTree | None = None) -> SearchResult:
    """Run ARA* on ``graph``; every improved solution goes to ``on_solution`` and the result.

    Returns:
        :class:`SearchResult` with status ``"exact"`` (a solution was found), ``"timeout"``
        (time ran out first) or ``"infeasible"`` (the reachable space was exhausted).
    """
    t0 = time.perf_counter()
    deadline = t0 + options.deadline_s
    budget = options.budget
    root, target = graph.root, graph.target
    INF = math.inf
    eps = float(options.initial_epsilon)
    if resume is None:
        g: dict[int, float] = {root: 0.0}
        h: dict[int, float] = {root: graph.heuristic_of_root(), target: 0.0}
        bp: dict[int, int] = {}
        open_heap: list[tuple[float, float, float, int]] = [(eps * h[root], h[root], 0.0, root)]
        in_open: dict[int, float] = {root: 0.0}  # states in OPEN, with their g when pushed
    else:
        g, h, bp = resume.g, resume.h, resume.bp
        g.pop(target, None)
        bp.pop(target, None)
        for s, c in graph.target_links().items():
            gs = g.get(s)
            if gs is not None and gs + c < g.get(target, INF):
                g[target] = gs + c
                bp[target] = s
        in_open = {s: g[s] for s in (set(resume.in_open) | resume.incons) if s != target}
        ids = list(in_open)
        h.update(zip(ids, graph.heuristic_of(ids)))
        h[target] = 0.0
        open_heap = _rekey(in_open, h, eps)
    incons: set[int] = set()
    solutions: list[Solution] = []
    expansions = 0
    status = "timeout"
    stopped_by = ""
    expand = graph.expand
    heappush, heappop = heapq.heappush, heapq.heappop
    perf = time.perf_counter

    while True:
        closed: set[int] = set()
        # At ε = 1 a state whose g drops after its expansion is re-opened (plain A*), so the
        # last search is optimal under any admissible h; with a consistent h it never happens.
        reopen = eps <= 1.0
        timed_out = exhausted = False
        while True:
            if not open_heap:
                exhausted = True
                break
            f, _, gs, s = open_heap[0]
            if gs > g[s] or s in closed:
                heappop(open_heap)
                continue
            if g.get(target, INF) <= f:
                break
            heappop(open_heap)
            closed.add(s)
            del in_open[s]
            expansions += 1
            if not expansions & 63 and (expansions >= budget or perf() > deadline):
                timed_out = True
                stopped_by = "max_expansions" if expansions >= budget else "time_limit"
                in_open[s] = gs  # not expanded after all: it stays in OPEN for a resumption
                closed.discard(s)
                heappush(open_heap, (f, h[s], gs, s))
                break
            ids, costs, hs = expand(s)
            for n, c, hn in zip(ids, costs, hs):
                ng = gs + c
                if ng < g.get(n, INF):
                    g[n] = ng
                    bp[n] = s
                    h[n] = hn
                    if n in closed and not reopen:
                        incons.add(n)
                    else:
                        closed.discard(n)
                        heappush(open_heap, (ng + eps * hn, hn, ng, n))
                        in_open[n] = ng
        found = g.get(target, INF) < INF
        if found and not timed_out and (not solutions or g[target] < solutions[-1].cost - 1e-12
                                         or eps < solutions[-1].epsilon):
            path = _path(bp, root, target) if on_solution is not None else []
            sol = Solution(eps, g[target], perf() - t0, expansions, path)
            solutions.append(sol)
            if on_solution is not None:
                on_solution(sol)
        if timed_out:
            break
        if exhausted and not found:
            status, stopped_by = "infeasible", "exhausted"
            break
        if options.until_first_solution or eps <= options.final_epsilon:
            stopped_by = "first_solution" if options.until_first_solution else "final_epsilon"
            break
        if perf() > deadline:
            stopped_by = "time_limit"
            break
        eps = max(options.final_epsilon, eps - options.epsilon_decrease)
        for s in incons:
            in_open[s] = g[s]
        incons = set()
        open_heap = _rekey(in_open, h, eps)

    if g.get(target, INF) < INF:
        path = _path(bp, root, target)
        last = solutions[-1] if solutions else Solution(eps, g[target], perf() - t0, expansions)
        tree = SearchTree(g, h, bp, in_open, incons)
        return SearchResult("exact", path, g[target], last.epsilon, expansions, perf() - t0, solutions,
                            tree, stopped_by)
    return SearchResult(status, [], INF, eps, expansions, perf() - t0, solutions,
                        SearchTree(g, h, bp, in_open, incons), stopped_by)
