"""The open list of the compiled ARA*: a bucket queue with a small exact heap in front (numba).

A search of the built-in room keeps ~0.7 M entries open; in one 4-ary heap each pop sifts an
entry down ~10 levels of a 20 MB array, a chain of dependent cache misses, and half the pops
are stale duplicates (ARA* pushes a state again when its ``g`` improves): the sifts took half
the search's time. Here the keys ``f`` are cut into buckets of width ``δ``:

* the **hot heap** (4-ary, exact on the full key ``(f, h, g, s)``) holds the entries of the
  buckets already taken in — a few hundred entries, cache-resident;
* every other entry waits, unsorted, in the singly linked list of its bucket (over an entry
  pool: a push is an O(1) append) if its bucket lies in a window of ``M`` buckets, or else in
  an **overflow heap** (an exact 4-ary heap: high ε spreads the keys ``g + ε·h`` widely).

Before a pop, the lowest non-empty bucket ``L`` is taken into the hot heap for as long as the
hot heap's minimum does not lie below it; then that minimum is the queue's minimum (every
entry outside the hot heap lies in bucket ``L`` or above, or in the overflow beyond the
window). When the window is empty it moves to the overflow's minimum, and the overflow
entries that fall inside are spread into buckets. Keys pushed below the window's start
(an inflated heuristic is not monotone) go straight to the hot heap. So the order of the pops
is exactly that of one heap over the same keys — which the search's tests check against the
Python reference loop. Written by hand: numba has no priority queue.

Layout: ``Q = (hot f, h, g, s, pool f, h, g, s, next, heads, over f, h, g, s, qs)``;
``qs`` = ``[hot_n, pool_used, pool_free_head, pool_free_n, over_n, base, low, count, hi]``
(``hi``: at least the highest bucket holding entries).
"""

from __future__ import annotations

import numba
import numpy as np

from passo.footsteps.heap_ops import key_less, sift_down_from, sift_up

Q_HOT_N, Q_USED, Q_FREE, Q_NFREE, Q_OVER_N, Q_BASE, Q_LOW, Q_COUNT, Q_HI = range(9)
N_QS = 9
WINDOW = 1 << 16  # buckets in the window (64 cost units: the key spread of ε = 8 on the room)
WIDTH = 1.0 / 1024  # bucket width δ in cost units (~700 pops per bucket at ε = 1 on the room)
_PER_COST = 1.0 / WIDTH


def new_queue(cap_hot: int, cap_pool: int, cap_over: int) -> tuple[np.ndarray, ...]:
    """An empty queue with the given capacities."""
    f8, i8 = np.float64, np.int64
    qs = np.zeros(N_QS, dtype=i8)
    qs[Q_FREE] = -1
    return (np.zeros(cap_hot, f8), np.zeros(cap_hot, f8), np.zeros(cap_hot, f8), np.zeros(cap_hot, i8),
            np.zeros(cap_pool, f8), np.zeros(cap_pool, f8), np.zeros(cap_pool, f8), np.zeros(cap_pool, i8),
            np.zeros(cap_pool, i8), np.full(WINDOW, -1, dtype=i8),
            np.zeros(cap_over, f8), np.zeros(cap_over, f8), np.zeros(cap_over, f8), np.zeros(cap_over, i8), qs)


def capacities(Q: tuple[np.ndarray, ...]) -> tuple[int, int, int]:
    """``(hot, pool, overflow)`` capacities."""
    return len(Q[0]), len(Q[4]), len(Q[10])


def grown(Q: tuple[np.ndarray, ...], need: int) -> tuple[np.ndarray, ...]:
    """A copy of ``Q`` whose every part has room for ``need`` more entries (same contents)."""
    qs = Q[14]
    parts = []
    for lo, hi, used in ((0, 4, int(qs[Q_HOT_N])), (4, 9, int(qs[Q_USED])), (10, 14, int(qs[Q_OVER_N]))):
        cap = len(Q[lo])
        live = used if lo != 4 else used - int(qs[Q_NFREE])
        new_cap = cap
        while live + need > new_cap:  # the pool's room: unused slots plus its free list
            new_cap *= 2
        arrs = []
        for a in Q[lo:hi]:
            if new_cap == cap:
                arrs.append(a)
            else:
                b = np.zeros(new_cap, dtype=a.dtype)
                b[:used] = a[:used]
                arrs.append(b)
        parts.append(arrs)
    return (*parts[0], *parts[1], Q[9], *parts[2], qs)


def with_room(Q: tuple[np.ndarray, ...], need: int) -> tuple[np.ndarray, ...]:
    """``Q`` itself if every part can take ``need`` more entries, else :func:`grown`."""
    return Q if q_room(Q, need) else grown(Q, need)


@numba.njit(cache=True, inline="always")
def q_room(Q, need):
    """Whether every part of ``Q`` can take ``need`` more entries (else :func:`grown`)."""
    qs = Q[14]
    pool_room = (len(Q[4]) - qs[Q_USED]) + qs[Q_NFREE]
    return qs[Q_HOT_N] + need <= len(Q[0]) and pool_room >= need and qs[Q_OVER_N] + need <= len(Q[10])


@numba.njit(cache=True, inline="always")
def _bucket(f):
    return np.int64(f * _PER_COST)  # f ≥ 0: truncation is the floor


@numba.njit(cache=True, inline="always")
def q_clear(Q):
    """Empty the queue (capacities kept)."""
    heads, qs = Q[9], Q[14]
    if qs[Q_COUNT] > qs[Q_HOT_N] + qs[Q_OVER_N]:  # entries wait in buckets: drop the lists
        for b in range(len(heads)):
            heads[b] = -1
    qs[Q_HOT_N] = 0
    qs[Q_USED] = 0
    qs[Q_FREE] = -1
    qs[Q_NFREE] = 0
    qs[Q_OVER_N] = 0
    qs[Q_COUNT] = 0


@numba.njit(cache=True, inline="always")
def _hot(Q):
    return (Q[0], Q[1], Q[2], Q[3])


@numba.njit(cache=True, inline="always")
def _over(Q):
    return (Q[10], Q[11], Q[12], Q[13])


@numba.njit(cache=True, inline="always")
def _to_bucket(Q, b, f, h, g, s):
    pf, ph, pg, ps, nxt, heads, qs = Q[4], Q[5], Q[6], Q[7], Q[8], Q[9], Q[14]
    e = qs[Q_FREE]
    if e >= 0:
        qs[Q_FREE] = nxt[e]
        qs[Q_NFREE] -= 1
    else:
        e = qs[Q_USED]
        qs[Q_USED] += 1
    pf[e], ph[e], pg[e], ps[e] = f, h, g, s
    k = b & (WINDOW - 1)
    nxt[e] = heads[k]
    heads[k] = e


@numba.njit(cache=True, inline="always")
def q_push(Q, f, h, g, s):
    """Add the entry ``(f, h, g, s)``."""
    qs = Q[14]
    b = _bucket(f)
    if qs[Q_COUNT] == 0:  # an empty queue: its window starts at this entry
        qs[Q_BASE] = b
        qs[Q_LOW] = b
        qs[Q_HI] = b
    qs[Q_COUNT] += 1
    if b < qs[Q_BASE] and qs[Q_HI] - b < WINDOW:  # the window can move down to this entry
        qs[Q_BASE] = b
    if b < qs[Q_BASE]:
        n = qs[Q_HOT_N]
        qs[Q_HOT_N] = n + 1
        sift_up(_hot(Q), n, f, h, g, s)
    elif b < qs[Q_BASE] + WINDOW:
        _to_bucket(Q, b, f, h, g, s)
        if b < qs[Q_LOW]:
            qs[Q_LOW] = b
        if b > qs[Q_HI]:
            qs[Q_HI] = b
    else:
        n = qs[Q_OVER_N]
        qs[Q_OVER_N] = n + 1
        sift_up(_over(Q), n, f, h, g, s)


@numba.njit(cache=True, inline="always")
def q_ready(Q):
    """Make the minimum the hot heap's top; False if the queue is empty."""
    qs = Q[14]
    if qs[Q_COUNT] == 0:
        return False
    if qs[Q_HOT_N] > 0 and qs[Q_COUNT] == qs[Q_HOT_N]:
        return True
    return _settle(Q)


@numba.njit(cache=True)
def _settle(Q):
    """Take buckets (and the overflow) in until the hot heap's top is the minimum."""
    pf, ph, pg, ps, nxt, heads, qs = Q[4], Q[5], Q[6], Q[7], Q[8], Q[9], Q[14]
    hot = _hot(Q)
    over = _over(Q)
    while True:
        low = qs[Q_LOW]
        end = qs[Q_BASE] + WINDOW
        while low < end and heads[low & (WINDOW - 1)] < 0:
            low += 1
        qs[Q_LOW] = low
        if low < end:
            if qs[Q_HOT_N] > 0 and _bucket(hot[0][0]) < low:
                return True
            k = low & (WINDOW - 1)
            e = heads[k]
            heads[k] = -1
            n = qs[Q_HOT_N]
            while e >= 0:
                sift_up(hot, n, pf[e], ph[e], pg[e], ps[e])
                n += 1
                e2 = nxt[e]
                nxt[e] = qs[Q_FREE]
                qs[Q_FREE] = e
                qs[Q_NFREE] += 1
                e = e2
            qs[Q_HOT_N] = n
            continue
        # no entry in the window: the hot heap's top, unless the overflow holds a smaller one
        if qs[Q_OVER_N] == 0:
            return qs[Q_HOT_N] > 0
        if qs[Q_HOT_N] > 0 and key_less(hot[0][0], hot[1][0], hot[2][0], hot[3][0],
                                        over[0][0], over[1][0], over[2][0], over[3][0]):
            return True
        b0 = _bucket(over[0][0])  # the next window starts at the overflow's minimum
        qs[Q_BASE] = b0
        qs[Q_LOW] = b0
        qs[Q_HI] = b0
        while qs[Q_OVER_N] > 0 and _bucket(over[0][0]) < b0 + WINDOW:
            n = qs[Q_OVER_N] - 1
            f, h, g, s = over[0][0], over[1][0], over[2][0], over[3][0]
            qs[Q_OVER_N] = n
            if n > 0:
                sift_down_from(over, n, 0, over[0][n], over[1][n], over[2][n], over[3][n])
            b = _bucket(f)
            _to_bucket(Q, b, f, h, g, s)
            if b > qs[Q_HI]:
                qs[Q_HI] = b


@numba.njit(cache=True, inline="always")
def q_pop(Q):
    """Remove the minimum (after :func:`q_ready` returned True)."""
    qs = Q[14]
    n = qs[Q_HOT_N] - 1
    qs[Q_HOT_N] = n
    qs[Q_COUNT] -= 1
    if n > 0:
        hot = _hot(Q)
        sift_down_from(hot, n, 0, hot[0][n], hot[1][n], hot[2][n], hot[3][n])


@numba.njit(cache=True)
def q_entries(Q, out_g, out_s):
    """Every entry's ``(g, s)`` into ``out_g, out_s`` (length ≥ the count); returns the count."""
    qs = Q[14]
    n = 0
    for i in range(qs[Q_HOT_N]):
        out_g[n], out_s[n] = Q[2][i], Q[3][i]
        n += 1
    for i in range(qs[Q_OVER_N]):
        out_g[n], out_s[n] = Q[12][i], Q[13][i]
        n += 1
    heads, nxt = Q[9], Q[8]
    if n < qs[Q_COUNT]:
        for b in range(len(heads)):
            e = heads[b]
            while e >= 0:
                out_g[n], out_s[n] = Q[6][e], Q[7][e]
                n += 1
                e = nxt[e]
    return n
