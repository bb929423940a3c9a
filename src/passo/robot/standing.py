"""The nominal standing configuration: feet flat under the hips, knees slightly bent, CoM over the feet.

A small damped least-squares solve (Levenberg–Marquardt on the 6-D pose error of each sole,
``Δq = (JᵀJ + λ²I)⁻¹ Jᵀ e`` with ``e = log₆(T_sole⁻¹ T_target)``, Nakamura & Hanafusa 1986)
over the leg joints only, with the root fixed. The targets are the soles' poses at the
neutral (straight-leg) configuration, raised by ``bend`` × leg length towards the hips and
shifted along x so that the centre of mass lies above the midpoint of the two sole centres.
The straight leg is singular for a vertical move, so the solve starts from a bent knee: the
pitch joint between hip and ankle, turned the way that moves the ankle backwards.
The general inverse kinematics lives in :mod:`passo.kinematics`; this one only has to find a
pose once when a robot is loaded.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin


@dataclass
class LegChain:
    """The indices a standing solve needs for one leg."""

    iq: np.ndarray  # q indices of the leg joints
    iv: np.ndarray  # v indices
    foot_frame: int
    T_foot_sole: pin.SE3
    knee_iq: int | None  # q index of the knee, None when the leg has no pitch joint in between


def knee_seed(model: pin.Model, data: pin.Data, q0: np.ndarray, leg: LegChain, angle: float = 0.5) -> float:
    """A knee angle [rad] of magnitude ≤ ``angle`` that moves the ankle backwards (−x), within limits."""
    if leg.knee_iq is None:
        return 0.0
    lo, hi = model.lowerPositionLimit[leg.knee_iq], model.upperPositionLimit[leg.knee_iq]
    pin.framesForwardKinematics(model, data, q0)
    x0 = data.oMf[leg.foot_frame].translation[0]
    q = q0.copy()
    q[leg.knee_iq] = q0[leg.knee_iq] + 0.1
    pin.framesForwardKinematics(model, data, q)
    sign = 1.0 if data.oMf[leg.foot_frame].translation[0] < x0 else -1.0
    room = hi - q0[leg.knee_iq] if sign > 0 else q0[leg.knee_iq] - lo
    if room < 0.05:  # that way is blocked by the limit: bend the other way
        sign, room = -sign, (q0[leg.knee_iq] - lo if sign > 0 else hi - q0[leg.knee_iq])
    return float(q0[leg.knee_iq] + sign * min(angle, 0.8 * room))


def solve_standing(
    model: pin.Model,
    q0: np.ndarray,
    legs: list[LegChain],
    *,
    leg_length: float,
    bend: float = 0.03,
    iterations: int = 200,
) -> tuple[np.ndarray, float]:
    """The standing configuration with the root at identity, and its residual [m or rad].

    Args:
        model: the pinocchio model (free-flyer root).
        q0: the neutral configuration (straight legs).
        legs: both legs.
        leg_length: hip-to-sole distance [m]; the soles rise by ``bend * leg_length``.
        bend: how much the hips drop relative to the straight legs (fraction of leg length).
        iterations: Levenberg–Marquardt iterations per CoM correction.
    """
    data = model.createData()
    pin.framesForwardKinematics(model, data, q0)
    targets = [data.oMf[lg.foot_frame] * lg.T_foot_sole for lg in legs]
    targets = [pin.SE3(T.rotation, T.translation + np.array([0.0, 0.0, bend * leg_length])) for T in targets]
    q = q0.copy()
    for lg in legs:
        if lg.knee_iq is not None:
            q[lg.knee_iq] = knee_seed(model, data, q0, lg)
    lo, hi = model.lowerPositionLimit, model.upperPositionLimit
    residual = np.inf
    for _ in range(4):  # move the feet under the CoM, then solve again
        for _ in range(iterations):
            pin.forwardKinematics(model, data, q)
            pin.updateFramePlacements(model, data)
            residual = 0.0
            for lg, T in zip(legs, targets, strict=True):
                T_sole = data.oMf[lg.foot_frame] * lg.T_foot_sole
                err = pin.log6(T_sole.actInv(T)).vector
                J_foot = pin.computeFrameJacobian(model, data, q, lg.foot_frame, pin.LOCAL)
                J = lg.T_foot_sole.toActionMatrixInverse() @ J_foot[:, lg.iv]
                dq = np.linalg.solve(J.T @ J + 1e-6 * np.eye(len(lg.iv)), J.T @ err)
                q[lg.iq] = np.clip(q[lg.iq] + dq, lo[lg.iq], hi[lg.iq])
                residual = max(residual, float(np.linalg.norm(err)))
            if residual < 1e-8:
                break
        com = pin.centerOfMass(model, data, q)
        mid = np.mean([T.translation for T in targets], axis=0)
        dx = com[0] - mid[0]
        if abs(dx) < 1e-5:
            break
        targets = [pin.SE3(T.rotation, T.translation + np.array([dx, 0.0, 0.0])) for T in targets]
    return q, residual
