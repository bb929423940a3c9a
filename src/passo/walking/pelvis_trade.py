"""The pelvis rolls and yaws for legs that cannot hold their foot's roll (no ankle roll).

A leg of hip yaw, roll and pitch, knee and ankle pitch (``analytic5_yaw``,
:mod:`passo.kinematics.leg_structure`) holds its ankle point and the foot's yaw and pitch; the
foot's roll follows the leg: relative to a level pelvis, the sole is flat only when the ankle
lies under the hip in the lateral plane. Such a leg's hip centre lies in a plane fixed to its
sole (the three pitch axes are parallel), so with both soles flat the hips can only move along
those planes: the pelvis keeps the soles flat by rolling and yawing (the hip yaw joints turn
the yaw back at the feet), and in single support by rolling about the stance hip.

Per tick, for the soles in contact, the unknowns are the pelvis roll ``ρ`` (about the heading)
and its yaw offset ``ψ`` from the planned yaw, the equations the contact soles' rolls ``r``
(:attr:`passo.kinematics.LegIKSolution.roll`), solved by Levenberg–Marquardt with a small
pull ``μ`` towards the level, planned pelvis:

.. math:: Δx = −(JᵀJ + μI)^{−1}(Jᵀ r + μ x),\\qquad x = (ρ, ψ),\\qquad J = ∂r/∂x

(``J`` by forward differences, the leg IK batched over the ticks), both kept within
:data:`ROLL_MAX` and :data:`YAW_MAX`; after each update the pelvis position is moved again
so that the whole body's CoM follows the plan (the fixed point of
:class:`passo.walking.WholeBodyIK`). Ticks where no such pelvis exists (the soles further apart
or closer than the hips allow) keep a roll the leg misses and the solve reports them.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from passo.walking.timeline import LEFT, RIGHT, SIDES

ROLL_MAX = 0.35
"""How far the pelvis may roll for the legs [rad]."""
YAW_MAX = 0.35
"""How far the pelvis may turn from its planned yaw for the legs [rad]."""
SWING_WEIGHT = 1e-3
"""How much a swinging sole's roll counts against a contact sole's and the CoM (its roll is free in the air,
but kept small: the swing starts and ends flat, continuous with the double supports)."""
DAMPING = 1e-8
"""``λ``: Levenberg–Marquardt's damping (single supports have four equations for five unknowns:
the smallest step, from the level, planned pelvis, is taken)."""


def _contact_rolls(wb: Any, contact: dict[str, np.ndarray]) -> np.ndarray:
    """``(N, 2)`` the rolls the soles miss (0 for legs that hold their roll), a swinging sole's
    weighted by :data:`SWING_WEIGHT`."""
    cols = []
    for s in SIDES:
        r = wb._last_roll.get(s)
        cols.append(np.zeros(len(contact[s])) if r is None else np.where(contact[s], r, SWING_WEIGHT * r))
    return np.column_stack(cols)


def _residual(wb: Any, plan_com: np.ndarray, contact: dict[str, np.ndarray], p: np.ndarray, yaw: np.ndarray,
              feet: dict[str, np.ndarray], roll: np.ndarray) -> np.ndarray:
    """``(N, 5)``: the whole body's CoM error [m] and the contact soles' missed rolls [rad]."""
    q, _, _ = wb.configurations(p, yaw, feet, roll)
    return np.column_stack((wb.com_of(q) - plan_com, _contact_rolls(wb, contact)))


def cone_angle(wb: Any, feet: dict[str, np.ndarray]) -> np.ndarray:
    """``(N,)`` the pelvis turn [rad] that soles ``feet`` leave room for in double support.

    Each hip centre stays at its standing lateral offset from its (flat) sole, so the hip line,
    of fixed length ``h``, has the lateral component ``w − s₀ + h_y`` for soles ``w`` apart
    sideways (``s₀`` when standing, ``h_y`` the hips' own): the pelvis turns on a cone of half
    angle ``acos((w − s₀ + h_y) / h)`` about the lateral axis, roll and yaw shared.
    """
    H = {s: wb.legs[s].geometry.H for s in SIDES}
    if any(not np.all(np.isfinite(v)) for v in H.values()):
        return np.zeros(len(feet["left"]))
    d_hip = wb.R_pelvis0 @ (H["left"] - H["right"])
    stand = {s: wb._standing_foot(s)[0, :3, 3] for s in SIDES}
    s0 = float((stand["left"] - stand["right"])[1])
    d = feet["left"][:, :3, 3] - feet["right"][:, :3, 3]
    heading = np.arctan2(feet["left"][:, 1, 0] + feet["right"][:, 1, 0], feet["left"][:, 0, 0] + feet["right"][:, 0, 0])
    w = -np.sin(heading) * d[:, 0] + np.cos(heading) * d[:, 1]
    c = (w - s0 + float(d_hip[1])) / float(np.linalg.norm(d_hip))
    return np.arccos(np.clip(c, -1.0, 1.0))


def _solve(wb: Any, plan_com: np.ndarray, contact: dict[str, np.ndarray], feet: dict[str, np.ndarray],
           idx: np.ndarray, p: np.ndarray, yaw: np.ndarray, roll: np.ndarray, yaw_plan: np.ndarray,
           iterations: int, h: float, tol: float) -> None:
    """Levenberg–Marquardt on ticks ``idx`` from ``p``, ``yaw``, ``roll`` (updated in place)."""
    if len(idx) == 0:
        return
    held = np.column_stack([contact[s] for s in SIDES])
    sub_all = {s: feet[s][idx] for s in SIDES}
    c_all = {s: contact[s][idx] for s in SIDES}
    r_all = _residual(wb, plan_com[idx], c_all, p[idx], yaw[idx], sub_all, roll[idx])
    keep = np.abs(np.where(held[idx], r_all[:, 3:], 0.0)).max(axis=1) > tol
    idx, r0 = idx[keep], r_all[keep]
    for _ in range(iterations):
        if len(idx) == 0:
            break
        sub = {s: feet[s][idx] for s in SIDES}
        sub_contact = {s: contact[s][idx] for s in SIDES}
        com = plan_com[idx]
        x = np.column_stack((p[idx], roll[idx], yaw[idx] - yaw_plan[idx]))
        J = np.zeros((len(idx), 5, 5))  # (tick, residual, unknown)
        for k in range(5):
            xk = x.copy()
            xk[:, k] += h
            J[:, :, k] = (_residual(wb, com, sub_contact, xk[:, :3], yaw_plan[idx] + xk[:, 4], sub, xk[:, 3]) - r0) / h
        A = np.einsum("mri,mrj->mij", J, J) + DAMPING * np.eye(5)
        dx = -np.linalg.solve(A, np.einsum("mri,mr->mi", J, r0)[..., None])[..., 0]
        p[idx] = x[:, :3] + dx[:, :3]
        roll[idx] = np.clip(x[:, 3] + dx[:, 3], -ROLL_MAX, ROLL_MAX)
        yaw[idx] = yaw_plan[idx] + np.clip(x[:, 4] + dx[:, 4], -YAW_MAX, YAW_MAX)
        r0 = _residual(wb, com, sub_contact, p[idx], yaw[idx], sub, roll[idx])
        keep = np.abs(np.where(held[idx], r0[:, 3:], 0.0)).max(axis=1) > tol
        idx, r0 = idx[keep], r0[keep]


def trade_pelvis(wb: Any, plan: Any, feet: dict[str, np.ndarray], p: np.ndarray, yaw: np.ndarray,
                 J_inv: np.ndarray | None = None, *, iterations: int = 20, h: float = 1e-6,
                 tol: float = 1e-9) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Pelvis positions, yaws and rolls that keep the contact soles flat (see module docstring).

    The pelvis position, roll and yaw ``x = (p, ρ, ψ)`` of each tick that needs it are solved
    together for the CoM error and the soles' rolls (Levenberg–Marquardt, the Jacobian by
    forward differences): rolling the pelvis moves the CoM, and a hip held in the plane above
    its sole moves the pelvis with the roll. The double supports are solved first, from the
    pelvis turned by the :func:`cone_angle` in yaw (one branch of the cone for the whole walk:
    no jumps between ticks), then the
    single supports, whose pelvis turns freely about the stance hip, from the pelvis
    interpolated between the double supports around them.

    Args:
        wb: the :class:`~passo.walking.WholeBodyIK` (its :meth:`configurations` and ``com_of``).
        plan: the centroidal plan (``support``, ``com``).
        feet: ``{side: (N, 4, 4)}`` foot targets.
        p, yaw: ``(N, 3)`` pelvis positions and ``(N,)`` planned yaws from the CoM fixed point.
        J_inv: unused (the CoM is one of the equations here).

    Returns:
        ``(p, yaw, roll)``.
    """
    n = len(p)
    contact = {s: (plan.support & bit).astype(bool) for s, bit in zip(SIDES, (LEFT, RIGHT), strict=True)}
    yaw_plan = yaw.copy()
    p, yaw, roll = p.copy(), yaw.copy(), np.zeros(n)
    double = contact["left"] & contact["right"]
    ds = np.flatnonzero(double)
    cone = np.minimum(cone_angle(wb, {s: feet[s][ds] for s in SIDES}), YAW_MAX)
    yaw[ds] += cone
    _solve(wb, plan.com, contact, feet, ds, p, yaw, roll, yaw_plan, iterations, h, tol)
    ss = np.flatnonzero(~double)
    if len(ds) and len(ss):  # single supports from their double supports' pelvis, interpolated
        t = np.arange(n, dtype=float)
        roll[ss] = np.interp(t[ss], t[ds], roll[ds])
        yaw[ss] = yaw_plan[ss] + np.interp(t[ss], t[ds], (yaw - yaw_plan)[ds])
        p[ss] += np.column_stack([np.interp(t[ss], t[ds], (p - plan.com)[ds, k]) for k in range(3)]) - (
            p[ss] - plan.com[ss])
    _solve(wb, plan.com, contact, feet, ss, p, yaw, roll, yaw_plan, iterations, h, tol)
    return p, yaw, roll
