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
DAMPING = 1e-8
"""``λ``: Levenberg–Marquardt's damping (single supports have four equations for five unknowns:
the smallest step, from the level, planned pelvis, is taken)."""


def _contact_rolls(wb: Any, contact: dict[str, np.ndarray]) -> np.ndarray:
    """``(N, 2)`` the rolls the contact soles miss (0 for legs that hold their roll)."""
    cols = []
    for s in SIDES:
        r = wb._last_roll.get(s)
        cols.append(np.zeros(len(contact[s])) if r is None else np.where(contact[s], r, 0.0))
    return np.column_stack(cols)


def _residual(wb: Any, plan_com: np.ndarray, contact: dict[str, np.ndarray], p: np.ndarray, yaw: np.ndarray,
              feet: dict[str, np.ndarray], roll: np.ndarray) -> np.ndarray:
    """``(N, 5)``: the whole body's CoM error [m] and the contact soles' missed rolls [rad]."""
    q, _, _ = wb.configurations(p, yaw, feet, roll)
    return np.column_stack((wb.com_of(q) - plan_com, _contact_rolls(wb, contact)))


def trade_pelvis(wb: Any, plan: Any, feet: dict[str, np.ndarray], p: np.ndarray, yaw: np.ndarray,
                 J_inv: np.ndarray | None = None, *, iterations: int = 20, h: float = 1e-6,
                 tol: float = 1e-9) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Pelvis positions, yaws and rolls that keep the contact soles flat (see module docstring).

    The pelvis position, roll and yaw ``x = (p, ρ, ψ)`` of each tick that needs it are solved
    together for the CoM error and the contact soles' rolls (Levenberg–Marquardt, the Jacobian
    by forward differences): rolling the pelvis moves the CoM, and a hip held in the plane above
    its sole moves the pelvis with the roll.

    Args:
        wb: the :class:`~passo.walking.WholeBodyIK` (its :meth:`configurations` and ``com_of``).
        plan: the centroidal plan (``support``, ``com``).
        feet: ``{side: (N, 4, 4)}`` foot targets.
        p, yaw: ``(N, 3)`` pelvis positions and ``(N,)`` planned yaws from the CoM fixed point.
        J_inv: unused (kept for the caller's signature).

    Returns:
        ``(p, yaw, roll)``.
    """
    n = len(p)
    contact = {s: (plan.support & bit).astype(bool) for s, bit in zip(SIDES, (LEFT, RIGHT), strict=True)}
    yaw_plan = yaw.copy()
    roll = np.zeros(n)
    p = p.copy()
    r0 = _residual(wb, plan.com, contact, p, yaw, feet, roll)
    idx = np.flatnonzero(np.abs(r0[:, 3:]).max(axis=1) > tol)
    for _ in range(iterations):
        if len(idx) == 0:
            break
        sub = {s: feet[s][idx] for s in SIDES}
        sub_contact = {s: contact[s][idx] for s in SIDES}
        com = plan.com[idx]
        x = np.column_stack((p[idx], roll[idx], yaw[idx] - yaw_plan[idx]))
        r = r0[idx]
        J = np.zeros((len(idx), 5, 5))  # (tick, residual, unknown)
        for k in range(5):
            xk = x.copy()
            xk[:, k] += h
            J[:, :, k] = (_residual(wb, com, sub_contact, xk[:, :3], yaw_plan[idx] + xk[:, 4], sub, xk[:, 3]) - r) / h
        A = np.einsum("mri,mrj->mij", J, J) + DAMPING * np.eye(5)
        g = np.einsum("mri,mr->mi", J, r)
        dx = -np.linalg.solve(A, g[..., None])[..., 0]
        p[idx] = x[:, :3] + dx[:, :3]
        roll[idx] = np.clip(x[:, 3] + dx[:, 3], -ROLL_MAX, ROLL_MAX)
        yaw[idx] = yaw_plan[idx] + np.clip(x[:, 4] + dx[:, 4], -YAW_MAX, YAW_MAX)
        r0[idx] = _residual(wb, com, sub_contact, p[idx], yaw[idx], sub, roll[idx])
        idx = idx[np.abs(r0[idx, 3:]).max(axis=1) > tol]
    return p, yaw, roll
