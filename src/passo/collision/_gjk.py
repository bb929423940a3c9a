"""GJK on two posed vertex sets, ending on a proof (compiled: numba ``@njit(cache=True)``).

Hand-written because coal, which has GJK, can only be called pair by pair from Python (~10 µs a
call), and a frame of :class:`~passo.collision.moving_scene.MovingObjectsScene` needs a few
hundred pair tests inside one compiled call (:mod:`passo.collision._convex_kernels`).

GJK (Gilbert, Johnson & Keerthi 1988) walks a simplex of support points ``w = a − b`` of the
Minkowski difference ``A − B`` towards the origin; the closest point of a simplex to the origin
and the vertices supporting it (Johnson's sub-algorithm) are found with Ericson's region tests
(*Real-Time Collision Detection*, 2005, §5.1.5, §5.1.6). A pair ends on one of two proofs:

* **apart**: with ``v`` the current closest point and ``w`` the support point towards ``−v``,
  every ``x ∈ A − B`` has ``v̂·x ≥ v̂·w``; ``v̂·w > tol`` is a slab wider than ``tol`` between
  the two vertex sets.
* **colliding**: a tetrahedron of support points lies in ``A − B``; when it holds the origin
  ``≥ tol`` from each of its face planes, the origin is ``tol`` deep in ``A − B``. A tetrahedron
  holding the origin less deep is *deepened*: one vertex of the nearest face is swapped for the
  support point along that face's outward normal ``n̂`` (EPA's expansion step, Van den Bergen
  2001, kept to a tetrahedron) while the depth grows; if the support point is less than ``tol``
  beyond the origin along ``n̂``, ``A − B`` ends within ``tol`` of the origin: near-touching.

Everything else (within ``tol`` of touching, flat simplices, no progress) is AMBIGUOUS: the
caller asks coal. Simplices are kept as vertex *indices* ``(IA, IB)``, so a pair's simplex can
warm-start the next frame's GJK in the new poses (temporal coherence).

All points are computed from ``V[i]`` posed by ``R[i], p[i]``; no array views are made in the
loops (each view costs reference counting in numba), scalars travel as tuples.
"""

from __future__ import annotations

import numba as nb
import numpy as np

APART, COLLIDE, AMBIGUOUS = 0, 1, 2
MAX_ITER = 64
# faces (a, b, c) of a tetrahedron and the vertex o opposite each
_FACES = np.array([[0, 1, 2, 3], [0, 2, 3, 1], [0, 3, 1, 2], [1, 3, 2, 0]], dtype=np.int64)


@nb.njit(cache=True)
def support(V, nv, R, i, d0, d1, d2):
    """Index of the vertex of object ``i`` farthest along the world direction ``d``."""
    l0 = R[i, 0, 0] * d0 + R[i, 1, 0] * d1 + R[i, 2, 0] * d2
    l1 = R[i, 0, 1] * d0 + R[i, 1, 1] * d1 + R[i, 2, 1] * d2
    l2 = R[i, 0, 2] * d0 + R[i, 1, 2] * d1 + R[i, 2, 2] * d2
    best = -np.inf
    k = 0
    for m in range(nv[i]):
        s = V[i, m, 0] * l0 + V[i, m, 1] * l1 + V[i, m, 2] * l2
        if s > best:
            best = s
            k = m
    return k


@nb.njit(cache=True)
def _diff(V, R, p, i, j, ia, ib):
    """World ``a − b`` of vertex ``ia`` of object i and vertex ``ib`` of object j."""
    a0 = R[i, 0, 0] * V[i, ia, 0] + R[i, 0, 1] * V[i, ia, 1] + R[i, 0, 2] * V[i, ia, 2] + p[i, 0]
    a1 = R[i, 1, 0] * V[i, ia, 0] + R[i, 1, 1] * V[i, ia, 1] + R[i, 1, 2] * V[i, ia, 2] + p[i, 1]
    a2 = R[i, 2, 0] * V[i, ia, 0] + R[i, 2, 1] * V[i, ia, 1] + R[i, 2, 2] * V[i, ia, 2] + p[i, 2]
    b0 = R[j, 0, 0] * V[j, ib, 0] + R[j, 0, 1] * V[j, ib, 1] + R[j, 0, 2] * V[j, ib, 2] + p[j, 0]
    b1 = R[j, 1, 0] * V[j, ib, 0] + R[j, 1, 1] * V[j, ib, 1] + R[j, 1, 2] * V[j, ib, 2] + p[j, 1]
    b2 = R[j, 2, 0] * V[j, ib, 0] + R[j, 2, 1] * V[j, ib, 1] + R[j, 2, 2] * V[j, ib, 2] + p[j, 2]
    return a0 - b0, a1 - b1, a2 - b2


@nb.njit(cache=True)
def _segment(W, a, b):
    """Closest point to the origin on segment W[a]W[b]: ``(mask of kept rows, x, y, z)``."""
    e0, e1, e2 = W[b, 0] - W[a, 0], W[b, 1] - W[a, 1], W[b, 2] - W[a, 2]
    ee = e0 * e0 + e1 * e1 + e2 * e2
    t = -(W[a, 0] * e0 + W[a, 1] * e1 + W[a, 2] * e2) / ee if ee > 0.0 else 0.0
    if t <= 0.0:
        return 1 << a, W[a, 0], W[a, 1], W[a, 2]
    if t >= 1.0:
        return 1 << b, W[b, 0], W[b, 1], W[b, 2]
    return (1 << a) | (1 << b), W[a, 0] + t * e0, W[a, 1] + t * e1, W[a, 2] + t * e2


@nb.njit(cache=True)
def _triangle(W, a, b, c):
    """Closest point to the origin on triangle W[a]W[b]W[c] (Ericson's ClosestPtPointTriangle)."""
    A0, A1, A2 = W[a, 0], W[a, 1], W[a, 2]
    ab0, ab1, ab2 = W[b, 0] - A0, W[b, 1] - A1, W[b, 2] - A2
    ac0, ac1, ac2 = W[c, 0] - A0, W[c, 1] - A1, W[c, 2] - A2
    d1 = -(ab0 * A0 + ab1 * A1 + ab2 * A2)
    d2 = -(ac0 * A0 + ac1 * A1 + ac2 * A2)
    if d1 <= 0.0 and d2 <= 0.0:
        return 1 << a, A0, A1, A2
    d3 = -(ab0 * W[b, 0] + ab1 * W[b, 1] + ab2 * W[b, 2])
    d4 = -(ac0 * W[b, 0] + ac1 * W[b, 1] + ac2 * W[b, 2])
    if d3 >= 0.0 and d4 <= d3:
        return 1 << b, W[b, 0], W[b, 1], W[b, 2]
    vc = d1 * d4 - d3 * d2
    if vc <= 0.0 and d1 >= 0.0 and d3 <= 0.0:
        return _segment(W, a, b)
    d5 = -(ab0 * W[c, 0] + ab1 * W[c, 1] + ab2 * W[c, 2])
    d6 = -(ac0 * W[c, 0] + ac1 * W[c, 1] + ac2 * W[c, 2])
    if d6 >= 0.0 and d5 <= d6:
        return 1 << c, W[c, 0], W[c, 1], W[c, 2]
    vb = d5 * d2 - d1 * d6
    if vb <= 0.0 and d2 >= 0.0 and d6 <= 0.0:
        return _segment(W, a, c)
    va = d3 * d6 - d5 * d4
    if va <= 0.0 and (d4 - d3) >= 0.0 and (d5 - d6) >= 0.0:
        return _segment(W, b, c)
    den = va + vb + vc
    if not den > 0.0:  # flat (collinear) triangle: its best edge
        best = _segment(W, a, b)
        for e in range(2):
            cand = _segment(W, a, c) if e == 0 else _segment(W, b, c)
            if cand[1] ** 2 + cand[2] ** 2 + cand[3] ** 2 < best[1] ** 2 + best[2] ** 2 + best[3] ** 2:
                best = cand
        return best
    v = vb / den
    w = vc / den
    return ((1 << a) | (1 << b) | (1 << c), A0 + ab0 * v + ac0 * w, A1 + ab1 * v + ac1 * w,
            A2 + ab2 * v + ac2 * w)


@nb.njit(cache=True)
def _plane(W, f):
    """Face ``f`` of tetrahedron W: ``(h, |n|, flat, n)`` with ``n`` its normal pointing away
    from the opposite vertex and ``h = n·(0 − a)`` (negative: the origin is on the inner side)."""
    a, b, c, o = _FACES[f, 0], _FACES[f, 1], _FACES[f, 2], _FACES[f, 3]
    ab0, ab1, ab2 = W[b, 0] - W[a, 0], W[b, 1] - W[a, 1], W[b, 2] - W[a, 2]
    ac0, ac1, ac2 = W[c, 0] - W[a, 0], W[c, 1] - W[a, 1], W[c, 2] - W[a, 2]
    n0 = ab1 * ac2 - ab2 * ac1
    n1 = ab2 * ac0 - ab0 * ac2
    n2 = ab0 * ac1 - ab1 * ac0
    o0, o1, o2 = W[o, 0] - W[a, 0], W[o, 1] - W[a, 1], W[o, 2] - W[a, 2]
    so = o0 * n0 + o1 * n1 + o2 * n2
    if so > 0.0:
        n0, n1, n2, so = -n0, -n1, -n2, -so
    nn = np.sqrt(n0 * n0 + n1 * n1 + n2 * n2)
    flat = not -so > 1e-12 * nn * (abs(o0) + abs(o1) + abs(o2) + 1e-300)
    h = -(W[a, 0] * n0 + W[a, 1] * n1 + W[a, 2] * n2)
    return h, nn, flat, n0, n1, n2


@nb.njit(cache=True)
def _margin(W):
    """``(inside, depth, face, n̂)``: whether tetrahedron W holds the origin, the origin's
    distance to the nearest face plane, that face and its unit outward normal."""
    margin = np.inf
    fmin = 0
    u0 = u1 = u2 = 0.0
    for f in range(4):
        h, nn, flat, n0, n1, n2 = _plane(W, f)
        if flat or not h < 0.0:
            return False, 0.0, f, 0.0, 0.0, 0.0
        if -h < margin * nn:
            margin = -h / nn
            fmin = f
            u0, u1, u2 = n0 / nn, n1 / nn, n2 / nn
    return True, margin, fmin, u0, u1, u2


@nb.njit(cache=True)
def _deep(W, tol):
    """Whether tetrahedron W holds the origin at least ``tol`` from each face plane (the test of
    :func:`_margin`, without its square roots)."""
    for f in range(4):
        h, nn2 = _plane2(W, f)
        if not (h < 0.0 and h * h >= tol * tol * nn2):
            return False
    return True


@nb.njit(cache=True)
def _plane2(W, f):
    """``(h, |n|²)`` of :func:`_plane`, ``h`` signed so that negative is the inner side."""
    a, b, c, o = _FACES[f, 0], _FACES[f, 1], _FACES[f, 2], _FACES[f, 3]
    ab0, ab1, ab2 = W[b, 0] - W[a, 0], W[b, 1] - W[a, 1], W[b, 2] - W[a, 2]
    ac0, ac1, ac2 = W[c, 0] - W[a, 0], W[c, 1] - W[a, 1], W[c, 2] - W[a, 2]
    n0 = ab1 * ac2 - ab2 * ac1
    n1 = ab2 * ac0 - ab0 * ac2
    n2 = ab0 * ac1 - ab1 * ac0
    so = (W[o, 0] - W[a, 0]) * n0 + (W[o, 1] - W[a, 1]) * n1 + (W[o, 2] - W[a, 2]) * n2
    h = -(W[a, 0] * n0 + W[a, 1] * n1 + W[a, 2] * n2)
    return (-h if so > 0.0 else h), n0 * n0 + n1 * n1 + n2 * n2


@nb.njit(cache=True)
def _reduce(W, IA, IB, ns):
    """Closest point ``v`` of simplex W[:ns] to the origin; keeps the rows supporting it.

    Returns ``(ns, depth, v0, v1, v2)``; ``ns == 4`` means the origin is inside, ``depth`` deep.
    """
    depth = 0.0
    if ns == 1:
        return 1, 0.0, W[0, 0], W[0, 1], W[0, 2]
    if ns == 2:
        mask, v0, v1, v2 = _segment(W, 0, 1)
    elif ns == 3:
        mask, v0, v1, v2 = _triangle(W, 0, 1, 2)
    else:
        inside, depth, _, _, _, _ = _margin(W)
        if inside:
            return 4, depth, 0.0, 0.0, 0.0
        best = np.inf
        mask, v0, v1, v2 = 15, 0.0, 0.0, 0.0
        for f in range(4):
            h, _, flat, _, _, _ = _plane(W, f)
            if flat or not h < 0.0:
                m, x0, x1, x2 = _triangle(W, _FACES[f, 0], _FACES[f, 1], _FACES[f, 2])
                dd = x0 * x0 + x1 * x1 + x2 * x2
                if dd < best:
                    best, mask, v0, v1, v2 = dd, m, x0, x1, x2
    k = 0
    for m in range(ns):
        if mask & (1 << m):
            if k != m:
                W[k, 0], W[k, 1], W[k, 2] = W[m, 0], W[m, 1], W[m, 2]
                IA[k], IB[k] = IA[m], IB[m]
            k += 1
    return k, depth, v0, v1, v2


@nb.njit(cache=True)
def _deepen(V, nV, R, p, i, j, W, T, IA, IB, tol):
    """Deepen a tetrahedron of ``A − B`` holding the origin (see the module docstring).

    Returns ``(status, support calls)``: COLLIDE once ``tol`` deep, else AMBIGUOUS.
    """
    for it in range(MAX_ITER):
        inside, depth, f, n0, n1, n2 = _margin(W)
        if not inside:
            return AMBIGUOUS, it
        if depth >= tol:
            return COLLIDE, it
        ia = support(V, nV, R, i, n0, n1, n2)
        ib = support(V, nV, R, j, -n0, -n1, -n2)
        s0, s1, s2 = _diff(V, R, p, i, j, ia, ib)
        if n0 * s0 + n1 * s1 + n2 * s2 < tol:
            return AMBIGUOUS, it + 1  # A − B ends within tol of the origin along n̂: shallow
        best, best_depth = -1, depth
        for q in range(3):
            r = _FACES[f, q]
            for u in range(4):
                if u == r:
                    T[u, 0], T[u, 1], T[u, 2] = s0, s1, s2
                else:
                    T[u, 0], T[u, 1], T[u, 2] = W[u, 0], W[u, 1], W[u, 2]
            ok, d, _, _, _, _ = _margin(T)
            if ok and d > best_depth:
                best, best_depth = r, d
        if best < 0:
            return AMBIGUOUS, it + 1
        W[best, 0], W[best, 1], W[best, 2] = s0, s1, s2
        IA[best], IB[best] = ia, ib
    return AMBIGUOUS, MAX_ITER


@nb.njit(cache=True)
def gjk_pair(V, nV, R, p, i, j, IA, IB, ns, tol, W, T):
    """Decide objects i and j: ``(status, ns, support calls)``.

    ``IA, IB (4,)`` hold the warm-start simplex (``ns`` vertex index pairs, 0 for none) and get
    the final one; ``W, T (4, 3)`` are scratch.
    """
    for k in range(ns):
        W[k, 0], W[k, 1], W[k, 2] = _diff(V, R, p, i, j, IA[k], IB[k])
    if ns == 0:
        d0, d1, d2 = p[i, 0] - p[j, 0], p[i, 1] - p[j, 1], p[i, 2] - p[j, 2]
        if d0 == 0.0 and d1 == 0.0 and d2 == 0.0:
            d0 = 1.0
        IA[0] = support(V, nV, R, i, d0, d1, d2)
        IB[0] = support(V, nV, R, j, -d0, -d1, -d2)
        W[0, 0], W[0, 1], W[0, 2] = _diff(V, R, p, i, j, IA[0], IB[0])
        ns = 1
    if ns == 4 and _deep(W, tol):  # last frame's tetrahedron still holds the origin deep
        return COLLIDE, 4, 0
    ns, depth, v0, v1, v2 = _reduce(W, IA, IB, ns)
    for it in range(MAX_ITER):
        if ns == 4:
            if depth >= tol:
                return COLLIDE, ns, it
            st, more = _deepen(V, nV, R, p, i, j, W, T, IA, IB, tol)
            return st, ns, it + more
        vv = v0 * v0 + v1 * v1 + v2 * v2
        if not vv > 1e-28:
            return AMBIGUOUS, ns, it  # the origin on a lower simplex: leave it to coal
        ia = support(V, nV, R, i, -v0, -v1, -v2)
        ib = support(V, nV, R, j, v0, v1, v2)
        w0, w1, w2 = _diff(V, R, p, i, j, ia, ib)
        vw = v0 * w0 + v1 * w1 + v2 * w2
        if vw > tol * np.sqrt(vv):  # a slab of width v̂·w > tol separates the vertex sets
            return APART, ns, it + 1
        if vv - vw <= 1e-12 * vv:
            return AMBIGUOUS, ns, it + 1  # converged within tol of touching
        for k in range(ns):
            if IA[k] == ia and IB[k] == ib:
                return AMBIGUOUS, ns, it + 1  # no progress
        W[ns, 0], W[ns, 1], W[ns, 2] = w0, w1, w2
        IA[ns], IB[ns] = ia, ib
        ns, depth, v0, v1, v2 = _reduce(W, IA, IB, ns + 1)
    return AMBIGUOUS, ns, MAX_ITER
