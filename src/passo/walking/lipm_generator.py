"""Generator ``"lipm"``: the thesis' algorithm (ch. 9; Kajita et al. 2001, the nine steps).

For every single-support phase the support point ``p*`` is chosen by the modified foot
placement (eq. 9.28, :func:`~passo.walking.lip.best_support_point` when a double support
precedes it) so that the CoM state at the end of the step comes closest to the walking
primitive (eq. 9.17/9.18) of the next stride, expressed in the support foot's frame. Because
the feet must land where the footstep planner put them, ``p*`` is the ZMP inside the planned
sole: it is clamped to the sole shrunk by the ZMP margin. The CoM then follows the closed-form
LIP solution (eq. 9.12–9.13), in double support with the ZMP moving linearly between the
two support points.

The primitive's divergent component ``x + T_c ẋ`` is replaced by the one read backward from
the goal stance (:func:`_dcm_targets`): on a straight periodic walk both agree, on turns,
starts and stops only the latter is consistent with the steps that follow.

Start and stop: the thesis' primitives never rest, so the walk starts with a double support
whose piecewise-linear ZMP takes the CoM from rest at the middle of the start stance to the
first primitive's divergent component, and stops with one that brings it to rest in the
middle of the goal stance (:mod:`passo.walking.lip_transitions`); those phases are lengthened
until their ZMP stays inside the double-support polygon with the margin.
"""

from __future__ import annotations

import numpy as np

from passo.errors import WalkingError
from passo.walking.lip import best_support_point, lip_state, primitive, time_constant
from passo.walking.lip_transitions import Evaluator, transition_segment
from passo.walking.params import WalkingParams
from passo.walking.polygons import clamp_into, place_sole
from passo.walking.timeline import Phase, support_point, wrap_angle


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
    T0, ev0, _ = transition_segment(c0, zero, c0, xb, vb, p1[:2], t_c, stance0, both, margin,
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
            T1, ev1, _ = transition_segment(state_x, state_v, p_prev, c1, zero, c1, t_c, final,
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
