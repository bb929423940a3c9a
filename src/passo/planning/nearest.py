"""Nearest neighbours by vectorized brute force in the space's own metric.

Brute force over a growing array is exact in every metric the spaces define (wrapping angles,
quaternion angles, weighted compounds) — a KD-tree is not, for SO(2)/SO(3) parts — and one
numpy distance call over a few thousand states costs tens of microseconds, below the cost of
the validity checks it serves. OMPL's default (GNAT) is a tree because its states come one at a
time; here a planner asks for many queries at once.
"""

from __future__ import annotations

import numpy as np

from passo.planning.spaces.base import StateSpace


class StateArray:
    """A growing ``(n, dim)`` array of states with nearest-neighbour queries.

    Args:
        space: the metric.
        capacity: initial number of rows (doubles when full).
    """

    def __init__(self, space: StateSpace, capacity: int = 256) -> None:
        self.space = space
        self._x = np.empty((capacity, space.dim))
        self.n = 0

    @property
    def states(self) -> np.ndarray:
        """The stored states, ``(n, dim)`` (a view)."""
        return self._x[: self.n]

    def __len__(self) -> int:
        return self.n

    def add(self, states: np.ndarray) -> np.ndarray:
        """Append ``states (k, dim)`` (or one state); return their indices."""
        s = np.atleast_2d(states)
        k = len(s)
        if self.n + k > len(self._x):
            grown = np.empty((max(2 * len(self._x), self.n + k), self.space.dim))
            grown[: self.n] = self._x[: self.n]
            self._x = grown
        self._x[self.n : self.n + k] = s
        idx = np.arange(self.n, self.n + k)
        self.n += k
        return idx

    def distances(self, q: np.ndarray, mask: np.ndarray | None = None) -> np.ndarray:
        """``(m, n)`` distances from queries ``q (m, dim)`` to every stored state."""
        q = np.atleast_2d(q)
        d = self.space.distance(self.states[None, :, :], q[:, None, :])
        if mask is not None:
            d = np.where(mask[None, : self.n], d, np.inf)
        return d

    def nearest(self, q: np.ndarray, mask: np.ndarray | None = None) -> np.ndarray:
        """Index of the nearest stored state for each query, ``(m,)``."""
        return np.argmin(self.distances(q, mask), axis=1)

    def k_nearest(self, q: np.ndarray, k: int, mask: np.ndarray | None = None) -> list[np.ndarray]:
        """Per query, the indices of its ``k`` nearest (sorted by distance, finite only)."""
        d = self.distances(q, mask)
        k = min(k, self.n)
        if k <= 0:
            return [np.zeros(0, int) for _ in range(len(d))]
        part = np.argpartition(d, k - 1, axis=1)[:, :k]
        out = []
        for row, p in zip(d, part):
            p = p[np.argsort(row[p], kind="stable")]
            out.append(p[np.isfinite(row[p])])
        return out

    def within(self, q: np.ndarray, r: float, mask: np.ndarray | None = None) -> list[np.ndarray]:
        """Per query, the indices within distance ``r`` (sorted by distance)."""
        d = self.distances(q, mask)
        out = []
        for row in d:
            idx = np.nonzero(row <= r)[0]
            out.append(idx[np.argsort(row[idx], kind="stable")])
        return out
