"""Double supports that start and stop the LIP walk: a piecewise-linear ZMP solved for.

The thesis' walking primitives never rest. To start from rest (and to stop at rest) the
double support drives the LIP with a ZMP through knots every ~50 ms; in the components
``ξ = x + T_c ẋ`` (divergent) and ``s = x − T_c ẋ`` (convergent) each linear piece has a closed
form, and both end values are affine in the knots (:func:`_knot_weights`). The knots minimize
the ZMP path's curvature and its distance to a ramp between the pinned ends, subject to the
divergent component reaching its target (and, to stop, the convergent one too), inside the
stance's inner box: one bounded linear least squares per axis in the stance frame (scipy's
BVLS). Written here because it is the LIP's own boundary problem; no library states it.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np
from scipy.optimize import lsq_linear

from passo.walking.polygons import place_sole, signed_distance, support_hull
from passo.walking.timeline import wrap_angle

Evaluator = Callable[[np.ndarray], tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]]


def _rot(yaw: float) -> np.ndarray:
    c, s = np.cos(yaw), np.sin(yaw)
    return np.array([[c, -s], [s, c]])


def _pwl_evaluator(x0: np.ndarray, v0: np.ndarray, xi_end: np.ndarray, knot_t: np.ndarray,
                   knot_p: np.ndarray, t_c: float) -> Evaluator:
    """LIP driven by a piecewise-linear ZMP through ``(knot_t, knot_p)``, evaluated stably.

    In the divergent/convergent components ``ξ = x + T_c ẋ`` and ``s = x − T_c ẋ`` the LIP is
    two first-order equations, ``ξ̇ = (ξ − p)/T_c`` and ``ṡ = −(s − p)/T_c``; on a linear ZMP
    piece ``ξ = p + T_c ṗ + (ξ₀ − p₀ − T_c ṗ) e^{t/T_c}`` and
    ``s = p − T_c ṗ + (s₀ − p₀ + T_c ṗ) e^{−t/T_c}``. ``s`` is propagated forward from the start
    and ``ξ`` backward from its end value, so both only ever decay (a forward ``ξ`` would
    amplify round-off by ``e^{T/T_c}``).
    """
    k = len(knot_t) - 1
    slope = np.diff(knot_p, axis=0) / np.diff(knot_t)[:, None]  # (k, 2)
    h = np.diff(knot_t)
    s_k = np.empty((k + 1, 2))
    xi_k = np.empty((k + 1, 2))
    s_k[0] = np.asarray(x0) - t_c * np.asarray(v0)
    for i in range(k):
        s_k[i + 1] = knot_p[i + 1] - t_c * slope[i] + (s_k[i] - knot_p[i] + t_c * slope[i]) * np.exp(-h[i] / t_c)
    xi_k[k] = xi_end
    for i in range(k - 1, -1, -1):
        # ξ at the piece start from its end: ξ(0) = p₀ + T_c ṗ + (ξ_h − p_h − T_c ṗ) e^{−h/T_c}
        xi_k[i] = knot_p[i] + t_c * slope[i] + (xi_k[i + 1] - knot_p[i + 1] - t_c * slope[i]) * np.exp(-h[i] / t_c)

    def ev(t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        t = np.atleast_1d(np.asarray(t, dtype=float))
        i = np.clip(np.searchsorted(knot_t, t, side="right") - 1, 0, k - 1)
        tau = (t - knot_t[i])[:, None]
        rem = (knot_t[i + 1] - t)[:, None]
        p = knot_p[i] + slope[i] * tau
        s_t = p - t_c * slope[i] + (s_k[i] - knot_p[i] + t_c * slope[i]) * np.exp(-tau / t_c)
        xi_t = p + t_c * slope[i] + (xi_k[i + 1] - knot_p[i + 1] - t_c * slope[i]) * np.exp(-rem / t_c)
        x = 0.5 * (xi_t + s_t)
        v = (xi_t - s_t) / (2.0 * t_c)
        return x, v, (x - p) / t_c**2, p

    return ev


def _knot_weights(k: int, h: float, t_c: float) -> tuple[np.ndarray, np.ndarray, float]:
    """How the ZMP knots ``p_0..p_k`` (pieces of length ``h``) tie the LIP's components together.

    From the piecewise closed forms of :func:`_pwl_evaluator`, with ``E = e^{−h/T_c}``,
    ``α₀ = 1 − T_c/h + E T_c/h`` and ``α₁ = T_c/h − E − E T_c/h``:
    ``ξ₀ = Eᵏ ξ_k + Σᵢ Eⁱ (α₀ pᵢ + α₁ pᵢ₊₁)`` (the divergent component read backward) and
    ``s_k = Eᵏ s₀ + Σᵢ Eᵏ⁻¹⁻ⁱ (α₁ pᵢ + α₀ pᵢ₊₁)`` (the convergent one forward) — both sums with
    decaying weights, hence well conditioned at any duration.

    Returns:
        ``(w_xi (k+1,), w_s (k+1,), Eᵏ)``.
    """
    e = np.exp(-h / t_c)
    a0 = 1.0 - t_c / h + e * t_c / h
    a1 = t_c / h - e - e * t_c / h
    w_xi = np.zeros(k + 1)
    w_s = np.zeros(k + 1)
    for i in range(k):
        w_xi[i] += e**i * a0
        w_xi[i + 1] += e**i * a1
        w_s[i] += e ** (k - 1 - i) * a1
        w_s[i + 1] += e ** (k - 1 - i) * a0
    return w_xi, w_s, e**k


def _inner_box(stance: Sequence[np.ndarray], soles: Sequence[np.ndarray], yaw: float,
               origin: np.ndarray, margin: float) -> tuple[np.ndarray, np.ndarray]:
    """An axis-aligned box (in the stance frame) inside the double-support polygon, shrunk by ``margin``.

    In the frame of the mean foot yaw the two soles' placed corners give, along x, the
    overlap of their extents and, along y, the full extent: for side-by-side feet every
    point of that box lies on a segment between the two soles, hence in their convex hull.
    """
    r = _rot(yaw)
    corners = [(place_sole(p, s) - origin) @ r for p, s in zip(stance, soles, strict=True)]
    lo_x = max(c[:, 0].min() for c in corners) + margin
    hi_x = min(c[:, 0].max() for c in corners) - margin
    all_c = np.vstack(corners)
    lo_y, hi_y = all_c[:, 1].min() + margin, all_c[:, 1].max() - margin
    lo = np.array([lo_x, lo_y])
    hi = np.array([hi_x, hi_y])
    mid = 0.5 * (lo + hi)
    return np.minimum(lo, mid), np.maximum(hi, mid)


def _transition(x0: np.ndarray, v0: np.ndarray, p_first: np.ndarray, x1: np.ndarray, v1: np.ndarray,
                p_last: np.ndarray, duration: float, t_c: float, box: tuple[np.ndarray, np.ndarray],
                yaw: float, origin: np.ndarray, *, exact: bool) -> tuple[Evaluator, np.ndarray]:
    """A double support taking the LIP from ``(x0, v0)`` to ``(x1, v1)`` in ``duration``.

    The ZMP is piecewise linear, pinned to ``p_first`` at the start and ``p_last`` at the end;
    its free knots minimize the squared second differences (the smoothest ZMP path) and their
    distance to a ramp between the ends (over the later half of a start, the earlier half of a
    stop) while the end state's divergent component ``ξ = x + T_c ẋ`` is reached (a heavily
    weighted row) — and the convergent component ``x − T_c ẋ`` too when ``exact`` (a stop at
    rest); a start leaves it free, since it decays by itself — and the knots stay in ``box`` (the stance frame's inner box, see
    :func:`_inner_box`). Both components are affine in the knots (:func:`_knot_weights`) and
    the LIP is isotropic, so in the stance frame this is one bounded linear least squares per
    axis (scipy's BVLS).

    Returns:
        The evaluator and the ``(k+1, 2)`` ZMP knots in the world (the ZMP path's hull is theirs).
    """
    k = max(6, int(np.ceil(duration / 0.05)))
    h = duration / k
    knot_t = np.linspace(0.0, duration, k + 1)
    w_xi, w_s, ek = _knot_weights(k, h, t_c)
    r = _rot(yaw)
    to_local = lambda p: (np.asarray(p, dtype=float) - origin) @ r  # noqa: E731
    x0l, x1l = to_local(x0), to_local(x1)
    v0l, v1l = np.asarray(v0, dtype=float) @ r, np.asarray(v1, dtype=float) @ r
    xi0, s0 = x0l + t_c * v0l, x0l - t_c * v0l
    xi1, s1 = x1l + t_c * v1l, x1l - t_c * v1l
    base = np.zeros((k + 1, 2))
    base[0], base[-1] = to_local(p_first), to_local(p_last)
    d2 = np.zeros((k - 1, k + 1))
    for i in range(k - 1):
        d2[i, i:i + 3] = (1.0, -2.0, 1.0)
    hard, soft = 1e4, (1e4 if exact else 0.0)
    # The nominal ZMP path: a ramp between the pinned ends over the later (start) or the
    # earlier (stop) half of the phase.
    u = np.clip((knot_t / duration - 0.5) * 2.0 if not exact else knot_t / duration * 2.0, 0.0, 1.0)
    nominal = base[0] + u[:, None] * (base[-1] - base[0])
    w_nom = 0.3
    a_mat = np.vstack([d2[:, 1:-1], w_nom * np.eye(k - 1), hard * w_xi[1:-1], soft * w_s[1:-1]])
    knots = base.copy()
    lo, hi = box
    for ax in range(2):
        b_vec = np.concatenate([-(d2 @ base[:, ax]), w_nom * nominal[1:-1, ax],
                                [hard * (xi0[ax] - ek * xi1[ax] - w_xi @ base[:, ax])],
                                [soft * (s1[ax] - ek * s0[ax] - w_s @ base[:, ax])]])
        lb = np.full(k - 1, lo[ax])
        ub = np.full(k - 1, hi[ax])
        res = lsq_linear(a_mat, b_vec, bounds=(lb, ub), method="bvls")
        knots[1:-1, ax] = res.x
    knots_w = knots @ r.T + origin
    ev = _pwl_evaluator(np.asarray(x0, dtype=float), np.asarray(v0, dtype=float),
                        np.asarray(x1, dtype=float) + t_c * np.asarray(v1, dtype=float), knot_t, knots_w, t_c)
    return ev, knots_w


def transition_segment(x0: np.ndarray, v0: np.ndarray, p_first: np.ndarray, x1: np.ndarray,
                        v1: np.ndarray, p_last: np.ndarray, t_c: float, stance: Sequence[np.ndarray],
                        soles: Sequence[np.ndarray], margin: float, durations: Sequence[float], *,
                        exact: bool) -> tuple[float, Evaluator, float]:
    """The shortest listed duration whose transition keeps its ZMP ``margin`` inside ``hull``.

    Returns ``(duration, evaluator, min margin)``; the best one found when none reaches it.
    """
    hull = support_hull(stance, soles)
    yaw = float(stance[0][3] + 0.5 * wrap_angle(stance[1][3] - stance[0][3]))
    origin = 0.5 * (stance[0][:2] + stance[1][:2])
    box = _inner_box(stance, soles, yaw, origin, margin)
    best: tuple[float, Evaluator, float] | None = None
    for T in durations:
        ev, knots = _transition(x0, v0, p_first, x1, v1, p_last, T, t_c, box, yaw, origin, exact=exact)
        d = float(signed_distance(knots, hull).min())
        if best is None or d > best[2]:
            best = (T, ev, d)
        if d >= margin - 1e-6:
            return T, ev, d
    assert best is not None
    return best
