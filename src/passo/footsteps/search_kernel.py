"""Compiled inner loop of ARA* on the footstep lattice (numba).

Why compiled: the Python loop of :mod:`passo.footsteps.ara_star` spends ~80 µs per expansion,
most of it in per-call overhead (a dozen small numpy calls per state for successors, sole
thresholds and the heuristic, tuples in :mod:`heapq`, dict look-ups), so it expands ~12 000
states per second; ARA* down to ε = 1 on the built-in room needs far more. Here one
``ImprovePath`` call of ARA* (Likhachev, Gordon & Thrun 2003) runs in machine code: the
successors from the step table, the sole test on the distance field (thresholds, then the
recursive split of Sprunk et al. for the undecided soles, depth first with early exit), the
heuristic, the open list (a bucket queue with an exact heap in front,
:mod:`passo.footsteps.bucket_queue`) and an open-addressing hash table of the states reached.

Semantics are those of :func:`passo.footsteps.ara_star._ara_star` (the same keys
``(g + ε·h, h, g, id)``, lazy deletion, INCONS, re-opening at ε = 1); the graph is the one
:meth:`passo.footsteps.environment.FootstepGraph.expand` defines (2D mode), which the tests
use as the independent reference. The driver (:mod:`passo.footsteps.compiled_search`) calls
:func:`improve` in chunks of expansions, checks the clock between them, and grows the arrays
when a kernel asks for it (codes ``GROW_*``). Written by hand: no library offers a
lattice-specific anytime search.

State table (parallel arrays over slots): ``keys`` (state id, -1 empty), ``g``, ``h``, ``bp``
(the parent's state id), ``flags`` (``OPEN``, ``INCONS``, ``MARK``, ``SEEN``), ``closed`` (the
stamp of the search that closed the state). Two layouts, the same semantics: an open-addressing
hash table, or a *dense* table (``keys`` and ``h`` empty: the slot is the state id, present if
``SEEN``; ``h`` evaluated again where needed), which a large search moves to when the lattice
fits (no probing, half the bytes per state). :func:`improve` is compiled without numba's
reference counting (``_nrt=False``; it allocates nothing) and everything it calls is inlined:
the increfs/decrefs of unpacking the array tuples in the hot loop were ~27 % of its time. Virtual ids: the root is ``N``, the target ``N + 1``, with
``N`` the number of lattice states. Open list: :mod:`passo.footsteps.bucket_queue` (keys
``(f, h, g, id)``, lexicographic). The two dependent cache misses of the loop — the popped
state's record and the successors' records — are prefetched (LLVM's ``prefetch``, see
:mod:`passo.footsteps.heap_ops`) while the previous work runs.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from passo.footsteps.bucket_queue import (
    Q_COUNT,
    Q_DROPPED,
    Q_HOT_N,
    Q_QS,
    q_clear,
    q_entries,
    q_pop,
    q_push,
    q_ready,
    q_ready_live,
    q_room,
)
from passo.footsteps.heap_ops import prefetch as _prefetch
from passo.footsteps.heap_ops import prefetch_l2 as _prefetch_l2

DONE, EXHAUSTED, BUDGET, GROW_TABLE, GROW_HEAP, GROW_INCONS = 0, 1, 2, 3, 4, 5
OPEN, INCONS, MARK, SEEN = 1, 2, 4, 8
# counters (an int64 array the kernels update in place)
C_HEAP, C_COUNT, C_EXP, C_INCONS = 0, 1, 2, 3
# diagnostics: stale heap entries popped, pushes, sole tests run, heuristic evaluations
C_STALE, C_PUSH, C_SOLE, C_HEVAL = 4, 5, 6, 7
# the smallest and largest lattice state id claimed in a dense table (what to clear for reuse)
C_LO, C_HI = 8, 9
N_COUNTERS = 10


@numba.njit(cache=True, inline="always")
def _prefetch_state(tab, key):
    """Prefetch the table record of state ``key`` (its dense slot, or its hash slot)."""
    keys = tab[0]
    if len(keys) == 0:
        if key < len(tab[4]):
            _prefetch(tab[4], key)
    else:
        _prefetch(keys, _slot_hash(key, len(keys) - 1))


@numba.njit(cache=True, inline="always")
def _prefetch_top(tab, Q):
    """Prefetch the table record of the queue's top state, which the next pop looks up: that
    look-up is a dependent miss in a table of hundreds of MB, issued here while the current
    state's successors are generated."""
    if Q[Q_QS][Q_HOT_N] > 0:
        _prefetch_state(tab, Q[3][0])


_AHEAD = 16  # how far ahead rekey prefetches the records of the states it visits


@numba.njit(cache=True, inline="always")
def _successor_group(s, nx, B, forward):
    """For lattice state ``s``: its cell ``(ix, iy)``, the row of the step table that expands
    it (``tstart[key]:tstart[key + 1]``) and the id ``base`` its successors' ids are offsets
    from (``base + tdid[j]``, the other side)."""
    side = s & 1
    rest = s >> 1
    b = rest % B
    cell = rest // B
    iy = cell // nx
    ix = cell - iy * nx
    new_side = 1 - side
    key = 2 * b + (new_side if forward else side)
    return ix, iy, key, cell * (2 * B) + new_side


@numba.njit(cache=True, inline="always")
def _slot_hash(key, mask):
    x = np.uint64(key)
    x ^= x >> np.uint64(33)
    x *= np.uint64(0xFF51AFD7ED558CCD)
    x ^= x >> np.uint64(29)
    return np.int64(x & np.uint64(mask))


@numba.njit(cache=True, inline="always")
def find(tab, key):
    """Slot of ``key``, or ``-1 - slot`` of the empty slot where it would go.

    A dense table (``keys`` empty) has one slot per state id: the slot is the id, present if
    its ``SEEN`` flag is set.
    """
    keys = tab[0]
    if len(keys) == 0:
        return key if tab[4][key] & SEEN else -1 - key
    mask = len(keys) - 1
    i = _slot_hash(key, mask)
    while True:
        k = keys[i]
        if k == key:
            return i
        if k == -1:
            return -1 - i
        i = (i + 1) & mask


@numba.njit(cache=True, inline="always")
def insert(tab, ctr, key):
    """Slot of ``key``, inserted (``g = ∞``) if new."""
    i = find(tab, key)
    if i >= 0:
        return i
    return _claim(tab, ctr, key, -1 - i)


@numba.njit(cache=True, inline="always")
def _claim(tab, ctr, key, i):
    """Put the new ``key`` in the empty slot ``i`` (``g = ∞``)."""
    keys, g, h, bp, flags, closed = tab
    if len(keys) > 0:
        keys[i] = key
    elif key < len(g) - 2:  # a lattice state (not the virtual root or target) of a dense table
        if key < ctr[C_LO]:
            ctr[C_LO] = key
        if key > ctr[C_HI]:
            ctr[C_HI] = key
    g[i] = math.inf
    if len(h) > 0:
        h[i] = 0.0
    bp[i] = -1
    flags[i] = SEEN
    closed[i] = 0
    ctr[C_COUNT] += 1
    return i


@numba.njit(cache=True)
def rehash(tab, new_tab):
    """Move every state of the hash table ``tab`` into the (larger, empty) ``new_tab``, a hash
    table or a dense one (whose stamps must fit its int16)."""
    keys, g, h, bp, flags, closed = tab
    nk, ng, nh, nbp, nfl, ncl = new_tab
    dense = len(nk) == 0
    for i in range(len(keys)):
        if keys[i] != -1:
            j = -1 - find(new_tab, keys[i])
            ng[j], nbp[j], nfl[j], ncl[j] = g[i], bp[i], flags[i], closed[i]
            if not dense:
                nk[j], nh[j] = keys[i], h[i]


@numba.njit(cache=True, inline="always")
def push(Q, ctr, f, hv, gv, s):
    """Add an open-list entry (:mod:`passo.footsteps.bucket_queue`)."""
    q_push(Q, f, hv, gv, s)
    ctr[C_HEAP] += 1
    ctr[C_PUSH] += 1


# --- the footstep graph ----------------------------------------------------------------------

@numba.njit(cache=True, inline="always")
def sole_free(x, y, yaw, Dp, P, ox, oy, res, hcd, tc, trc, tri, first_leaf, stack):
    """The recursive sole test (:meth:`SoleChecker.free`, mode ``"recursive"``) of one sole.

    A node is free if its circumcircle test passes, or if its incircle test finds no obstacle,
    it is no leaf and both halves are free: depth first over the split tree, stopping at the
    first node that is neither.
    """
    c, s = math.cos(yaw), math.sin(yaw)
    hp, wp = Dp.shape
    top = 0
    stack[0] = 0
    top = 1
    while top > 0:
        top -= 1
        i = stack[top]
        px = x + c * tc[i, 0] - s * tc[i, 1]
        py = y + s * tc[i, 0] + c * tc[i, 1]
        fx = (px - ox) / res
        fy = (py - oy) / res
        ix = math.floor(fx)
        iy = math.floor(fy)
        off = res * math.hypot(fx - ix - 0.5, fy - iy - 0.5)
        jx = int(ix) + P
        jy = int(iy) + P
        d = -math.inf
        if 0 <= jx < wp and 0 <= jy < hp:
            d = Dp[jy, jx]
        if d - off - hcd >= trc[i]:
            continue
        if d + off < tri[i] or i >= first_leaf:
            return False
        stack[top] = 2 * i + 1
        stack[top + 1] = 2 * i + 2
        top += 2
    return True


@numba.njit(cache=True, inline="always")
def heuristic(ix, iy, b, side, H):
    """``h`` of a lattice state (:meth:`Heuristic.at_cells`, from :meth:`Heuristic.kernel_pack`)."""
    (lx, ly, sx, sy, mx0, my0, rho, factor, offset, has_grid, G, W, FX, FY, SXc, SYc,
     ha, hb, hk, dth, turn, has_turn, dir_ux, dir_uy, dir_L, dir_alpha, dir_rx, dir_ry, has_dir,
     cut_idx, cut_T, cut_nx, has_cut, sl_S, sl_k, sl_cnx, sl_nq, has_slack) = H
    k = 2 * b + side
    x = lx[ix] + sx[k]
    y = ly[iy] + sy[k]
    dx = x - mx0
    dy = y - my0
    e = math.sqrt(dx * dx + dy * dy) - rho  # not hypot: a libm call, 2 % of the search
    if has_grid:
        fx = FX[ix] + SXc[k]
        fy = FY[iy] + SYc[k]
        i0 = int(fx)
        j0 = int(fy)
        wx = fx - i0
        wy = fy - j0
        a = j0 * W + i0
        g00, g10, g01, g11 = G[a], G[a + 1], G[a + W], G[a + W + 1]
        bot = g00 + wx * (g10 - g00)
        v = bot + wy * (g01 + wx * (g11 - g01) - bot)
        e = max(e, v)
    d = max(e, 0.0)
    out = max(d * factor - offset, 0.0)
    if has_slack:  # passo.footsteps.slack_field: α·d - κ + S(coarse cell, bin, side)
        out = max(out, d * factor - offset + sl_S[((iy // sl_k) * sl_cnx + ix // sl_k) * sl_nq + k])
    for j in range(len(ha)):
        out = max(out, ha[j] * d + hb[j] * dth[b] - hk[j])
    if has_turn:
        out = max(out, turn[b])
    if has_dir:  # passo.footsteps.heading_lattice: max_j α_j·u_j·(m - m*) + L_j(b, side)
        nn = len(dir_L) // len(dir_ux)
        nd = len(dir_ux)
        px = x - dir_rx
        py = y - dir_ry
        for j in range(nd):  # max, not a branch: the winner is unpredictable
            out = max(out, dir_alpha[j] * (dir_ux[j] * px + dir_uy[j] * py) + dir_L[k * nd + j])
        if has_cut:  # passo.footsteps.cut_bound: the same potentials through the highest cut below
            c = cut_idx[iy * cut_nx + ix]
            if c >= 0:
                base = c * len(dir_ux) * nn + k
                for j in range(len(dir_ux)):
                    out = max(out, dir_alpha[j] * (dir_ux[j] * px + dir_uy[j] * py) + cut_T[base + j * nn])
    return out


@numba.njit(cache=True, inline="always")
def _link_cost(link_ids, link_cost, s):
    """Cost of the edge ``s → target``, or -1 (binary search in the sorted ``link_ids``)."""
    lo, hi = 0, len(link_ids)
    while lo < hi:
        mid = (lo + hi) >> 1
        if link_ids[mid] < s:
            lo = mid + 1
        else:
            hi = mid
    if lo < len(link_ids) and link_ids[lo] == s:
        return link_cost[lo]
    return -1.0


@numba.njit(cache=True, inline="always")
def _relax(tab, Q, ctr, incons, ns_id, s, ng, eps, stamp, reopen, hv):
    _relax_slot(tab, Q, ctr, incons, insert(tab, ctr, ns_id), ns_id, s, ng, eps, stamp, reopen, hv)


@numba.njit(cache=True, inline="always")
def _relax_slot(tab, Q, ctr, incons, j, ns_id, s, ng, eps, stamp, reopen, hv):
    _keys, g, h, bp, flags, closed = tab
    if ng < g[j]:
        g[j] = ng
        bp[j] = s
        if len(h) > 0:
            h[j] = hv
        if closed[j] == stamp and not reopen:
            if not flags[j] & INCONS:
                flags[j] |= INCONS
                incons[ctr[C_INCONS]] = ns_id
                ctr[C_INCONS] += 1
        else:
            closed[j] = 0
            flags[j] |= OPEN
            push(Q, ctr, ng + eps * hv, hv, ng, ns_id)


@numba.njit(cache=True, _nrt=False, nogil=True)
def improve(tab, Q, ctr, incons, eps, stamp, reopen, budget, Gr, H, scache, stack):
    """One ImprovePath of ARA*, for at most ``budget`` expansions: returns a code."""
    (nx, ny, B, forward, N, tstart, tdix, tdiy, tnb, tcost, tdid, Dflat, myw, mxc, t_free, t_maybe,
     xs, ys, astep, Dp, P, ox, oy, res, hcd, tc, trc, tri, first_leaf, root_ids, root_cost,
     link_ids, link_cost, max_succ) = Gr
    keys, g, hs_, _bp, flags, closed = tab
    root, target = N, N + 1
    n_exp = 0
    dense = len(keys) == 0
    while True:
        if dense:  # stale entries dropped as their bucket is taken in (records prefetched there)
            ready = q_ready_live(Q, g, closed, stamp)
            dropped = Q[Q_QS][Q_DROPPED]
            if dropped > 0:
                ctr[C_STALE] += dropped
                ctr[C_HEAP] -= dropped
                Q[Q_QS][Q_DROPPED] = 0
        else:
            ready = q_ready(Q)
        if not ready:
            return EXHAUSTED
        f = Q[0][0]
        gs = Q[2][0]
        s = Q[3][0]
        i = find(tab, s)
        if gs > g[i] or closed[i] == stamp:
            q_pop(Q)
            ctr[C_HEAP] -= 1
            _prefetch_top(tab, Q)
            ctr[C_STALE] += 1
            continue
        t = find(tab, target)
        if t >= 0 and g[t] <= f:
            return DONE
        if n_exp >= budget:
            return BUDGET
        if len(keys) > 0 and 2 * (ctr[C_COUNT] + max_succ + 2) > len(keys):
            return GROW_TABLE
        if not q_room(Q, max_succ + 2):
            return GROW_HEAP
        if ctr[C_INCONS] + max_succ + 2 > len(incons):
            return GROW_INCONS
        q_pop(Q)
        ctr[C_HEAP] -= 1
        _prefetch_top(tab, Q)
        if dense and Q[Q_QS][Q_HOT_N] > 0 and Q[3][0] < N:  # the next top's successors, an expansion ahead
            t_ix, t_iy, t_key, t_base = _successor_group(Q[3][0], nx, B, forward)
            for j in range(tstart[t_key], tstart[t_key + 1]):
                if 0 <= t_ix + tdix[j] < nx and 0 <= t_iy + tdiy[j] < ny:
                    _prefetch_l2(flags, t_base + tdid[j])
        closed[i] = stamp
        flags[i] &= ~OPEN
        ctr[C_EXP] += 1
        n_exp += 1
        if s == root:
            for j in range(len(root_ids)):
                n = root_ids[j]
                hv = 0.0 if n == target else _h_of_id(n, H)
                _relax(tab, Q, ctr, incons, n, s, gs + root_cost[j], eps, stamp, reopen, hv)
            continue
        if s == target:
            continue
        ix, iy, key, base = _successor_group(s, nx, B, forward)
        new_side = 1 - (s & 1)
        # the successors' table records first, all at once: the loop below branches on each
        # look-up, which would otherwise wait for one cache miss after the other
        for j in range(tstart[key], tstart[key + 1]):
            nix = ix + tdix[j]
            niy = iy + tdiy[j]
            if 0 <= nix < nx and 0 <= niy < ny:
                _prefetch_state(tab, base + tdid[j])
        for j in range(tstart[key], tstart[key + 1]):
            nix = ix + tdix[j]
            niy = iy + tdiy[j]
            if nix < 0 or nix >= nx or niy < 0 or niy >= ny:
                continue
            d = Dflat[myw[niy] + mxc[nix]]
            if d < t_free:
                if d < t_maybe:
                    continue
                if len(scache) > 0:  # the sole test of (cell, heading), once per search
                    ci = (niy * nx + nix) * B + tnb[j]
                    sc = scache[ci]
                    if sc == 0:
                        ctr[C_SOLE] += 1
                        sc = 1 if sole_free(xs[nix], ys[niy], tnb[j] * astep, Dp, P, ox, oy, res, hcd, tc,
                                            trc, tri, first_leaf, stack) else 2
                        scache[ci] = sc
                    if sc == 2:
                        continue
                elif not sole_free(xs[nix], ys[niy], tnb[j] * astep, Dp, P, ox, oy, res, hcd, tc, trc, tri,
                                   first_leaf, stack):
                    continue
            n = base + tdid[j]
            ng = gs + tcost[j]
            jn = find(tab, n)
            if jn >= 0:
                if ng >= g[jn]:
                    continue
                if len(hs_) > 0:  # h of a state reached before: its stored value (a function of the state)
                    hv = hs_[jn]
                else:  # dense table: h is not stored
                    hv = heuristic(nix, niy, tnb[j], new_side, H)
            else:
                jn = _claim(tab, ctr, n, -1 - jn)
                ctr[C_HEVAL] += 1
                hv = heuristic(nix, niy, tnb[j], new_side, H)
            _relax_slot(tab, Q, ctr, incons, jn, n, s, ng, eps, stamp, reopen, hv)
        c = _link_cost(link_ids, link_cost, s)
        if c >= 0:
            _relax(tab, Q, ctr, incons, target, s, gs + c, eps, stamp, reopen, 0.0)


@numba.njit(cache=True, _nrt=False, nogil=True)
def rekey(tab, Q, ctr, incons, eps, recompute, h_root, N, H, eg, eh, es, ids, hs):
    """OPEN ∪ INCONS as a new open list keyed ``g + ε·h`` (INCONS emptied into OPEN).

    ``recompute``: evaluate ``h`` anew (after the search target moved), the root's being
    ``h_root``; else each entry keeps the ``h`` it was queued with. The queue must have room
    for its entries plus INCONS (the driver grows it); ``eg, eh, es, ids, hs`` are scratch
    buffers of that length at least (:func:`rekey_buffers`). Compiled without reference
    counting, as :func:`improve`.
    """
    keys, g, h, _bp, flags, _closed = tab
    if recompute and len(h) > 0:  # every stored h anew (the successor loop reuses the stored h of a state)
        for i in range(len(flags)):
            if flags[i] & SEEN:
                k = i if len(keys) == 0 else keys[i]
                if k < N:
                    h[i] = _h_of_id(k, H)
                elif k == N:
                    h[i] = h_root
    n_old = q_entries(Q, eg, eh, es)
    n = 0  # ids[:n] the states to queue, hs[:n] their h (the queue entry's, unless recomputed)
    for k in range(n_old):  # the states' records are random look-ups: prefetched ahead
        if k + _AHEAD < n_old:
            _prefetch_state(tab, es[k + _AHEAD])
        s = es[k]
        i = find(tab, s)
        if i >= 0 and flags[i] & OPEN and not flags[i] & MARK and eg[k] == g[i] and s != N + 1:
            flags[i] |= MARK
            ids[n] = s
            hs[n] = eh[k] if not recompute else _h_now(h, i, s, N, h_root, H)
            n += 1
    for k in range(ctr[C_INCONS]):
        if k + _AHEAD < ctr[C_INCONS]:
            _prefetch_state(tab, incons[k + _AHEAD])
        s = incons[k]
        i = find(tab, s)
        flags[i] &= ~INCONS
        if not flags[i] & MARK and s != N + 1:
            flags[i] |= MARK | OPEN
            ids[n] = s
            hs[n] = _h_now(h, i, s, N, h_root, H)
            n += 1
    ctr[C_INCONS] = 0
    q_clear(Q)
    for k in range(n):
        if k + _AHEAD < n:
            _prefetch_state(tab, ids[k + _AHEAD])
        s = ids[k]
        i = find(tab, s)
        flags[i] &= ~MARK
        q_push(Q, g[i] + eps * hs[k], hs[k], g[i], s)
    ctr[C_HEAP] = n


@numba.njit(cache=True, inline="always")
def _h_now(h, i, s, N, h_root, H):
    """``h`` of state ``s`` in slot ``i``: stored (hash table), else evaluated (the root's given)."""
    if len(h) > 0:
        return h[i]
    return h_root if s == N else _h_of_id(s, H)


def rekey_buffers(n: int, bufs: list[np.ndarray] | None = None) -> list[np.ndarray]:
    """Scratch buffers of :func:`rekey` for ``n`` entries: ``bufs`` if long enough, else new
    ones (doubling, so that a growing search allocates them rarely)."""
    if bufs is not None and len(bufs[0]) >= n:
        return bufs
    m = max(n, 2 * len(bufs[0]) if bufs is not None else 1 << 12)
    f8, i8 = np.float64, np.int64
    return [np.empty(m, f8), np.empty(m, f8), np.empty(m, i8), np.empty(m, i8), np.empty(m, f8)]


@numba.njit(cache=True, inline="always")
def _h_of_id(s, H):
    nx = len(H[0])
    B = len(H[19])
    side = s & 1
    rest = s >> 1
    cell = rest // B
    return heuristic(cell % nx, cell // nx, rest % B, side, H)


@numba.njit(cache=True)
def relink_target(tab, ctr, link_ids, link_cost, target):
    """After the target moved: ``g(target)`` from the states already reached that link to it."""
    g, bp = tab[1], tab[3]
    t = insert(tab, ctr, target)
    g[t] = math.inf
    bp[t] = -1
    for k in range(len(link_ids)):
        i = find(tab, link_ids[k])
        if i >= 0 and g[i] + link_cost[k] < g[t]:
            g[t] = g[i] + link_cost[k]
            bp[t] = link_ids[k]


@numba.njit(cache=True)
def trace(tab, root, target):
    """State ids from the root to the target along the back pointers."""
    bp = tab[3]
    out = [target]
    s = target
    while s != root:
        s = np.int64(bp[find(tab, s)])
        out.append(s)
    res = np.empty(len(out), dtype=np.int64)
    for k in range(len(out)):
        res[k] = out[len(out) - 1 - k]
    return res
