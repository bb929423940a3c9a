"""The 3D linear inverted pendulum (LIP-3D) and its walking primitives (thesis ch. 9; Kajita 2001).

The robot is a point mass at constant height ``z_c`` above the floor, supported at the ZMP
``p``; each horizontal axis obeys (thesis eq. 9.10, Kajita et al., IROS 2001)

.. math:: \\ddot x = \\frac{g}{z_c}(x - p) = \\frac{x - p}{T_c^2}, \\qquad T_c = \\sqrt{z_c/g}.

With ``p`` constant over a step the solution is (9.12–9.13)

.. math::
    x(t) = (x_0 - p)\\cosh(t/T_c) + T_c\\,\\dot x_0 \\sinh(t/T_c) + p, \\qquad
    \\dot x(t) = \\frac{x_0 - p}{T_c}\\sinh(t/T_c) + \\dot x_0 \\cosh(t/T_c).

With ``p`` moving linearly from ``p_0`` to ``p_1`` over ``T`` (a double-support phase) the
particular solution is ``p(t)`` itself (its second derivative is zero), so
``x(t) = p(t) + (x_0 - p_0) C(t) + T_c (\\dot x_0 - \\dot p) S(t)``.

The walking primitive (9.17/9.18) is the symmetric step that starts and ends at a fixed
offset from the support point: ending at ``x̄ = s_x/2`` (sagittal) and ``ȳ = ±s_y/2``
(lateral) it has end velocities

.. math:: \\bar v_x = \\frac{C + 1}{T_c S}\\,\\bar x, \\qquad \\bar v_y = \\frac{C - 1}{T_c S}\\,\\bar y,

with ``C = cosh(T_sup/T_c)``, ``S = sinh(T_sup/T_c)``. Foot placements follow the walking
parameters (9.19–9.21) and Kajita's modified foot placement (9.28) picks the support point
``p*`` that brings the end-of-step state closest to the desired one,

.. math:: p^* = -\\frac{a(C-1)}{D}(x^d - C x_i - T_c S \\dot x_i)
                - \\frac{b S}{T_c D}(\\dot x^d - \\frac{S}{T_c} x_i - C \\dot x_i),
          \\quad D = a (C-1)^2 + b (S/T_c)^2.

These few closed forms are written here by hand: no Python library offers the LIP walking
primitives, and their closed forms are what the thesis' algorithm is made of.
"""

from __future__ import annotations

import numpy as np

G = 9.81
"""Gravity [m/s²]."""


def time_constant(z_c: float, g: float = G) -> float:
    """``T_c = sqrt(z_c / g)`` [s] of a LIP of height ``z_c`` [m]."""
    return float(np.sqrt(z_c / g))


def lip_state(
    t: np.ndarray | float,
    x0: np.ndarray | float,
    v0: np.ndarray | float,
    p0: np.ndarray | float,
    t_c: float,
    p1: np.ndarray | float | None = None,
    duration: float | None = None,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Closed-form LIP state at times ``t`` after ``(x0, v0)`` (eq. 9.12–9.13).

    The ZMP is ``p0`` (constant) or, when ``p1`` and ``duration`` are given, moves linearly
    from ``p0`` to ``p1`` over ``duration``. Works per axis, broadcasting ``t`` (shape ``(N,)``)
    against the state (scalars or ``(2,)`` for x and y at once).

    Returns:
        ``(x, v, a, p)``: position, velocity, acceleration and ZMP, each ``(N, …)``.
    """
    t = np.asarray(t, dtype=float)
    tt = t.reshape(t.shape + (1,) * np.ndim(x0))
    x0 = np.asarray(x0, dtype=float)
    v0 = np.asarray(v0, dtype=float)
    p0 = np.asarray(p0, dtype=float)
    if p1 is None or duration is None or duration <= 0.0:
        pdot = np.zeros_like(p0)
    else:
        pdot = (np.asarray(p1, dtype=float) - p0) / duration
    c = np.cosh(tt / t_c)
    s = np.sinh(tt / t_c)
    p = p0 + pdot * tt
    x = p + (x0 - p0) * c + t_c * (v0 - pdot) * s
    v = pdot + (x0 - p0) / t_c * s + (v0 - pdot) * c
    a = (x - p) / t_c**2
    return x, v, a, p


def primitive_end_velocity(x_bar: np.ndarray | float, y_bar: np.ndarray | float,
                           t_sup: float, t_c: float) -> tuple[np.ndarray, np.ndarray]:
    """End velocities of the walking primitive ending at ``(x̄, ȳ)`` (eq. 9.17/9.18)."""
    c = np.cosh(t_sup / t_c)
    s = np.sinh(t_sup / t_c)
    return (c + 1.0) / (t_c * s) * np.asarray(x_bar), (c - 1.0) / (t_c * s) * np.asarray(y_bar)


def primitive(stride: np.ndarray, t_sup: float, t_dbl: float, t_c: float) -> tuple[np.ndarray, np.ndarray]:
    """The periodic primitive of one step cycle, with an optional double-support phase.

    One cycle is a single support of ``t_sup`` on ``p = 0`` followed by a double support of
    ``t_dbl`` with the ZMP moving linearly to the next support point. The sagittal axis is
    periodic up to a shift (``x(T) = x(0) + s_x``, ``v(T) = v(0)``, next point at ``s_x``), the
    lateral axis alternates (``y(T) = -y(0)``, ``v(T) = -v(0)``, next point at ``s_y``, the one
    after back at 0 — i.e. the ZMP alternates ``0, s_y, 0, …`` around the midline ``s_y/2``).
    The state returned is the one at the END of the single support. With ``t_dbl = 0`` this
    is exactly eq. 9.17/9.18: ``(s_x/2, s_y/2)`` with the velocities of
    :func:`primitive_end_velocity`.

    Args:
        stride: ``(2,)`` the next support point in the current support frame ``(s_x, s_y)`` [m].

    Returns:
        ``(position (2,), velocity (2,))`` at the end of the single support, support frame.
    """
    sx, sy = float(stride[0]), float(stride[1])
    if t_dbl <= 0.0:
        vx, vy = primitive_end_velocity(sx / 2.0, sy / 2.0, t_sup, t_c)
        return np.array([sx / 2.0, sy / 2.0]), np.array([float(vx), float(vy)])
    # The cycle map from the end of single support, linear: state' = M state + m * s.
    # Sagittal: DS from 0 to s, then SS on s; periodic when state' = state + (s, 0).
    # Lateral (relative to the midline s/2): the same map with alternation state' = -state.
    out_x, out_v = [], []
    for s_ax, sign in ((sx, 1.0), (sy, -1.0)):
        def cycle(x: float, v: float, s_ax: float = s_ax) -> tuple[float, float]:
            x1, v1, _, _ = lip_state(t_dbl, x, v, 0.0, t_c, p1=s_ax, duration=t_dbl)
            x2, v2, _, _ = lip_state(t_sup, float(x1), float(v1), s_ax, t_c)
            return float(x2), float(v2)
        # Solve for (x, v) with cycle(x, v) = target(x, v) by linearity (3 evaluations).
        f0 = np.array(cycle(0.0, 0.0))
        jx = np.array(cycle(1.0, 0.0)) - f0
        jv = np.array(cycle(0.0, 1.0)) - f0
        m = np.column_stack([jx, jv])
        if sign > 0:  # x' = x + s, v' = v
            lhs, rhs = m - np.eye(2), np.array([s_ax, 0.0]) - f0
        else:  # x' - s = -(x - 0) mirrored about s/2: x' = s - x, v' = -v
            lhs, rhs = m + np.eye(2), np.array([s_ax, 0.0]) - f0
        x, v = np.linalg.solve(lhs, rhs)
        out_x.append(x)
        out_v.append(v)
    return np.array(out_x), np.array(out_v)


def foot_placement(p_prev: np.ndarray, theta_prev: float, stride: np.ndarray, n: int) -> np.ndarray:
    """Next foot placement from the walking parameters (eq. 9.19–9.21).

    ``p_n = p_{n-1} + R(θ_{n-1}) [s_x, -(-1)^n s_y]``: the stride is expressed in the previous
    support foot's frame, its lateral part alternating sides with the step number ``n``.
    """
    c, s = np.cos(theta_prev), np.sin(theta_prev)
    d = np.array([stride[0], -((-1.0) ** n) * stride[1]])
    return np.asarray(p_prev, dtype=float) + np.array([c * d[0] - s * d[1], s * d[0] + c * d[1]])


def modified_foot_placement(x_i: np.ndarray, v_i: np.ndarray, x_d: np.ndarray, v_d: np.ndarray,
                            t_sup: float, t_c: float, a: float = 10.0, b: float = 1.0) -> np.ndarray:
    """Kajita's modified foot placement (eq. 9.28), per axis.

    Minimizes ``a (x^d - x_f)^2 + b (v^d - v_f)^2`` over the support point, where ``(x_f, v_f)``
    is the state after a single support of ``t_sup`` started at ``(x_i, v_i)``.
    """
    c = np.cosh(t_sup / t_c)
    s = np.sinh(t_sup / t_c)
    d = a * (c - 1.0) ** 2 + b * (s / t_c) ** 2
    x_i, v_i, x_d, v_d = (np.asarray(z, dtype=float) for z in (x_i, v_i, x_d, v_d))
    return (-a * (c - 1.0) / d * (x_d - c * x_i - t_c * s * v_i)
            - b * s / (t_c * d) * (v_d - s / t_c * x_i - c * v_i))


def best_support_point(x_i: np.ndarray, v_i: np.ndarray, p_prev: np.ndarray,
                       x_d: np.ndarray, v_d: np.ndarray, t_sup: float, t_dbl: float, t_c: float,
                       a: float = 10.0, b: float = 1.0) -> np.ndarray:
    """Eq. 9.28 generalized to a double support before the single support.

    From ``(x_i, v_i)`` the ZMP moves linearly from ``p_prev`` to ``p`` over ``t_dbl`` and then
    stays at ``p`` for ``t_sup``. The end state is affine in ``p``, ``x_f = α + β p``,
    ``v_f = γ + δ p``, so the minimizer of ``a (x^d - x_f)^2 + b (v^d - v_f)^2`` is
    ``p = (a β (x^d - α) + b δ (v^d - γ)) / (a β² + b δ²)``. With ``t_dbl = 0`` it equals
    :func:`modified_foot_placement`.
    """
    def end_state(p: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        x, v = np.asarray(x_i, dtype=float), np.asarray(v_i, dtype=float)
        if t_dbl > 0.0:
            x, v, _, _ = lip_state(t_dbl, x, v, p_prev, t_c, p1=p, duration=t_dbl)
        x, v, _, _ = lip_state(t_sup, x, v, p, t_c)
        return x, v

    zero = np.zeros_like(np.asarray(x_i, dtype=float))
    alpha, gamma = end_state(zero)
    x1, v1 = end_state(zero + 1.0)
    beta, delta = x1 - alpha, v1 - gamma
    return (a * beta * (x_d - alpha) + b * delta * (v_d - gamma)) / (a * beta**2 + b * delta**2)


def quintic(t: np.ndarray, duration: float, start: tuple[np.ndarray, np.ndarray, np.ndarray],
            end: tuple[np.ndarray, np.ndarray, np.ndarray]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Quintic polynomial from ``(x, v, a)`` at 0 to ``(x, v, a)`` at ``duration``, per axis.

    Returns ``(x, v, a)`` at ``t`` (``(N, …)``). Used to start and stop the LIP: the ZMP that
    realizes it is ``p = x - T_c² ẍ`` (eq. 9.10 read backwards).
    """
    x0, v0, a0 = (np.asarray(z, dtype=float) for z in start)
    x1, v1, a1 = (np.asarray(z, dtype=float) for z in end)
    T = float(duration)
    # Coefficients c3..c5 from the end conditions (standard minimum-jerk boundary problem).
    m = np.array([[T**3, T**4, T**5], [3 * T**2, 4 * T**3, 5 * T**4], [6 * T, 12 * T**2, 20 * T**3]])
    rhs = np.stack([x1 - (x0 + v0 * T + 0.5 * a0 * T**2), v1 - (v0 + a0 * T), a1 - a0])
    c3, c4, c5 = np.linalg.solve(m, rhs.reshape(3, -1)).reshape((3, *np.shape(x0)))
    tt = np.asarray(t, dtype=float).reshape(np.shape(t) + (1,) * np.ndim(x0))
    x = x0 + v0 * tt + 0.5 * a0 * tt**2 + c3 * tt**3 + c4 * tt**4 + c5 * tt**5
    v = v0 + a0 * tt + 3 * c3 * tt**2 + 4 * c4 * tt**3 + 5 * c5 * tt**4
    a = a0 + 6 * c3 * tt + 12 * c4 * tt**2 + 20 * c5 * tt**3
    return x, v, a
