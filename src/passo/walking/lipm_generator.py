"""Generator ``"lipm"``: the thesis' algorithm (ch. 9; Kajita et al. 2001, the nine steps).

For every single-support phase the support point ``p*`` is chosen by the modified foot
placement (eq. 9.28, :func:`~passo.walking.lip.best_support_point` when a double support
precedes it) so that the CoM state at the end of the step comes closest to the walking
primitive (eq. 9.17/9.18) of the next stride, expressed in the support foot's frame. Because
the feet must land where the footstep planner put them, ``p*`` is the ZMP inside the planned
sole: it is clamped to the sole shrunk by the ZMP margin. The CoM then follows the closed-form
LIP solution (eq. 9.12–9.13), in double support with the ZMP moving linearly between the
two support points.

Start and stop: the thesis' primitives never rest, so the walk starts with a double support
in which the CoM follows a quintic from rest at the middle of the start stance to exactly
the state from which the first primitive starts (its end acceleration puts the ZMP on the
first support foot), and stops with a quintic from the last step's state to rest in the
middle of the goal stance. The ZMP of a quintic is ``p = x − T_c² ẍ``; the phase is
lengthened until that ZMP stays inside the double-support polygon with the margin.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np
from scipy.optimize import lsq_linear

from passo.errors import WalkingError
from passo.walking.lip import best_support_point, lip_state, primitive, time_constant
from passo.walking.params import WalkingParams
from passo.walking.polygons import clamp_into, place_sole, signed_distance, support_hull
from passo.walking.timeline import Phase, support_point, wrap_angle

Evaluator = Callable[[np.ndarray], tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]]


def _rot(yaw: float) -> np.ndarray:
    c, s = np.cos(yaw), np.sin(yaw)
    return np.array([[c, -s], [s, c]])


def _target(support: np.ndarray, next_point: np.ndarray, t_sup: float, t_dbl: float, t_c: float,
            xi_d: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    # support / next_point: (x, y, yaw) of the support points (see timeline.support_point)
    """Desired end-of-single-support state: the walking primitive toward ``next_point``.

    As in Kajita's turning walk the primitive (eq. 9.17/9.18, with the double support of
    :func:`~passo.walking.lip.primitive`) is expressed in a frame turned with the walk, the
    mean yaw of the support foot and the next one. When ``xi_d`` is given, the divergent
    component ``x + T_c ẋ`` of the target is replaced by it (keeping the primitive's
    convergent component ``x − T_c ẋ``): on a straight periodic walk the two agree, and on
    turns, starts and stops ``xi_d`` (:func:`_dcm_targets`) is consistent with the steps that
    follow, where the periodic primitive of one stride is not.
    """
    yaw = float(support[2] + 0.5 * wrap_angle(next_point[2] - support[2]))
    r = _rot(yaw)
    stride = r.T @ (next_point[:2] - support[:2])
    x_bar, v_bar = primitive(stride, t_sup, t_dbl, t_c)
    x_d, v_d = support[:2] + r @ x_bar, r @ v_bar
    if xi_d is not None:
        s_d = x_d - t_c * v_d
        x_d, v_d = 0.5 * (xi_d + s_d), (xi_d - s_d) / (2.0 * t_c)
    return x_d, v_d


def _point(ph: Phase, inward: float, *, landing: bool = False) -> np.ndarray:
    """``(x, y, yaw)`` support point of a single support's stance foot (or its landing foot)."""
    side = ph.swing if landing else ph.support[0]
    assert side is not None
    pose = ph.target if landing else ph.poses[side]
    assert pose is not None
    return np.r_[support_point(pose, side, inward), pose[3]]


def _dcm_targets(phases: list[Phase], t_c: float, inward: float) -> dict[int, np.ndarray]:
    """Divergent component ``ξ = x + T_c ẋ`` at the end of each single support, read backward.

    With the ZMP at the sole centres, moving linearly in double support and to the goal
    stance's middle in the stop, ``ξ`` obeys ``ξ̇ = (ξ − p)/T_c``, which is stable backward in
    time: from rest at the end (``ξ = c_goal``) each phase gives its start value in closed form
    (the same pieces as :func:`_pwl_evaluator`).
    """
    def back(xi_end: np.ndarray, p0: np.ndarray, p1: np.ndarray, h: float) -> np.ndarray:
        if h <= 0:
            return xi_end
        m = (p1 - p0) / h
        return p0 + t_c * m + (xi_end - p1 - t_c * m) * np.exp(-h / t_c)

    out: dict[int, np.ndarray] = {}
    last = phases[-1]
    xi = 0.5 * (last.poses["left"][:2] + last.poses["right"][:2])
    p_next = xi
    for idx in range(len(phases) - 1, 0, -1):
        ph = phases[idx]
        if ph.kind == "stop":
            p_sup = _point(phases[idx - 1], inward)[:2]
            xi = back(xi, p_sup, p_next, ph.duration)
            p_next = p_sup
        elif ph.kind == "double":
            p_sup = _point(phases[idx - 1], inward)[:2]
            xi = back(xi, p_sup, p_next, ph.duration)
            p_next = p_sup
        elif ph.kind == "single":
            out[idx] = xi.copy()
            p_sup = _point(ph, inward)[:2]
            xi = back(xi, p_sup, p_sup, ph.duration)
            p_next = p_sup
    return out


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


def _transition_segment(x0: np.ndarray, v0: np.ndarray, p_first: np.ndarray, x1: np.ndarray,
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


def lipm_pattern(phases: list[Phase], soles: dict[str, np.ndarray], params: WalkingParams,
                 com_height: float) -> tuple[list[Phase], list[tuple[float, float, Evaluator]]]:
    """The CoM/ZMP of the walk as closed-form segments.

    Args:
        phases: the timeline (:func:`~passo.walking.timeline.build_timeline`).
        soles: sole polygon per side around the sole centre.
        com_height: ``z_c`` [m].

    Returns:
        The phases (start/stop durations possibly lengthened, later phases shifted) and
        ``(t0, t1, evaluator)`` per phase, the evaluator giving ``(x, v, a, p)`` of the CoM
        and ZMP (each ``(n, 2)``) at local times ``t − t0``.
    """
    t_c = time_constant(com_height)
    margin = params.zmp_margin
    start = phases[0]
    stance0 = [start.poses["left"], start.poses["right"]]
    c0 = 0.5 * (stance0[0][:2] + stance0[1][:2])
    zero = np.zeros(2)
    singles = [i for i, ph in enumerate(phases) if ph.kind == "single"]
    if not singles:
        def rest(t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
            n = len(np.atleast_1d(t))
            return np.tile(c0, (n, 1)), np.zeros((n, 2)), np.zeros((n, 2)), np.tile(c0, (n, 1))
        return phases, [(start.t0, start.t1, rest)]

    durations_of = lambda base: [base * f for f in (1.0, 1.25, 1.5, 2.0, 2.5, 3.0, 4.0)]  # noqa: E731
    evaluators: list[Evaluator] = []
    lengths: list[float] = []

    # Start: rest → the initial state of the first primitive on the first support foot.
    inward = float(params.zmp_inward or 0.0)
    xi_d = _dcm_targets(phases, t_c, inward)
    first = phases[singles[0]]
    p1 = _point(first, inward)
    x_d, v_d = _target(p1, _point(first, inward, landing=True), first.duration, params.double_support, t_c,
                       xi_d[singles[0]])
    xb, vb, _, _ = lip_state(np.array([-first.duration]), x_d, v_d, p1[:2], t_c)
    xb, vb = xb[0], vb[0]
    both = [soles["left"], soles["right"]]
    T0, ev0, _ = _transition_segment(c0, zero, c0, xb, vb, p1[:2], t_c, stance0, both, margin,
                                     durations_of(start.duration), exact=False)
    evaluators.append(ev0)
    lengths.append(T0)
    x_end, v_end, _, _ = ev0(np.array([T0]))
    state_x, state_v = x_end[0], v_end[0]
    p_prev = p1[:2].copy()

    for idx in range(1, len(phases)):
        ph = phases[idx]
        if ph.kind == "double":
            continue  # built together with the following single support
        if ph.kind == "single":
            sup = ph.poses[ph.support[0]]
            t_sup = ph.duration
            x_d, v_d = _target(_point(ph, inward), _point(ph, inward, landing=True), t_sup, params.double_support,
                               t_c, xi_d[idx])
            has_ds = phases[idx - 1].kind == "double"
            t_dbl = phases[idx - 1].duration if has_ds else 0.0
            if idx == singles[0]:
                p = p_prev
            else:
                a_w, b_w = params.placement_weights
                p = best_support_point(state_x, state_v, p_prev, x_d, v_d, t_sup,
                                       t_dbl, t_c, a_w, b_w)
                p = clamp_into(p, place_sole(sup, soles[ph.support[0]]), margin)
            if has_ds:
                x0, v0, pp = state_x.copy(), state_v.copy(), p_prev.copy()
                def ev_ds(t: np.ndarray, x0=x0, v0=v0, pp=pp, p=p, T=t_dbl):  # type: ignore[no-untyped-def]
                    return lip_state(t, x0, v0, pp, t_c, p1=p, duration=T)
                evaluators.append(ev_ds)
                lengths.append(t_dbl)
                xe, ve, _, _ = lip_state(np.array([t_dbl]), x0, v0, pp, t_c, p1=p, duration=t_dbl)
                state_x, state_v = xe[0], ve[0]
            x0, v0 = state_x.copy(), state_v.copy()
            def ev_ss(t: np.ndarray, x0=x0, v0=v0, p=p):  # type: ignore[no-untyped-def]
                return lip_state(t, x0, v0, p, t_c)
            evaluators.append(ev_ss)
            lengths.append(t_sup)
            xe, ve, _, _ = lip_state(np.array([t_sup]), x0, v0, p, t_c)
            state_x, state_v = xe[0], ve[0]
            if not np.all(np.isfinite(state_x)):
                raise WalkingError(f"the LIP diverged at step {ph.step}; shorten walking.single_support")
            p_prev = np.asarray(p, dtype=float)
        elif ph.kind == "stop":
            final = [ph.poses["left"], ph.poses["right"]]
            c1 = 0.5 * (final[0][:2] + final[1][:2])
            T1, ev1, _ = _transition_segment(state_x, state_v, p_prev, c1, zero, c1, t_c, final,
                                             both, margin, durations_of(ph.duration), exact=True)
            evaluators.append(ev1)
            lengths.append(T1)

    # Re-time the phases with the (possibly lengthened) start and stop.
    out_phases: list[Phase] = []
    segments: list[tuple[float, float, Evaluator]] = []
    t = 0.0
    for ph, T, ev in zip(phases, lengths, evaluators, strict=True):
        out_phases.append(Phase(ph.kind, t, t + T, ph.support, ph.swing, ph.step, ph.poses, ph.target))
        segments.append((t, t + T, ev))
        t += T
    return out_phases, segments
