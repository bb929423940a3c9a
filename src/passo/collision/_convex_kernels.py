"""Compiled kernels of :class:`~passo.collision.moving_scene.MovingObjectsScene`'s frame.

Why compiled (numba ``@njit(cache=True)``) and hand-written: a frame of I-COLLIDE's N-body
case holds ~1,000 objects and a few hundred candidate pairs, each needing only a few hundred
floating-point operations. In numpy every step is a call on a small array (~µs of overhead each),
and coal can only be called pair by pair from Python (~10 µs a call); the whole frame here is
one compiled call. No library offers GJK on raw vertex arrays callable from compiled code, so
the convex test is written out below.

The frame:

1. **Broad phase** — a uniform grid of cubes of edge ``cell`` (the largest bounding diameter):
   two objects whose bounding spheres meet have their centres in the same or in adjacent cells.
   The objects are kept sorted by cell key from frame to frame and re-sorted by *insertion sort*,
   which costs ``O(n + moves)`` on the nearly sorted list that temporal coherence leaves (the
   trick of I-COLLIDE's sweep-and-prune; Cohen, Lin, Manocha & Ponamgi 1995). Each object looks
   into its own cell and the 13 adjacent cells "ahead" of it, found in a hash table of cell keys;
   pairs whose bounding spheres meet are the candidates.
2. **Narrow phase** — GJK (Gilbert, Johnson & Keerthi 1988) on the Minkowski difference
   ``A − B`` of the two vertex sets, with Johnson's sub-simplex step written as Ericson's
   closest-point-on-simplex tests (*Real-Time Collision Detection*, 2005, §5.1), warm-started
   from the pair's simplex of the previous frame (its vertex indices, re-posed): the temporal
   coherence of I-COLLIDE's closest-feature tracking. Two *proofs* end it:

   * apart: a direction ``v`` with ``min_{x∈A−B} v̂·x = v̂·w > tol`` (``w`` the support point of
     ``A − B`` towards ``−v``) — a separating slab of width ``> tol`` between the vertex sets;
   * colliding: a tetrahedron of support points ``a_k − b_k`` (so it lies in ``A − B``) holding
     the origin at distance ``≥ tol`` from each of its faces — the origin is ``≥ tol`` deep in
     ``A − B``, so the polytopes overlap by at least ``tol``.

   A pair with neither proof (within ``tol`` of touching, a degenerate simplex, no convergence)
   or with a shape that is not a vertex set is returned *ambiguous* and decided by coal, so every
   answer equals coal's: coal calls a pair colliding up to ~1e-6 apart (its GJK tolerance), and
   ``tol`` is ten times that.
"""

from __future__ import annotations

import numba as nb
import numpy as np

APART, COLLIDE, AMBIGUOUS = 0, 1, 2
_BITS = 21
_OFF = 1 << (_BITS - 1)
_MAX_ITER = 64


@nb.njit(cache=True, inline="always")
def _dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


@nb.njit(cache=True)
def _support(V, nv, R, p, d):
    """Index of the vertex of ``V[:nv]`` (posed by R, p) farthest along world direction ``d``."""
    l0 = R[0, 0] * d[0] + R[1, 0] * d[1] + R[2, 0] * d[2]
    l1 = R[0, 1] * d[0] + R[1, 1] * d[1] + R[2, 1] * d[2]
    l2 = R[0, 2] * d[0] + R[1, 2] * d[1] + R[2, 2] * d[2]
    best = -np.inf
    k = 0
    for m in range(nv):
        s = V[m, 0] * l0 + V[m, 1] * l1 + V[m, 2] * l2
        if s > best:
            best = s
            k = m
    return k


@nb.njit(cache=True)
def _posed(V, k, R, p, out):
    for r in range(3):
        out[r] = R[r, 0] * V[k, 0] + R[r, 1] * V[k, 1] + R[r, 2] * V[k, 2] + p[r]


@nb.njit(cache=True)
def _triangle(A, B, C, out):
    """Closest point to the origin on triangle ABC into ``out``; bit mask of the kept vertices."""
    ab0, ab1, ab2 = B[0] - A[0], B[1] - A[1], B[2] - A[2]
    ac0, ac1, ac2 = C[0] - A[0], C[1] - A[1], C[2] - A[2]
    d1 = -(ab0 * A[0] + ab1 * A[1] + ab2 * A[2])
    d2 = -(ac0 * A[0] + ac1 * A[1] + ac2 * A[2])
    if d1 <= 0.0 and d2 <= 0.0:
        out[:] = A
        return 1
    d3 = -(ab0 * B[0] + ab1 * B[1] + ab2 * B[2])
    d4 = -(ac0 * B[0] + ac1 * B[1] + ac2 * B[2])
    if d3 >= 0.0 and d4 <= d3:
        out[:] = B
        return 2
    vc = d1 * d4 - d3 * d2
    if vc <= 0.0 and d1 >= 0.0 and d3 <= 0.0:
        t = d1 / (d1 - d3)
        out[0], out[1], out[2] = A[0] + t * ab0, A[1] + t * ab1, A[2] + t * ab2
        return 3
    d5 = -(ab0 * C[0] + ab1 * C[1] + ab2 * C[2])
    d6 = -(ac0 * C[0] + ac1 * C[1] + ac2 * C[2])
    if d6 >= 0.0 and d5 <= d6:
        out[:] = C
        return 4
    vb = d5 * d2 - d1 * d6
    if vb <= 0.0 and d2 >= 0.0 and d6 <= 0.0:
        t = d2 / (d2 - d6)
        out[0], out[1], out[2] = A[0] + t * ac0, A[1] + t * ac1, A[2] + t * ac2
        return 5
    va = d3 * d6 - d5 * d4
    if va <= 0.0 and (d4 - d3) >= 0.0 and (d5 - d6) >= 0.0:
        t = (d4 - d3) / ((d4 - d3) + (d5 - d6))
        out[0], out[1], out[2] = B[0] + t * (C[0] - B[0]), B[1] + t * (C[1] - B[1]), B[2] + t * (C[2] - B[2])
        return 6
    den = va + vb + vc
    if not den > 0.0:  # degenerate (collinear) triangle: keep the best edge
        return _best_edge(A, B, C, out)
    v = vb / den
    w = vc / den
    out[0] = A[0] + ab0 * v + ac0 * w
    out[1] = A[1] + ab1 * v + ac1 * w
    out[2] = A[2] + ab2 * v + ac2 * w
    return 7


@nb.njit(cache=True)
def _segment(A, B, out):
    e0, e1, e2 = B[0] - A[0], B[1] - A[1], B[2] - A[2]
    ee = e0 * e0 + e1 * e1 + e2 * e2
    t = -(A[0] * e0 + A[1] * e1 + A[2] * e2) / ee if ee > 0.0 else 0.0
    if t <= 0.0:
        out[:] = A
        return 1
    if t >= 1.0:
        out[:] = B
        return 2
    out[0], out[1], out[2] = A[0] + t * e0, A[1] + t * e1, A[2] + t * e2
    return 3


@nb.njit(cache=True)
def _best_edge(A, B, C, out):
    tmp = np.empty(3)
    best = np.inf
    mask = 1
    for e in range(3):
        P, Q = (A, B) if e == 0 else ((A, C) if e == 1 else (B, C))
        m = _segment(P, Q, tmp)
        dd = _dot(tmp, tmp)
        if dd < best:
            best = dd
            out[:] = tmp
            if e == 0:
                mask = m
            elif e == 1:
                mask = (m & 1) | ((m & 2) << 1)
            else:
                mask = m << 1
    return mask


# faces of a tetrahedron (vertex indices) and the vertex opposite each
FACES = np.array([[0, 1, 2, 3], [0, 2, 3, 1], [0, 3, 1, 2], [1, 3, 2, 0]], dtype=np.int64)


@nb.njit(cache=True)
def _tetra(W, out, faces, tmp):
    """Closest point to the origin on tetrahedron W[0:4]; returns (mask, margin).

    ``mask == 15`` means the origin is inside, ``margin`` its distance to the nearest face plane.
    """
    best = np.inf
    mask = 15
    margin = np.inf
    outside_any = False
    for f in range(4):
        a, b, c, o = faces[f, 0], faces[f, 1], faces[f, 2], faces[f, 3]
        ab0, ab1, ab2 = W[b, 0] - W[a, 0], W[b, 1] - W[a, 1], W[b, 2] - W[a, 2]
        ac0, ac1, ac2 = W[c, 0] - W[a, 0], W[c, 1] - W[a, 1], W[c, 2] - W[a, 2]
        n0 = ab1 * ac2 - ab2 * ac1
        n1 = ab2 * ac0 - ab0 * ac2
        n2 = ab0 * ac1 - ab1 * ac0
        sp = -(W[a, 0] * n0 + W[a, 1] * n1 + W[a, 2] * n2)  # origin side
        so = (W[o, 0] - W[a, 0]) * n0 + (W[o, 1] - W[a, 1]) * n1 + (W[o, 2] - W[a, 2]) * n2
        nn = np.sqrt(n0 * n0 + n1 * n1 + n2 * n2)
        degenerate = not abs(so) > 1e-12 * nn * (abs(W[o, 0] - W[a, 0]) + abs(W[o, 1] - W[a, 1])
                                                  + abs(W[o, 2] - W[a, 2]) + 1e-300)
        if degenerate or sp * so < 0.0 or sp == 0.0:
            outside_any = True
            m = _triangle(W[a], W[b], W[c], tmp)
            dd = _dot(tmp, tmp)
            if dd < best:
                best = dd
                out[:] = tmp
                mask = ((m & 1) << a) | (((m >> 1) & 1) << b) | (((m >> 2) & 1) << c)
        elif nn > 0.0:
            margin = min(margin, abs(sp) / nn)
    if outside_any:
        return mask, 0.0
    out[:] = 0.0
    return 15, margin


@nb.njit(cache=True)
def _reduce(W, IA, IB, ns, v, faces, tmp):
    """Closest point ``v`` of simplex W[:ns] to the origin; keeps its support. (ns, margin)."""
    margin = 0.0
    if ns == 1:
        v[:] = W[0]
        return 1, 0.0
    if ns == 2:
        mask = _segment(W[0], W[1], v)
    elif ns == 3:
        mask = _triangle(W[0], W[1], W[2], v)
    else:
        mask, margin = _tetra(W, v, faces, tmp)
    k = 0
    for m in range(ns):
        if mask & (1 << m):
            if k != m:
                W[k, 0], W[k, 1], W[k, 2] = W[m, 0], W[m, 1], W[m, 2]
                IA[k] = IA[m]
                IB[k] = IB[m]
            k += 1
    return k, margin


@nb.njit(cache=True)
def gjk_pair(VA, nA, RA, pA, VB, nB, RB, pB, IA, IB, ns, tol, faces, S):
    """Decide one pair: APART, COLLIDE or AMBIGUOUS; the final simplex is left in IA, IB.

    ``IA, IB (4,)`` hold the warm-start simplex (``ns`` vertex index pairs), updated in place;
    ``S (9, 3)`` is scratch space. Returns ``(status, ns)``.
    """
    W = S[0:4]
    a, b, v, d, tmp = S[4], S[5], S[6], S[7], S[8]
    for k in range(ns):
        _posed(VA, IA[k], RA, pA, a)
        _posed(VB, IB[k], RB, pB, b)
        W[k, 0], W[k, 1], W[k, 2] = a[0] - b[0], a[1] - b[1], a[2] - b[2]
    if ns == 0:
        d[0], d[1], d[2] = pA[0] - pB[0], pA[1] - pB[1], pA[2] - pB[2]
        if _dot(d, d) == 0.0:
            d[0] = 1.0
        IA[0] = _support(VA, nA, RA, pA, d)
        d[0], d[1], d[2] = -d[0], -d[1], -d[2]
        IB[0] = _support(VB, nB, RB, pB, d)
        _posed(VA, IA[0], RA, pA, a)
        _posed(VB, IB[0], RB, pB, b)
        W[0, 0], W[0, 1], W[0, 2] = a[0] - b[0], a[1] - b[1], a[2] - b[2]
        ns = 1
    ns, margin = _reduce(W, IA, IB, ns, v, faces, tmp)
    for _ in range(_MAX_ITER):
        if ns == 4:
            return (COLLIDE if margin >= tol else AMBIGUOUS), ns
        vv = _dot(v, v)
        if not vv > 1e-28:
            return AMBIGUOUS, ns  # the origin on a face of a lower simplex: leave it to coal
        vn = np.sqrt(vv)
        d[0], d[1], d[2] = -v[0], -v[1], -v[2]
        ia = _support(VA, nA, RA, pA, d)
        ib = _support(VB, nB, RB, pB, v)
        _posed(VA, ia, RA, pA, a)
        _posed(VB, ib, RB, pB, b)
        w0, w1, w2 = a[0] - b[0], a[1] - b[1], a[2] - b[2]
        vw = v[0] * w0 + v[1] * w1 + v[2] * w2
        if vw > tol * vn:  # slab of width v̂·w > tol separates the vertex sets
            return APART, ns
        if vv - vw <= 1e-12 * vv:
            return AMBIGUOUS, ns  # converged within tol of touching
        for k in range(ns):
            if IA[k] == ia and IB[k] == ib:
                return AMBIGUOUS, ns  # no progress
        W[ns, 0], W[ns, 1], W[ns, 2] = w0, w1, w2
        IA[ns] = ia
        IB[ns] = ib
        ns, margin = _reduce(W, IA, IB, ns + 1, v, faces, tmp)
    return AMBIGUOUS, ns


@nb.njit(cache=True)
def _hash(key, mask):
    h = np.uint64(key) * np.uint64(11400714819323198485)
    return np.int64(h >> np.uint64(40)) & mask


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
    """Insertion sort of ``order`` by ``keys`` (nearly sorted: O(n + moves)); argsort if not."""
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
            order[:] = np.argsort(keys, kind="mergesort")
            return


@nb.njit(cache=True)
def broad_phase(p, radius, cell, order):
    """Sorted pair codes ``i * n + j`` (i < j) of objects whose bounding spheres meet."""
    n = p.shape[0]
    keys = np.empty(n, dtype=np.int64)
    _cell_keys(p, cell, keys)
    _resort(order, keys)
    size = 16
    while size < 4 * n:
        size *= 2
    hmask = size - 1
    tkey = np.full(size, -1, dtype=np.int64)
    tstart = np.zeros(size, dtype=np.int64)
    tstop = np.zeros(size, dtype=np.int64)
    run_stop = np.empty(n, dtype=np.int64)
    s = 0
    while s < n:
        k = keys[order[s]]
        e = s + 1
        while e < n and keys[order[e]] == k:
            e += 1
        h = _hash(k, hmask)
        while tkey[h] != -1:
            h = (h + 1) & hmask
        tkey[h], tstart[h], tstop[h] = k, s, e
        for t in range(s, e):
            run_stop[t] = e
        s = e
    offs = np.empty(13, dtype=np.int64)
    m = 0
    for da in range(-1, 2):
        for db in range(-1, 2):
            for dc in range(-1, 2):
                if da > 0 or (da == 0 and (db > 0 or (db == 0 and dc > 0))):
                    offs[m] = (da << (2 * _BITS)) + (db << _BITS) + dc
                    m += 1
    cap = 4 * n + 16
    codes = np.empty(cap, dtype=np.int64)
    m = 0
    for s in range(n):
        i = order[s]
        ki = keys[i]
        for q in range(14):
            if q == 0:
                lo, hi = s + 1, run_stop[s]
            else:
                kk = ki + offs[q - 1]
                h = _hash(kk, hmask)
                while tkey[h] != -1 and tkey[h] != kk:
                    h = (h + 1) & hmask
                if tkey[h] == -1:
                    continue
                lo, hi = tstart[h], tstop[h]
            for t in range(lo, hi):
                j = order[t]
                dx = p[j, 0] - p[i, 0]
                dy = p[j, 1] - p[i, 1]
                dz = p[j, 2] - p[i, 2]
                rr = radius[i] + radius[j]
                if dx * dx + dy * dy + dz * dz <= rr * rr:
                    if m == cap:
                        grown = np.empty(2 * cap, dtype=np.int64)
                        grown[:cap] = codes
                        codes = grown
                        cap *= 2
                    codes[m] = min(i, j) * n + max(i, j)
                    m += 1
    return np.sort(codes[:m])


@nb.njit(cache=True)
def scene_frame(R, p, V, nV, radius, convex, cell, tol_abs, tol_rel, order,
                prev_codes, prev_ns, prev_idx, faces):
    """One frame. Returns ``(ok, codes, status, ns, idx)`` (``ok`` False: non-finite poses).

    ``codes`` the sorted candidate pair codes, ``status`` APART / COLLIDE / AMBIGUOUS per pair,
    ``ns, idx (m, 8)`` each pair's simplex (a-indices then b-indices) for the next frame.
    """
    n = p.shape[0]
    for i in range(n):
        for r in range(3):
            if not np.isfinite(p[i, r]):
                return False, prev_codes, prev_ns, prev_ns, prev_idx
            for c in range(3):
                if not np.isfinite(R[i, r, c]):
                    return False, prev_codes, prev_ns, prev_ns, prev_idx
    codes = broad_phase(p, radius, cell, order)
    m = codes.shape[0]
    status = np.empty(m, dtype=np.int64)
    ns_out = np.zeros(m, dtype=np.int64)
    idx = np.zeros((m, 8), dtype=np.int64)
    IA = np.empty(4, dtype=np.int64)
    IB = np.empty(4, dtype=np.int64)
    S = np.empty((9, 3))
    q = 0
    nprev = prev_codes.shape[0]
    for k in range(m):
        c = codes[k]
        i = c // n
        j = c - i * n
        while q < nprev and prev_codes[q] < c:
            q += 1
        ns = 0
        if q < nprev and prev_codes[q] == c:
            ns = prev_ns[q]
            for t in range(ns):
                IA[t] = prev_idx[q, t]
                IB[t] = prev_idx[q, 4 + t]
        if not (convex[i] and convex[j]):
            status[k] = AMBIGUOUS
            continue
        tol = tol_abs + tol_rel * (radius[i] + radius[j] + abs(p[i, 0]) + abs(p[i, 1]) + abs(p[i, 2]))
        st, ns = gjk_pair(V[i], nV[i], R[i], p[i], V[j], nV[j], R[j], p[j], IA, IB, ns, tol, faces, S)
        status[k] = st
        ns_out[k] = ns
        for t in range(ns):
            idx[k, t] = IA[t]
            idx[k, 4 + t] = IB[t]
    return True, codes, status, ns_out, idx
