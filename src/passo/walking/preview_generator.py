"""Generator ``"preview"``: Kajita's ZMP preview control (Kajita et al., ICRA 2003).

The CoM is a cart on a table of height ``z_c``: with state ``x = (c, ċ, c̈)`` per axis and the
jerk as input, sampled at ``Δt``,

.. math:: x_{k+1} = A x_k + B u_k, \\qquad p_k = C x_k = c_k - \\frac{z_c}{g} \\ddot c_k,

and the jerk minimizes ``Σ Q_e e_k² + R u_k²`` (``e = p − p^{ref}``) knowing ``N`` future
references (Katayama's integral form, as in Kajita 2003):

.. math:: u_k = -G_i \\sum_{i \\le k} e_i - G_x x_k - \\sum_{j=1}^{N} G_p(j)\\, p^{ref}_{k+j}.

The gains come from the discrete algebraic Riccati equation of the augmented system
(``scipy.linalg.solve_discrete_are``). The ZMP reference sits at the sole centre during single
support and moves linearly between the feet during double support; it starts and ends in the
middle of the stance, so the CoM starts from and comes to rest. The plan's ZMP is the
cart-table output ``C x``, exactly consistent with its CoM.

Written here because no Python package offers a ZMP preview controller on arbitrary footstep
plans (placo's is a C++ walk engine with its own footstep model).
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np
from scipy.linalg import solve_discrete_are

from passo.walking.lip import G
from passo.walking.timeline import Phase, support_point


@lru_cache(maxsize=16)
def preview_gains(dt: float, z_c: float, horizon: int, q_e: float, r: float) -> tuple[float, np.ndarray, np.ndarray]:
    """``(G_i, G_x (3,), G_p (horizon,))`` of the preview controller (Katayama / Kajita 2003)."""
    a = np.array([[1.0, dt, dt * dt / 2.0], [0.0, 1.0, dt], [0.0, 0.0, 1.0]])
    b = np.array([[dt**3 / 6.0], [dt * dt / 2.0], [dt]])
    c = np.array([[1.0, 0.0, -z_c / G]])
    a1 = np.block([[np.eye(1), c @ a], [np.zeros((3, 1)), a]])
    b1 = np.vstack([c @ b, b])
    q = np.zeros((4, 4))
    q[0, 0] = q_e
    rr = np.array([[r]])
    p = solve_discrete_are(a1, b1, q, rr)
    s = rr + b1.T @ p @ b1
    k = np.linalg.solve(s, b1.T @ p @ a1)
    g_i = float(k[0, 0])
    g_x = k[0, 1:].copy()
    ac = a1 - b1 @ k
    x = -ac.T @ p @ np.array([[1.0], [0.0], [0.0], [0.0]])
    g_p = np.empty(horizon)
    g_p[0] = -g_i
    for j in range(1, horizon):
        g_p[j] = float(np.linalg.solve(s, b1.T @ x)[0, 0])
        x = ac.T @ x
    return g_i, g_x, g_p


def zmp_reference(phases: list[Phase], time: np.ndarray, inward: float = 0.0) -> np.ndarray:
    """The ``(N, 2)`` ZMP reference at ``time`` (see the module docstring)."""
    ref = np.zeros((len(time), 2))
    start = phases[0]
    c0 = 0.5 * (start.poses["left"][:2] + start.poses["right"][:2])
    knots_t: list[float] = [start.t0]
    knots_p: list[np.ndarray] = [c0]
    for ph in phases:
        if ph.kind == "start":
            hold = ph.t0 + 0.5 * ph.duration
            knots_t.append(hold)
            knots_p.append(c0)
        elif ph.kind == "single":
            p = support_point(ph.poses[ph.support[0]], ph.support[0], inward)
            knots_t += [ph.t0, ph.t1]
            knots_p += [p, p]
        elif ph.kind == "stop":
            c1 = 0.5 * (ph.poses["left"][:2] + ph.poses["right"][:2])
            knots_t += [ph.t0 + 0.5 * ph.duration, ph.t1]
            knots_p += [c1, c1]
    kt = np.asarray(knots_t)
    kp = np.asarray(knots_p)
    for ax in range(2):
        ref[:, ax] = np.interp(time, kt, kp[:, ax])
    return ref


def preview_track(ref: np.ndarray, dt: float, com_height: float, *, horizon_s: float = 1.6, q_e: float = 1.0,
                  r: float = 1e-6, x0: np.ndarray | None = None
                  ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The cart-table CoM that tracks a ZMP reference ``ref (N, 2)`` sampled at ``dt``.

    Returns CoM position, velocity, acceleration and the cart-table ZMP, each ``(N, 2)``; the
    state starts at ``x0`` (``(3, 2)``: position, velocity, acceleration per axis; default at
    rest on ``ref[0]``) and the reference is held at its last value beyond the end.
    """
    n_prev = max(1, round(horizon_s / dt))
    g_i, g_x, g_p = preview_gains(float(dt), float(com_height), int(n_prev), float(q_e), float(r))
    n = len(ref)
    padded = np.vstack([ref, np.repeat(ref[-1:], n_prev + 1, axis=0)])
    # Preview term for every tick at once: f_k = Σ_j G_p(j) ref_{k+j}, j = 1..N.
    windows = np.lib.stride_tricks.sliding_window_view(padded[1:], n_prev, axis=0)[:n]  # (n, 2, N)
    f = windows @ g_p
    a = np.array([[1.0, dt, dt * dt / 2.0], [0.0, 1.0, dt], [0.0, 0.0, 1.0]])
    b = np.array([dt**3 / 6.0, dt * dt / 2.0, dt])
    c = np.array([1.0, 0.0, -com_height / G])
    x = np.zeros((3, 2))
    if x0 is None:
        x[0] = ref[0]
    else:
        x[:] = x0
    states = np.empty((n, 3, 2))
    err_sum = np.zeros(2)
    for k in range(n):
        states[k] = x
        err_sum += c @ x - ref[k]
        u = -g_i * err_sum - g_x @ x - f[k]
        x = a @ x + np.outer(b, u)
    zmp = np.einsum("j,njk->nk", c, states)
    return states[:, 0], states[:, 1], states[:, 2], zmp


def preview_pattern(phases: list[Phase], time: np.ndarray, dt: float, com_height: float, *,
                    horizon_s: float = 1.6, q_e: float = 1.0, r: float = 1e-6,
                    inward: float = 0.0) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """CoM position, velocity, acceleration, ZMP and ZMP reference (each ``(N, 2)``) at ``time``."""
    ref = zmp_reference(phases, time, inward)
    com, vel, acc, zmp = preview_track(ref, dt, com_height, horizon_s=horizon_s, q_e=q_e, r=r)
    return com, vel, acc, zmp, ref
