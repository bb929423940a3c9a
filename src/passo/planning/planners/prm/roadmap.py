"""A roadmap for PRM and PRM*: milestones, edges, connected components, shortest paths.

Components are a union-find over milestone ids; shortest paths use scipy's Dijkstra on the
sparse edge matrix (the graph search is a library's job).
"""

from __future__ import annotations

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import dijkstra

from passo.planning.nearest import StateArray
from passo.planning.spaces.base import StateSpace


class Roadmap:
    """Milestones with undirected weighted edges."""

    def __init__(self, space: StateSpace) -> None:
        self.space = space
        self.nodes = StateArray(space, 512)
        self._uf: list[int] = []
        self.degree: list[int] = []
        self.ei: list[int] = []
        self.ej: list[int] = []
        self.ew: list[float] = []

    def __len__(self) -> int:
        return self.nodes.n

    def add(self, states: np.ndarray) -> np.ndarray:
        idx = self.nodes.add(states)
        self._uf.extend(int(i) for i in idx)
        self.degree.extend(0 for _ in idx)
        return idx

    def find(self, i: int) -> int:
        uf = self._uf
        root = i
        while uf[root] != root:
            root = uf[root]
        while uf[i] != root:
            uf[i], i = root, uf[i]
        return root

    def connect(self, i: int, j: int) -> None:
        w = float(self.space.distance(self.nodes.states[i], self.nodes.states[j]))
        self.ei.append(i)
        self.ej.append(j)
        self.ew.append(w)
        self.degree[i] += 1
        self.degree[j] += 1
        ri, rj = self.find(i), self.find(j)
        if ri != rj:
            self._uf[ri] = rj

    def same_component(self, i: int, j: int) -> bool:
        return self.find(i) == self.find(j)

    def shortest_path(self, s: int, g: int) -> tuple[np.ndarray | None, float]:
        """States of the shortest path ``s → g`` and its length (``None, inf`` if none)."""
        n = len(self)
        if not self.ei:
            return None, float("inf")
        w = np.maximum(np.asarray(self.ew), 1e-12)
        m = coo_matrix((w, (self.ei, self.ej)), shape=(n, n)).tocsr()
        dist, pred = dijkstra(m, directed=False, indices=s, return_predecessors=True)
        if not np.isfinite(dist[g]):
            return None, float("inf")
        ids = [g]
        while ids[-1] != s:
            ids.append(int(pred[ids[-1]]))
        return self.nodes.states[ids[::-1]].copy(), float(dist[g])
