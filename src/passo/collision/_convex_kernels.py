"""The frame of :class:`~passo.collision.moving_scene.MovingObjectsScene`, in one compiled call.

Why compiled (numba ``@njit(cache=True)``) and hand-written: a frame of I-COLLIDE's N-body
case holds ~1,000 objects and a few hundred candidate pairs, each needing only a few hundred
floating-point operations. In numpy every step is a call on a small array (~µs of overhead
each) and coal can be called only pair by pair from Python (~10 µs a call), which held the
numpy version to ~370 frames/s; here the whole frame is one call.

1. **Broad phase** — a uniform grid of cubes of edge ``cell`` (the largest bounding diameter):
   two objects whose bounding spheres meet have their centres in the same or in adjacent cells.
   The objects stay sorted by cell key from frame to frame, re-sorted by *insertion sort*, which
   costs ``O(n + moves)`` on the nearly sorted list temporal coherence leaves (the trick of
   I-COLLIDE's sweep-and-prune; Cohen, Lin, Manocha & Ponamgi 1995). An object's own cell and
   the 13 adjacent cells "ahead" of it are five ranges of the sorted keys, swept with five
   forward-only pointers; pairs whose bounding spheres meet are the candidates.
2. **Narrow phase** — :func:`passo.collision._gjk.gjk_pair` per candidate pair of vertex sets,
   warm-started from the pair's simplex of the previous frame (vertex indices, re-posed: the
   coherence of I-COLLIDE's closest-feature tracking). It ends on a proof — apart or ``tol``
   deep — or returns the pair AMBIGUOUS (within ``tol`` of touching, flat simplex), as does
   every pair with a shape that is not a vertex set; the caller asks coal for those.
"""

from __future__ import annotations

import numba as nb
import numpy as np

from passo.collision._gjk import AMBIGUOUS, gjk_pair

_BITS = 21
_OFF = 1 << (_BITS - 1)


@nb.njit(cache=True)
def _cell_keys(p, cell, keys):
    lim = _OFF - 2
    for i in range(p.shape[0]):
        k = np.int64(0)
        for ax in range(3):
            c = np.floor(p[i, ax] / cell)
            c = min(max(c, -lim), lim)
            k = (k << _BITS) | (np.int64(c) + _OFF)
        keys[i] = k


@nb.njit(cache=True)
def _resort(order, keys):
    """Insertion sort of ``order`` by ``keys`` (nearly sorted: O(n + moves)); heap sort if not."""
    n = order.shape[0]
    moves = 0
    limit = 16 * n + 64
    for s in range(1, n):
        o = order[s]
        k = keys[o]
        t = s - 1
        while t >= 0 and keys[order[t]] > k:
            order[t + 1] = order[t]
            t -= 1
            moves += 1
        order[t + 1] = o
        if moves > limit:
            _heap_sort(order, keys)
            return


@nb.njit(cache=True)
def _heap_sort(order, keys):
    """Sort ``order`` by ``keys[order]`` in ``O(n log n)`` (hand-written: numba's own sorts are
    slow to compile)."""
    n = order.shape[0]
    for start in range(n // 2 - 1, -1, -1):
        _sift(order, keys, start, n)
    for end in range(n - 1, 0, -1):
        order[0], order[end] = order[end], order[0]
        _sift(order, keys, 0, end)


@nb.njit(cache=True)
def _sift(order, keys, root, end):
    while True:
        child = 2 * root + 1
        if child >= end:
            return
        if child + 1 < end and keys[order[child + 1]] > keys[order[child]]:
            child += 1
        if keys[order[root]] >= keys[order[child]]:
            return
        order[root], order[child] = order[child], order[root]
        root = child


@nb.njit(cache=True)
def broad_phase(p, radius, cell, order):
    """Sorted pair codes ``i * n + j`` (i < j) of objects whose bounding spheres meet.

    The cell key orders cells lexicographically by (x, y, z) index, so the three cells
    ``(a, b, c−1 … c+1)`` of a row are consecutive keys: an object's 13 cells "ahead" (half of
    its 26 neighbours, so each pair is met once) and the rest of its own cell are five ranges of
    the sorted keys. Their bounds only move forward as the sweep goes along the sorted objects,
    so five pointers find them all in ``O(n)``.
    """
    n = p.shape[0]
    keys = np.empty(n, dtype=np.int64)
    _cell_keys(p, cell, keys)
    _resort(order, keys)
    sk = keys[order]
    # the five ranges [lo, hi) of sorted objects each object looks at (own row first)
    lo = np.empty((n, 5), dtype=np.int64)
    hi = np.empty((n, 5), dtype=np.int64)
    row = (0, 1 << _BITS, (1 << (2 * _BITS)) - (1 << _BITS), 1 << (2 * _BITS),
           (1 << (2 * _BITS)) + (1 << _BITS))
    a1 = a2 = a3 = a4 = 0
    b0 = b1 = b2 = b3 = b4 = 0
    total = 0
    for s in range(n):
        k = sk[s]
        while b0 < n and sk[b0] <= k + 1:  # own cell (after s) and the next one in its row
            b0 += 1
        a1, b1 = _advance(sk, k + row[1] - 1, a1, b1)
        a2, b2 = _advance(sk, k + row[2] - 1, a2, b2)
        a3, b3 = _advance(sk, k + row[3] - 1, a3, b3)
        a4, b4 = _advance(sk, k + row[4] - 1, a4, b4)
        lo[s, 0], lo[s, 1], lo[s, 2], lo[s, 3], lo[s, 4] = s + 1, a1, a2, a3, a4
        hi[s, 0], hi[s, 1], hi[s, 2], hi[s, 3], hi[s, 4] = b0, b1, b2, b3, b4
        total += (b0 - s - 1) + (b1 - a1) + (b2 - a2) + (b3 - a3) + (b4 - a4)
    first = np.empty(total, dtype=np.int64)  # candidate pairs (first < second)
    second = np.empty(total, dtype=np.int64)
    m = 0
    for s in range(n):
        i = order[s]
        for r in range(5):
            for t in range(lo[s, r], hi[s, r]):
                j = order[t]
                dx = p[j, 0] - p[i, 0]
                dy = p[j, 1] - p[i, 1]
                dz = p[j, 2] - p[i, 2]
                rr = radius[i] + radius[j]
                if dx * dx + dy * dy + dz * dz <= rr * rr:
                    first[m], second[m] = min(i, j), max(i, j)
                    m += 1
    return _pair_codes(first, second, m, n)


@nb.njit(cache=True)
def _pair_codes(first, second, m, n):
    """The ``m`` pairs as sorted codes ``first * n + second``: a counting sort on ``first``, then
    an insertion sort of each (short) run."""
    start = np.zeros(n + 1, dtype=np.int64)
    for k in range(m):
        start[first[k] + 1] += 1
    for i in range(n):
        start[i + 1] += start[i]
    codes = np.empty(m, dtype=np.int64)
    fill = start[:n].copy()
    for k in range(m):
        codes[fill[first[k]]] = first[k] * n + second[k]
        fill[first[k]] += 1
    for i in range(n):
        for s in range(start[i] + 1, start[i + 1]):
            c = codes[s]
            t = s - 1
            while t >= start[i] and codes[t] > c:
                codes[t + 1] = codes[t]
                t -= 1
            codes[t + 1] = c
    return codes


@nb.njit(cache=True)
def _advance(sk, first, a, b):
    """Move the range [a, b) of sorted keys forward to the keys ``first … first + 2``."""
    n = sk.shape[0]
    while a < n and sk[a] < first:
        a += 1
    b = max(a, b)
    while b < n and sk[b] <= first + 2:
        b += 1
    return a, b


@nb.njit(cache=True)
def scene_frame(R, p, V, nV, radius, convex, cell, tol_abs, tol_rel, order, prev_codes, prev_ns,
                prev_idx):
    """One frame: ``(ok, codes, status, ns, idx, support calls)``; ``ok`` False: non-finite poses.

    ``codes`` are the sorted candidate pair codes ``i * n + j``, ``status`` APART / COLLIDE /
    AMBIGUOUS per pair, ``ns, idx (m, 8)`` each pair's simplex (vertex indices in i, then in j)
    for the next frame's warm start, matched to the pair through ``prev_codes``. ``order`` (the
    objects sorted by cell) is kept up to date in place.
    """
    n = p.shape[0]
    for i in range(n):
        for r in range(3):
            if not np.isfinite(p[i, r]):
                return False, prev_codes, prev_ns, prev_ns, prev_idx, 0
            for c in range(3):
                if not np.isfinite(R[i, r, c]):
                    return False, prev_codes, prev_ns, prev_ns, prev_idx, 0
    codes = broad_phase(p, radius, cell, order)
    m = codes.shape[0]
    status = np.empty(m, dtype=np.int64)
    ns_out = np.zeros(m, dtype=np.int64)
    idx = np.zeros((m, 8), dtype=np.int64)
    IA = np.empty(4, dtype=np.int64)
    IB = np.empty(4, dtype=np.int64)
    W = np.empty((4, 3))
    T = np.empty((4, 3))
    support_calls = 0
    q = 0
    nprev = prev_codes.shape[0]
    for k in range(m):
        c = codes[k]
        i = c // n
        j = c - i * n
        if not (convex[i] and convex[j]):
            status[k] = AMBIGUOUS
            continue
        while q < nprev and prev_codes[q] < c:
            q += 1
        ns = 0
        if q < nprev and prev_codes[q] == c:
            ns = prev_ns[q]
            for t in range(ns):
                IA[t], IB[t] = prev_idx[q, t], prev_idx[q, 4 + t]
        tol = tol_abs + tol_rel * (radius[i] + radius[j] + abs(p[i, 0]) + abs(p[i, 1]) + abs(p[i, 2]))
        st, ns1, it = gjk_pair(V, nV, R, p, i, j, IA, IB, ns, tol, W, T)
        if st == AMBIGUOUS and ns > 0:  # the warm start led astray: once more from scratch
            support_calls += it
            st, ns1, it = gjk_pair(V, nV, R, p, i, j, IA, IB, 0, tol, W, T)
        status[k] = st
        support_calls += it
        ns_out[k] = ns1
        for t in range(ns1):
            idx[k, t], idx[k, 4 + t] = IA[t], IB[t]
    return True, codes, status, ns_out, idx, support_calls
