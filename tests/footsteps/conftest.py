"""Fixtures of the footstep tests: small synthetic maps, the NAO spec, an exact sole check."""

from __future__ import annotations

import heapq
import math
from collections.abc import Callable

import numpy as np
import pytest

from passo.footsteps import FootSpec, FootstepPlannerParams, nao_footstep_set
from passo.world.floor_map import FloorMap


def _exact_free(fm: FloorMap, x: float, y: float, yaw: float, length: float, width: float) -> bool:
    """Sole rectangle vs every blocked cell square, by the separating axis theorem.

    Independent of the planner's check: it never reads the distance field. Touching counts
    as collision; any part of the sole off the map counts as collision.
    """
    a, b = 0.5 * length, 0.5 * width
    c, s = math.cos(yaw), math.sin(yaw)
    u, v = np.array([c, s]), np.array([-s, c])
    corners = np.array([x, y]) + np.array([[a, b], [-a, b], [-a, -b], [a, -b]]) @ np.stack([u, v])
    lo, hi = fm.bounds
    if (corners < lo).any() or (corners > hi).any():
        return False
    r = fm.resolution
    blocked = np.argwhere(fm.blocked)  # (iy, ix)
    if len(blocked) == 0:
        return True
    sq_lo = fm.origin + blocked[:, ::-1] * r  # (M, 2) lower-left corners
    near = np.hypot(*(sq_lo + 0.5 * r - [x, y]).T) <= math.hypot(a, b) + r
    sq_lo = sq_lo[near]
    if len(sq_lo) == 0:
        return True
    sq = sq_lo[:, None, :] + r * np.array([[0, 0], [1, 0], [1, 1], [0, 1]])[None]  # (M, 4, 2)
    eps = 1e-12
    for axis in (np.array([1.0, 0.0]), np.array([0.0, 1.0]), u, v):
        pr = corners @ axis
        ps = sq @ axis
        sep = (ps.min(axis=1) > pr.max() + eps) | (ps.max(axis=1) < pr.min() - eps)
        if sep.all():
            return True
        sq = sq[~sep]
    return len(sq) == 0


@pytest.fixture(scope="session")
def exact_sole_free() -> Callable[..., bool]:
    """``exact_sole_free(floor_map, x, y, yaw, length, width) -> bool``."""
    return _exact_free


@pytest.fixture(scope="session")
def nao() -> FootSpec:
    return FootSpec.nao()


@pytest.fixture(scope="session")
def nao_set():
    return nao_footstep_set()


@pytest.fixture(scope="session")
def small_params() -> FootstepPlannerParams:
    """A coarse lattice so exhaustive searches stay small."""
    return FootstepPlannerParams(cell_size=0.02, num_angle_bins=16, heuristic="euclidean",
                                 forward_search=True, time_limit=30.0)


def make_map(w_m: float, h_m: float, res: float = 0.02, boxes: tuple = ()) -> FloorMap:
    """A map ``w_m × h_m`` [m] with occupied axis-aligned boxes ``(x0, y0, x1, y1)`` [m]."""
    occ = np.zeros((round(h_m / res), round(w_m / res)), dtype=bool)
    for x0, y0, x1, y1 in boxes:
        occ[round(y0 / res):round(y1 / res), round(x0 / res):round(x1 / res)] = True
    return FloorMap.from_occupancy(occ, res, (0.0, 0.0))


@pytest.fixture(scope="session")
def map_factory() -> Callable[..., FloorMap]:
    return make_map


def dijkstra_cost(graph) -> float:
    """Exhaustive Dijkstra on a search graph (same edges as the planner's search)."""
    return _dijkstra(graph, stop_at_target=True).get(graph.target, math.inf)


def costs_from_root(graph) -> dict[int, float]:
    """Dijkstra from the root over the whole reachable graph: the exact cost of every state."""
    return _dijkstra(graph, stop_at_target=False)


def _dijkstra(graph, *, stop_at_target: bool) -> dict[int, float]:
    dist = {graph.root: 0.0}
    heap = [(0.0, graph.root)]
    done = set()
    while heap:
        d, s = heapq.heappop(heap)
        if s in done:
            continue
        if s == graph.target and stop_at_target:
            return {s: d}
        done.add(s)
        ids, costs, _ = graph.expand(s)
        for n, c in zip(ids, costs):
            nd = d + c
            if nd < dist.get(n, math.inf):
                dist[n] = nd
                heapq.heappush(heap, (nd, n))
    return dist


@pytest.fixture(scope="session")
def reference_dijkstra() -> Callable[..., float]:
    return dijkstra_cost


@pytest.fixture(scope="session")
def exhaustive_costs() -> Callable[..., dict[int, float]]:
    """``exhaustive_costs(graph)``: exact cost from the root of every reachable state."""
    return costs_from_root
