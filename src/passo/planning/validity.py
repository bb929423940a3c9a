"""State validity and batched motion validation.

A validity function maps a batch of states ``(N, dim)`` to ``(N,)`` bool. The
:class:`MotionValidator` discretizes motions at a resolution of ``fraction × max extent``
(OMPL's longest valid segment fraction, default 0.01) and, unlike OMPL's
DiscreteMotionValidator, which calls the checker once per state, checks the interpolated states
of one motion — or of many motions — in a few batched calls. States are checked in bisection
(van der Corput) order in chunks that grow geometrically, so a motion that hits an obstacle is
usually rejected after the first small chunk, as OMPL's bisection does, while a free motion
costs only a handful of calls.
"""

from __future__ import annotations

import functools
from collections.abc import Callable

import numpy as np

from passo.errors import InvalidArgument
from passo.planning.spaces.base import StateSpace

ValidityFn = Callable[[np.ndarray], np.ndarray]

#: OMPL's default longest valid segment fraction.
LONGEST_VALID_SEGMENT_FRACTION = 0.01


def vectorize_validity(is_valid_one: Callable[[np.ndarray], bool]) -> ValidityFn:
    """Wrap a one-state check ``(dim,) -> bool`` as a batch check ``(N, dim) -> (N,)``."""

    def batch(states: np.ndarray) -> np.ndarray:
        return np.fromiter((bool(is_valid_one(s)) for s in states), dtype=bool, count=len(states))

    return batch


@functools.lru_cache(maxsize=4096)
def _bisection_order(n: int) -> np.ndarray:
    o = _bisection_order_uncached(n)
    o.setflags(write=False)
    return o


def bisection_order(n: int) -> np.ndarray:
    """Indices ``1..n``: the end first, then midpoints breadth-first (bisection order)."""
    return _bisection_order(int(n))


def _bisection_order_uncached(n: int) -> np.ndarray:
    if n <= 0:
        return np.zeros(0, dtype=int)
    # the end state first, then breadth-first midpoints of [1, n]
    out: list[int] = []
    seen = np.zeros(n + 1, bool)
    queue = [(1, n)]
    out.append(n)
    seen[n] = True
    while queue:
        nxt = []
        for lo, hi in queue:
            if hi - lo < 1:
                continue
            mid = (lo + hi) // 2
            if not seen[mid]:
                seen[mid] = True
                out.append(mid)
            nxt.append((lo, mid))
            nxt.append((mid + 1, hi))
        queue = nxt
    rest = np.nonzero(~seen[1:])[0] + 1
    return np.concatenate([np.asarray(out, dtype=int), rest])


class MotionValidator:
    """Counts and batches validity checks of states and straight-line motions.

    Args:
        space: the state space.
        is_valid: the batch validity function ``(N, dim) -> (N,)`` bool.
        resolution: longest valid segment as a fraction of the space's extent (0.01).
        first_chunk: states per motion checked in the first call; later chunks grow by
            ``chunk_growth``.
            ``None`` checks every state of the motions in one call.
    """

    def __init__(
        self,
        space: StateSpace,
        is_valid: ValidityFn,
        *,
        resolution: float = LONGEST_VALID_SEGMENT_FRACTION,
        first_chunk: int | None = 4,
        chunk_growth: int = 4,
    ) -> None:
        if not (0.0 < resolution < 1.0):
            raise InvalidArgument(f"motion resolution must be in (0, 1), got {resolution}")
        self.space = space
        self.is_valid_fn = is_valid
        self.segment = resolution * space.max_extent
        self.first_chunk = first_chunk
        if chunk_growth < 2:
            raise InvalidArgument(f"chunk growth must be >= 2, got {chunk_growth}")
        self.chunk_growth = int(chunk_growth)
        self.state_checks = 0
        self.calls = 0

    def states_valid(self, states: np.ndarray) -> np.ndarray:
        """Validity (bounds and the user's function) of ``(N, dim)`` states, one call."""
        states = np.atleast_2d(states)
        if len(states) == 0:
            return np.zeros(0, bool)
        ok = self.space.satisfies_bounds(states)
        if ok.all():  # the common case, without the masking
            self.calls += 1
            self.state_checks += len(states)
            return np.array(self.is_valid_fn(states), dtype=bool).reshape(-1)
        if np.any(ok):
            self.calls += 1
            self.state_checks += int(ok.sum())
            res = np.asarray(self.is_valid_fn(states[ok]), dtype=bool).reshape(-1)
            ok = ok.copy()
            ok[ok] = res
        return ok

    def segment_count(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        """OMPL's ``validSegmentCount``: ``ceil(d / segment)``, at least 1."""
        d = self.space.distance(a, b)
        return np.maximum(1, np.ceil(d / self.segment - 1e-12)).astype(int)

    def motions_valid(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        """``(M,)`` bool: each straight motion ``a[i] → b[i]`` is valid (end state included,
        start assumed valid), checked for all motions together."""
        a = np.atleast_2d(a)
        b = np.atleast_2d(b)
        m = len(a)
        if m == 0:
            return np.zeros(0, bool)
        counts = self.segment_count(a, b)
        if m == 1:
            return np.array([self._one_motion(a[0], b[0], int(counts[0]))])
        orders = [bisection_order(int(c)) for c in counts]
        alive = np.ones(m, bool)
        pos = np.zeros(m, int)
        chunk = self.first_chunk or int(counts.max())
        while True:
            rows, ts = [], []
            for i in np.nonzero(alive & (pos < counts))[0]:
                sel = orders[i][pos[i] : pos[i] + chunk]
                pos[i] += len(sel)
                rows.append(np.full(len(sel), i))
                ts.append(sel / counts[i])
            if not rows:
                break
            r = np.concatenate(rows)
            t = np.concatenate(ts)
            ok = self.states_valid(self.space.interpolate(a[r], b[r], t))
            bad = np.unique(r[~ok])
            alive[bad] = False
            chunk *= self.chunk_growth
        return alive

    def _one_motion(self, a: np.ndarray, b: np.ndarray, n: int) -> bool:
        order = bisection_order(n)
        pos = 0
        chunk = self.first_chunk or n
        while pos < n:
            sel = order[pos : pos + chunk]
            pos += len(sel)
            if not np.all(self.states_valid(self.space.interpolate(a, b, sel / n))):
                return False
            chunk *= self.chunk_growth
        return True

    def motion_valid(self, a: np.ndarray, b: np.ndarray) -> bool:
        """One motion ``a → b`` is valid."""
        return bool(self.motions_valid(np.asarray(a)[None], np.asarray(b)[None])[0])

    def last_valid(self, a: np.ndarray, b: np.ndarray) -> tuple[bool, np.ndarray, float]:
        """Check ``a → b`` from the start; return ``(valid, last valid state, its fraction)``.

        The states are checked in order in growing chunks (OMPL's ``checkMotion`` with
        ``lastValid``); the last valid state is the one before the first invalid one.
        """
        n = int(self.segment_count(a, b))
        done = 0
        chunk = self.first_chunk or n
        while done < n:
            idx = np.arange(done + 1, min(n, done + chunk) + 1)
            ok = self.states_valid(self.space.interpolate(a, b, idx / n))
            if not np.all(ok):
                k = int(np.argmin(ok))
                j = int(idx[k]) - 1
                t = j / n
                return False, (np.array(a, dtype=float) if j == 0 else self.space.interpolate(a, b, t)), t
            done = int(idx[-1])
            chunk *= self.chunk_growth
        return True, np.array(b, dtype=float), 1.0

    def path_valid(self, path: np.ndarray) -> bool:
        """Every state and every motion of ``path (K, dim)`` is valid."""
        path = np.atleast_2d(path)
        if not np.all(self.states_valid(path[:1])):
            return False
        return bool(np.all(self.motions_valid(path[:-1], path[1:])))
