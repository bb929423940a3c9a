"""The nominal standing configuration: feet flat under the hips, knees slightly bent, CoM over the feet.

A small damped least-squares solve (Levenberg–Marquardt on the 6-D pose error of each sole,
``Δq = (JᵀJ + λ²I)⁻¹ Jᵀ e`` with ``e = log₆(T_sole⁻¹ T_target)``, Nakamura & Hanafusa 1986)
over the leg joints only, with the root fixed. The targets are the soles' poses at the
neutral (straight-leg) configuration, raised by ``bend`` × leg length towards the hips and
shifted along x so that the centre of mass lies above the midpoint of the two sole centres.
The straight leg is singular for a vertical move, so the solve starts from a bent knee
(:func:`passo.robot.leg_analysis.knee_bend`).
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
    knee_start: float = 0.0  # the knee's value to start from (bent, see passo.robot.leg_analysis)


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
    # both soles on one plane (left and right meshes may differ by microns), raised by the bend
    z = float(np.mean([T.translation[2] for T in targets])) + bend * leg_length
    targets = [pin.SE3(T.rotation, np.array([T.translation[0], T.translation[1], z])) for T in targets]
    q = q0.copy()
    for lg in legs:
        if lg.knee_iq is not None:
            q[lg.knee_iq] = lg.knee_start
    lo, hi = model.lowerPositionLimit, model.upperPositionLimit
    residual = np.inf
    for _ in range(8):  # move the feet under the CoM, then solve again (a fixed point: few rounds)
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


def _subtree_geoms(model: pin.Model, geom_model: pin.GeometryModel, joint: str) -> list[int]:
    """Collision geometries moved by ``joint`` (its pinocchio subtree)."""
    sub = set(model.subtrees[model.getJointId(joint)])
    return [k for k, g in enumerate(geom_model.geometryObjects) if g.parentJoint in sub]


def clear_arms(
    model: pin.Model,
    geom_model: pin.GeometryModel,
    q: np.ndarray,
    arms: dict[str, tuple[str, ...]],
    legs: dict[str, tuple[str, ...]],
    *,
    margin: float = 0.04,
    step: float = 0.02,
    max_roll: float = 0.6,
) -> np.ndarray:
    """``q`` with each arm rolled outward until its links are ``margin`` from both legs' links.

    For each arm whose collision geometry comes closer than ``margin`` to a leg's (exact coal
    distances over the arm × leg geometry pairs only), the shoulder's roll — of the arm's
    three proximal joints, the one whose axis is closest to the forward (x) axis — turns by
    ``step`` at a time in the sense that moves the arm's far end away from the body's
    sagittal plane, until the distance is ≥ ``margin``, the joint reaches its limit or
    ``max_roll``. Nothing here knows a link name: arms and legs are the humanoid description's
    joint chains. Arms without geometry, or already clear, are left as they are.

    Args:
        model, geom_model: pinocchio model and collision model.
        q: the standing configuration (root placed, robot facing +x).
        arms, legs: ``{side: joint names}`` (proximal first).
        margin: the clearance to reach [m].
        step: roll increment [rad].
        max_roll: most the shoulder may roll [rad].
    """
    q = np.asarray(q, dtype=float).copy()
    leg_geoms = sorted({k for js in legs.values() if js for k in _subtree_geoms(model, geom_model, js[0])})
    data = model.createData()
    lo, hi = model.lowerPositionLimit, model.upperPositionLimit
    for joints in arms.values():
        joints = tuple(j for j in joints if model.existJointName(j) and model.joints[model.getJointId(j)].nq == 1)
        if not joints or not leg_geoms:
            continue
        arm_geoms = _subtree_geoms(model, geom_model, joints[0])
        if not arm_geoms:
            continue
        gm = geom_model.copy()
        gm.removeAllCollisionPairs()
        for a in arm_geoms:
            for b in leg_geoms:
                gm.addCollisionPair(pin.CollisionPair(a, b))
        gd = pin.GeometryData(gm)

        def clearance(x: np.ndarray, gm: pin.GeometryModel = gm, gd: pin.GeometryData = gd) -> float:
            pin.computeDistances(model, data, gm, gd, x)
            return min(float(r.min_distance) for r in gd.distanceResults)

        if clearance(q) >= margin:
            continue
        pin.computeJointJacobians(model, data, q)
        far = data.oMi[model.getJointId(joints[-1])].translation
        base = q[:3]
        best, best_axis = None, 0.0
        for j in joints[:3]:
            jid = model.getJointId(j)
            w = pin.getJointJacobian(model, data, jid, pin.LOCAL_WORLD_ALIGNED)[3:, model.joints[jid].idx_v]
            if abs(w[0]) > best_axis:
                best, best_axis = j, abs(w[0])
        assert best is not None
        jid = model.getJointId(best)
        w = pin.getJointJacobian(model, data, jid, pin.LOCAL_WORLD_ALIGNED)[3:, model.joints[jid].idx_v]
        v = np.cross(w, far - data.oMi[jid].translation)
        side = np.sign(far[1] - base[1]) or 1.0
        sense = 1.0 if v[1] * side > 0 else -1.0
        iq = model.joints[jid].idx_q
        start = q[iq]
        while abs(q[iq] - start) < max_roll and clearance(q) < margin:
            nxt = float(np.clip(q[iq] + sense * step, lo[iq], hi[iq]))
            if nxt == q[iq]:
                break
            q[iq] = nxt
    return q
