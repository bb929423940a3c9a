"""The open list of the compiled ARA*: a bucket queue with a small exact heap in front (numba).

A search of the built-in room keeps ~0.7 M entries open; in one 4-ary heap each pop sifts an
entry down ~10 levels of a 20 MB array, a chain of dependent cache misses, and half the pops
are stale duplicates (ARA* pushes a state again when its ``g`` improves): the sifts took half
the search's time. Here the keys ``f`` are cut into buckets of width ``δ``:

* the **hot heap** (4-ary, exact on the full key ``(f, h, g, s)``) holds the entries of the
  buckets already taken in — a few hundred entries, cache-resident;
* every other entry waits, unsorted, in its bucket if the bucket lies in a window of ``M``
  buckets: a singly linked list of **chunks** of ``CHUNK`` entries, each entry one 32-byte row
  ``(f, h, g, s)`` (a push appends to the bucket's first chunk, an O(1) write), or else in
  an **overflow heap** (an exact 4-ary heap: high ε spreads the keys ``g + ε·h`` widely).

Before a pop, the lowest non-empty bucket ``L`` is taken into the hot heap for as long as the
hot heap's minimum does not lie below it; then that minimum is the queue's minimum (every
entry outside the hot heap lies in bucket ``L`` or above, or in the overflow beyond the
window). When the window is empty it moves to the overflow's minimum, and the overflow
entries that fall inside are spread into buckets. Keys pushed below the window's start
(an inflated heuristic is not monotone) go straight to the hot heap. So the order of the pops
is exactly that of one heap over the same keys — which the search's tests check against the
Python reference loop. Written by hand: numba has no priority queue.

The chunks matter for speed: taking a bucket in reads its entries row after row, one
dependent cache miss per chunk (the next chunk prefetched), where a list of single entries
over parallel arrays cost one miss per entry and field — with a free list threaded through
the entries, another miss per push (perf: a fifth of the search's time on the built-in room).

Layout: ``Q = (hot f, h, g, s, rows, chunk meta, free chunks, heads, over f, h, g, s, qs)``:
``rows`` holds ``4·CHUNK`` floats per chunk (the state id as a float, exact below 2⁵³),
``chunk meta`` the next chunk of each chunk, ``free chunks`` a stack of chunk indices,
``heads`` ``(first chunk, its fill)`` per bucket (a bucket's other chunks are full; the fill
beside the head keeps a push's look-ups in one small array);
``qs`` = ``[hot_n, chunks_used, free_n, over_n, base, low, count, hi, dropped]`` (``hi``: at
least the highest bucket holding entries; ``dropped``: stale entries dropped while taking
buckets in, see :func:`q_ready_live`).
"""

from __future__ import annotations

import numba
import numpy as np

from passo.footsteps.heap_ops import key_less, prefetch, sift_down_from, sift_up

Q_HOT_N, Q_USED, Q_NFREE, Q_OVER_N, Q_BASE, Q_LOW, Q_COUNT, Q_HI, Q_DROPPED = range(9)
N_QS = 9
Q_QS = 12  # position of qs in Q
WINDOW = 1 << 16  # buckets in the window (64 cost units: the key spread of ε = 8 on the room)
WIDTH = 1.0 / 1024  # bucket width δ in cost units (~700 pops per bucket at ε = 1 on the room)
_PER_COST = 1.0 / WIDTH
CHUNK = 16  # entries per chunk: 512 bytes of rows (8 cache lines)


def new_queue(cap_hot: int, cap_pool: int, cap_over: int) -> tuple[np.ndarray, ...]:
    """An empty queue with the given capacities (``cap_pool`` in chunks)."""
    f8, i8 = np.float64, np.int64
    qs = np.zeros(N_QS, dtype=i8)
    return (np.zeros(cap_hot, f8), np.zeros(cap_hot, f8), np.zeros(cap_hot, f8), np.zeros(cap_hot, i8),
            np.zeros(4 * CHUNK * cap_pool, f8), np.zeros(cap_pool, i8), np.zeros(cap_pool, i8),
            np.full(2 * WINDOW, -1, dtype=i8),
            np.zeros(cap_over, f8), np.zeros(cap_over, f8), np.zeros(cap_over, f8), np.zeros(cap_over, i8), qs)


def capacities(Q: tuple[np.ndarray, ...]) -> tuple[int, int, int]:
    """``(hot, pool chunks, overflow)`` capacities."""
    return len(Q[0]), len(Q[6]), len(Q[8])


def grown(Q: tuple[np.ndarray, ...], need: int) -> tuple[np.ndarray, ...]:
    """A copy of ``Q`` whose every part has room for ``need`` more entries (same contents)."""
    qs = Q[Q_QS]

    def bigger(arrs: tuple[np.ndarray, ...], cap: int, new_cap: int, used: int) -> list[np.ndarray]:
        # only the used prefix is copied: the rest of a fresh array stays untouched, unmapped
        if new_cap == cap:
            return list(arrs)
        out = []
        for a in arrs:
            per = len(a) // cap
            b = np.zeros(per * new_cap, dtype=a.dtype)
            b[:per * used] = a[:per * used]
            out.append(b)
        return out

    def doubled(cap: int, live: int) -> int:
        new_cap = cap
        while live + need > new_cap:
            new_cap *= 2
        return new_cap

    cap_hot, cap_pool, cap_over = capacities(Q)
    # the room q_room asks for: the hot heap for every entry, a chunk per new or overflow entry
    live_chunks = int(qs[Q_USED]) - int(qs[Q_NFREE])
    hot = bigger(Q[0:4], cap_hot, doubled(cap_hot, int(qs[Q_COUNT])), int(qs[Q_HOT_N]))
    # chunks below chunks_used hold the live ones (and the free stack's first free_n entries)
    pool = bigger(Q[4:7], cap_pool, doubled(cap_pool, live_chunks + int(qs[Q_OVER_N])), int(qs[Q_USED]))
    over = bigger(Q[8:12], cap_over, doubled(cap_over, int(qs[Q_OVER_N])), int(qs[Q_OVER_N]))
    return (*hot, *pool, Q[7], *over, qs)


def with_room(Q: tuple[np.ndarray, ...], need: int) -> tuple[np.ndarray, ...]:
    """``Q`` itself if every part can take ``need`` more entries, else :func:`grown`."""
    return Q if q_room(Q, need) else grown(Q, need)


@numba.njit(cache=True, inline="always")
def q_room(Q, need):
    """Whether ``Q`` can take ``need`` more entries (else :func:`grown`): the hot heap must have
    room for every entry (taking a bucket in moves all of its entries there, however many),
    the pool a chunk for each new entry and for each overflow entry (moving the window spreads
    the overflow into buckets), the overflow heap for the new entries."""
    qs = Q[Q_QS]
    pool_room = (len(Q[6]) - qs[Q_USED]) + qs[Q_NFREE]
    return (qs[Q_COUNT] + need <= len(Q[0]) and pool_room >= need + qs[Q_OVER_N]
            and qs[Q_OVER_N] + need <= len(Q[8]))


@numba.njit(cache=True, inline="always")
def _bucket(f):
    return np.int64(f * _PER_COST)  # f ≥ 0: truncation is the floor


@numba.njit(cache=True, inline="always")
def q_clear(Q):
    """Empty the queue (capacities kept)."""
    heads, qs = Q[7], Q[Q_QS]
    if qs[Q_COUNT] > qs[Q_HOT_N] + qs[Q_OVER_N]:  # entries wait in buckets: drop the lists
        for b in range(len(heads)):
            heads[b] = -1
    qs[Q_HOT_N] = 0
    qs[Q_USED] = 0
    qs[Q_NFREE] = 0
    qs[Q_OVER_N] = 0
    qs[Q_COUNT] = 0


@numba.njit(cache=True, inline="always")
def _hot(Q):
    return (Q[0], Q[1], Q[2], Q[3])


@numba.njit(cache=True, inline="always")
def _over(Q):
    return (Q[8], Q[9], Q[10], Q[11])


@numba.njit(cache=True, inline="always")
def _to_bucket(Q, b, f, h, g, s):
    rows, meta, free, heads, qs = Q[4], Q[5], Q[6], Q[7], Q[Q_QS]
    k = 2 * (b & (WINDOW - 1))
    c = heads[k]
    i = heads[k + 1]
    if c < 0 or i == CHUNK:  # a new first chunk: a free one, else the next unused
        n = qs[Q_NFREE]
        if n > 0:
            c2 = free[n - 1]
            qs[Q_NFREE] = n - 1
        else:
            c2 = qs[Q_USED]
            qs[Q_USED] = c2 + 1
        meta[c2] = c
        heads[k] = c2
        c = c2
        i = 0
    heads[k + 1] = i + 1
    r = 4 * (c * CHUNK + i)
    rows[r] = f
    rows[r + 1] = h
    rows[r + 2] = g
    rows[r + 3] = s


@numba.njit(cache=True, inline="always")
def q_push(Q, f, h, g, s):
    """Add the entry ``(f, h, g, s)``."""
    qs = Q[Q_QS]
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


_NO_G = np.zeros(0)
_NO_STAMP = np.zeros(0, dtype=np.int64)


@numba.njit(cache=True, inline="always")
def q_ready(Q):
    """Make the minimum the hot heap's top; False if the queue is empty."""
    return q_ready_live(Q, _NO_G, _NO_STAMP, 0)  # no state table: nothing is dropped


@numba.njit(cache=True, inline="always")
def q_ready_live(Q, g, closed, stamp):
    """:func:`q_ready` for a search whose entries are state ids with slots ``g[s]``,
    ``closed[s]`` (a dense state table): entries already stale when their bucket is taken in —
    a smaller ``g`` found since, or closed in this iteration (``closed[s] == stamp``) — are
    dropped there and counted in ``qs[Q_DROPPED]``, instead of entering the hot heap to be
    popped and skipped one by one. Staleness never reverts within an iteration (``g`` only
    drops, a closed state stays closed), so the live entries come out in the same order."""
    qs = Q[Q_QS]
    if qs[Q_COUNT] == 0:
        return False
    if qs[Q_HOT_N] > 0 and qs[Q_COUNT] == qs[Q_HOT_N]:
        return True
    return _settle(Q, g, closed, stamp)


_DROP_AHEAD = 16  # entries ahead whose state records the intake prefetches


@numba.njit(cache=True, _nrt=False, nogil=True)
def _settle(Q, g_of, closed_of, stamp):
    """Take buckets (and the overflow) in until the hot heap's top is the minimum (compiled
    without reference counting, as its caller :func:`~passo.footsteps.search_kernel.improve`:
    unpacking the queue's tuples per entry would otherwise cost an incref/decref pair each)."""
    rows, meta, free, heads, qs = Q[4], Q[5], Q[6], Q[7], Q[Q_QS]
    hot = _hot(Q)
    over = _over(Q)
    while True:
        low = qs[Q_LOW]
        end = qs[Q_BASE] + WINDOW
        while low < end and heads[2 * (low & (WINDOW - 1))] < 0:
            low += 1
        qs[Q_LOW] = low
        if low < end:
            if qs[Q_HOT_N] > 0 and _bucket(hot[0][0]) < low:
                return True
            k = 2 * (low & (WINDOW - 1))
            c = heads[k]
            fill = heads[k + 1]
            heads[k] = -1
            n = qs[Q_HOT_N]
            live = len(g_of) > 0
            while c >= 0:
                nxt = meta[c]
                if nxt >= 0:  # the next chunk's rows (8 floats a cache line), while this one is taken in
                    for r in range(4 * nxt * CHUNK, 4 * (nxt + 1) * CHUNK, 8):
                        prefetch(rows, r)
                r = 4 * c * CHUNK
                if live:
                    for i in range(min(fill, _DROP_AHEAD)):
                        prefetch(g_of, np.int64(rows[r + 4 * i + 3]))
                for i in range(fill):
                    s = np.int64(rows[r + 3])
                    if live:
                        if i + _DROP_AHEAD < fill:
                            prefetch(g_of, np.int64(rows[r + 4 * (i + _DROP_AHEAD) + 3]))
                        if rows[r + 2] > g_of[s] or closed_of[s] == stamp:
                            qs[Q_DROPPED] += 1
                            qs[Q_COUNT] -= 1
                            r += 4
                            continue
                    sift_up(hot, n, rows[r], rows[r + 1], rows[r + 2], s)
                    n += 1
                    r += 4
                free[qs[Q_NFREE]] = c
                qs[Q_NFREE] += 1
                c = nxt
                fill = CHUNK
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
    qs = Q[Q_QS]
    n = qs[Q_HOT_N] - 1
    qs[Q_HOT_N] = n
    qs[Q_COUNT] -= 1
    if n > 0:
        hot = _hot(Q)
        sift_down_from(hot, n, 0, hot[0][n], hot[1][n], hot[2][n], hot[3][n])


@numba.njit(cache=True, _nrt=False, nogil=True)
def q_entries(Q, out_g, out_h, out_s):
    """Every entry's ``(g, h, s)`` into ``out_g, out_h, out_s`` (length ≥ the count); returns
    the count."""
    qs = Q[Q_QS]
    n = 0
    for i in range(qs[Q_HOT_N]):
        out_g[n], out_h[n], out_s[n] = Q[2][i], Q[1][i], Q[3][i]
        n += 1
    for i in range(qs[Q_OVER_N]):
        out_g[n], out_h[n], out_s[n] = Q[10][i], Q[9][i], Q[11][i]
        n += 1
    rows, meta, heads = Q[4], Q[5], Q[7]
    if n < qs[Q_COUNT]:
        for b in range(0, len(heads), 2):
            c = heads[b]
            fill = heads[b + 1]
            while c >= 0:
                r = 4 * c * CHUNK
                for i in range(fill):
                    out_g[n], out_h[n], out_s[n] = rows[r + 2], rows[r + 1], np.int64(rows[r + 3])
                    n += 1
                    r += 4
                c = meta[c]
                fill = CHUNK
    return n
