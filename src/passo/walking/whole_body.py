"""Whole-body trajectory: the centroidal plan → joint angles at the control rate (thesis eq. 9.3).

Per tick the pelvis takes the planned yaw (roll and pitch as when standing), the feet their
planned sole poses (``T_world_foot = T_world_sole · T_foot_sole⁻¹``) and the arms and head
their standing angles; the legs come from the analytic leg IK
(:class:`passo.kinematics.LegIK`, batched over all ticks). What is left free is the pelvis
position, and it is chosen so that the **full model's** CoM — legs, arms and all — follows
the planned CoM, not the pelvis: a Newton fixed point

.. math:: p_{pelvis}^{k+1} = p_{pelvis}^{k} + J^{-1} (c^{plan} - c(q^k)),

with ``J = ∂c/∂p_pelvis`` (feet held) measured once by finite differences at the standing
pose; every iteration runs over all ticks at once (the analytic leg IK batched in numpy, the
CoM by pinocchio per tick). Four iterations bring the CoM error to a few micrometres.
"""

from __future__ import annotations

import weakref
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import pinocchio as pin

from passo.errors import StepUnreachable
from passo.kinematics import LegIK
from passo.robot.standing import clear_arms
from passo.trajectory import JointTrajectory
from passo.walking.centroidal_plan import CentroidalPlan
from passo.walking.params import WalkingParams
from passo.walking.pelvis_trade import ROLL_MAX
from passo.walking.timeline import SIDES

ARM_CLEARANCE = 0.04
"""How far the arms are kept from the legs in the walk's nominal pose [m] (the standing pose's
arms, rolled outward by :func:`passo.robot.standing.clear_arms` where closer: the walk's lower
hips bring the thighs nearer to hanging hands)."""

_NOMINAL: dict[int, tuple[Any, np.ndarray]] = {}  # id(robot) → (weak reference, q): robots are unhashable

ROLL_TOL = 1e-5
"""[rad]: how close to flat a sole in contact must come when its leg cannot hold the foot's roll
(``analytic5_yaw`` legs, :mod:`passo.walking.pelvis_trade`): a 0.1 m half sole's edge 1 µm up."""

SWING_TILT_MAX = 0.5
"""How far a swinging sole may tilt from its planned (flat) orientation [rad], see
:meth:`WholeBodyIK._clamp_swing`; its corners must stay above the ground besides."""


def _rz(yaw: np.ndarray) -> np.ndarray:
    """``(N, 3, 3)`` rotations about z."""
    c, s = np.cos(yaw), np.sin(yaw)
    R = np.zeros((len(yaw), 3, 3))
    R[:, 0, 0], R[:, 0, 1], R[:, 1, 0], R[:, 1, 1], R[:, 2, 2] = c, -s, s, c, 1.0
    return R


def _rx(roll: np.ndarray) -> np.ndarray:
    """``(N, 3, 3)`` rotations about x."""
    c, s = np.cos(roll), np.sin(roll)
    R = np.zeros((len(roll), 3, 3))
    R[:, 0, 0], R[:, 1, 1], R[:, 1, 2], R[:, 2, 1], R[:, 2, 2] = 1.0, c, -s, s, c
    return R


def _yaw_then(yaw: np.ndarray, q_const: np.ndarray) -> np.ndarray:
    """``(N, 4)`` quaternions ``x, y, z, w`` of ``R_z(yaw) · R(q_const)`` (Hamilton product)."""
    h = 0.5 * np.asarray(yaw, dtype=float)
    sz, w1 = np.sin(h), np.cos(h)
    x2, y2, z2, w2 = q_const
    # (0, 0, sz, w1) ⊗ (x2, y2, z2, w2)
    return np.column_stack([w1 * x2 - sz * y2, w1 * y2 + sz * x2, w1 * z2 + sz * w2, w1 * w2 - sz * z2])


def _rigid_inverse(T: np.ndarray) -> np.ndarray:
    """Inverse of ``(N, 4, 4)`` rigid transforms: ``[Rᵀ, −Rᵀ p]``."""
    out = np.zeros_like(T)
    Rt = np.transpose(T[:, :3, :3], (0, 2, 1))
    out[:, :3, :3] = Rt
    out[:, :3, 3] = -np.einsum("nij,nj->ni", Rt, T[:, :3, 3])
    out[:, 3, 3] = 1.0
    return out


@dataclass
class WholeBodyResult:
    """The joint trajectory and how well it follows the plan.

    Attributes:
        trajectory: the :class:`~passo.trajectory.JointTrajectory` (``trajectory.csv``).
        q: ``(N, nq)`` pinocchio configurations.
        com: ``(N, 3)`` the full model's CoM [m].
        com_error: ``(N,)`` distance to the planned CoM [m].
        foot_error: ``{side: (N,)}`` foot position error [m] (the leg IK's own residual).
        ik_ok: ``(N,)`` both legs solved within their limits.
        iterations: fixed-point iterations run.
    """

    trajectory: JointTrajectory
    q: np.ndarray
    com: np.ndarray
    com_error: np.ndarray
    foot_error: dict[str, np.ndarray]
    ik_ok: np.ndarray
    iterations: int
    meta: dict[str, Any] = field(default_factory=dict)


class WholeBodyIK:
    """Joint trajectories of a robot following centroidal plans.

    Args:
        robot: a passo :class:`~passo.robot.Robot` (free-flyer model, ``humanoid`` spec).
        params: walking parameters (``com_iterations``, ``com_drop``).
    """

    def __init__(self, robot: Any, params: WalkingParams | None = None) -> None:
        self.robot = robot
        self.params = params or WalkingParams()
        self.model = robot.model
        self.spec = robot.humanoid
        self.legs = {s: LegIK.for_leg(robot, s) for s in SIDES}
        self.leg_q_index = {s: np.array([robot.joint_q_index(j) for j in self.legs[s].joints]) for s in SIDES}
        self.T_sole_foot = {s: self.spec.legs[s].T_foot_sole.inverse().homogeneous for s in SIDES}
        self.q_nominal = self.nominal_configuration(robot)
        self._data = self.model.createData()
        data = self.model.createData()
        pin.framesForwardKinematics(self.model, data, self.q_nominal)
        T_w_base = pin.XYZQUATToSE3(self.q_nominal[:7])
        T_w_pelvis = data.oMf[self.model.getFrameId(self.spec.pelvis)]
        self.T_pelvis_base = (T_w_pelvis.inverse() * T_w_base).homogeneous
        self.R_pelvis0 = T_w_pelvis.rotation.copy()  # standing orientation (yaw 0)
        self.q_base0 = pin.Quaternion(self.R_pelvis0 @ self.T_pelvis_base[:3, :3]).coeffs().copy()
        self.com_standing = self.com_of(self.q_nominal[None])[0]
        self.pelvis_minus_com = T_w_pelvis.translation - self.com_standing
        self.sole_z = min(float((data.oMf[self.model.getFrameId(self.spec.legs[s].foot_frame)]
                                 * self.spec.legs[s].T_foot_sole).translation[2]) for s in SIDES)
        self._J_inv: np.ndarray | None = None
        self._last_pelvis_roll: np.ndarray | None = None

    @staticmethod
    def nominal_configuration(robot: Any) -> np.ndarray:
        """The standing configuration with the arms :data:`ARM_CLEARANCE` clear of the legs
        (computed once per robot)."""
        key = id(robot)
        hit = _NOMINAL.get(key)
        if hit is not None and hit[0]() is robot:
            return hit[1].copy()
        spec = robot.humanoid
        q = clear_arms(robot.model, robot.collision_model, np.asarray(robot.q_standing, dtype=float),
                       spec.arms, {s: spec.legs[s].joints for s in SIDES}, margin=ARM_CLEARANCE)
        try:
            _NOMINAL[key] = (weakref.ref(robot), q)
        except TypeError:  # not weak-referenceable: not cached
            pass
        return q.copy()

    # --- pieces --------------------------------------------------------------------------

    def default_com_height(self) -> float:
        """Standing CoM height above the soles, lowered by ``com_drop`` × leg length [m]."""
        return float(self.com_standing[2] - self.sole_z - self.params.com_drop * self.spec.leg_length)

    def com_of(self, Q: np.ndarray) -> np.ndarray:
        """``(N, 3)`` CoM of configurations ``(N, nq)`` (pinocchio's ``centerOfMass`` per tick:
        a few µs each in C++, faster here than numpy-batched forward kinematics)."""
        model, data = self.model, self._data
        return np.array([pin.centerOfMass(model, data, q, False) for q in Q])

    def configurations(self, p_pelvis: np.ndarray, yaw: np.ndarray, T_world_foot: dict[str, np.ndarray],
                       roll: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray, dict[str, np.ndarray]]:
        """``q (N, nq)``, ``ok (N,)`` and foot errors for pelvis positions and yaws and foot targets.

        The pelvis orientation is ``R_z(yaw) · R_x(roll) · R_pelvis0`` (its standing roll and
        pitch, rolled about the heading by ``roll``, default 0). A leg that cannot hold its
        foot's roll (``analytic5_yaw``) counts as solved only where that roll comes out 0
        (:data:`ROLL_TOL`); ``self._last_roll`` keeps the roll it misses per tick.
        """
        n = len(p_pelvis)
        T_wp = self.pelvis_poses(p_pelvis, yaw, roll)
        T_pw = _rigid_inverse(T_wp)
        q = np.tile(self.q_nominal, (n, 1))
        q[:, :3] = T_wp[:, :3, 3] + np.einsum("nij,j->ni", T_wp[:, :3, :3], self.T_pelvis_base[:3, 3])
        if roll is None or not np.any(roll):
            q[:, 3:7] = _yaw_then(yaw, self.q_base0)
        else:
            from scipy.spatial.transform import Rotation

            q[:, 3:7] = Rotation.from_matrix(T_wp[:, :3, :3] @ self.T_pelvis_base[:3, :3]).as_quat()  # x, y, z, w
        ok = np.ones(n, dtype=bool)
        err: dict[str, np.ndarray] = {}
        self._last_ok, self._last_rot, self._last_roll = {}, {}, {}
        for s in SIDES:
            target = T_pw @ T_world_foot[s]
            sol = self.legs[s].solve_detailed(target)
            iq = self.leg_q_index[s]
            q_leg = np.clip(sol.q, self.model.lowerPositionLimit[iq], self.model.upperPositionLimit[iq])
            q[:, iq] = q_leg
            pos, rot = sol.position_error.copy(), np.zeros(n)
            sol_ok = sol.ok
            if sol.roll is not None:  # a leg without ankle roll: its sole is flat only when the roll is 0
                self._last_roll[s] = np.where(sol.ok, sol.roll, 0.0)
                sol_ok = sol.ok & (np.abs(sol.roll) < ROLL_TOL)
            bad = np.flatnonzero(~sol_ok)
            if len(bad):  # what the best attempt, inside the limits, really reaches
                T = self.legs[s].fk(q_leg[bad])
                pos[bad] = np.linalg.norm(T[:, :3, 3] - target[bad, :3, 3], axis=1)
                rel = np.einsum("nji,njk->nik", T[:, :3, :3], target[bad, :3, :3])
                rot[bad] = np.arccos(np.clip((np.trace(rel, axis1=1, axis2=2) - 1.0) / 2.0, -1.0, 1.0))
            ok &= sol_ok
            err[s] = pos
            self._last_ok[s], self._last_rot[s] = sol_ok, rot
        return q, ok, err

    def pelvis_poses(self, p_pelvis: np.ndarray, yaw: np.ndarray, roll: np.ndarray | None = None) -> np.ndarray:
        """``(N, 4, 4)`` pelvis poses ``R_z(yaw) R_x(roll) R_pelvis0`` at ``p_pelvis``."""
        n = len(p_pelvis)
        T_wp = np.zeros((n, 4, 4))
        R = _rz(yaw)
        if roll is not None and np.any(roll):
            R = R @ _rx(roll)
        T_wp[:, :3, :3] = R @ self.R_pelvis0
        T_wp[:, :3, 3] = p_pelvis
        T_wp[:, 3, 3] = 1.0
        return T_wp

    def _com_jacobian_inv(self, T_world_foot0: dict[str, np.ndarray]) -> np.ndarray:
        """``J⁻¹``, ``J = ∂c/∂p_pelvis`` with the feet held, at the standing pose (finite differences)."""
        if self._J_inv is None:
            p0 = (self.com_standing + self.pelvis_minus_com)[None]
            h = 1e-3
            P = np.vstack([p0, p0 + h * np.eye(3)])
            feet = {s: np.repeat(T_world_foot0[s][:1], 4, axis=0) for s in SIDES}
            q, _, _ = self.configurations(P, np.zeros(4), feet)
            c = self.com_of(q)
            J = (c[1:] - c[0]).T / h
            self._J_inv = np.linalg.inv(J)
        return self._J_inv

    def foot_targets(self, plan: CentroidalPlan) -> dict[str, np.ndarray]:
        """``{side: (N, 4, 4)}`` foot-frame targets from the planned sole poses."""
        out = {}
        for s in SIDES:
            f = plan.feet[s]
            T = np.zeros((len(f), 4, 4))
            T[:, :3, :3] = _rz(f[:, 3])
            T[:, :3, 3] = f[:, :3]
            T[:, 3, 3] = 1.0
            out[s] = T @ self.T_sole_foot[s]
        return out

    # --- the whole thing ----------------------------------------------------------------

    def solve(self, plan: CentroidalPlan) -> WholeBodyResult:
        """The joint trajectory that realizes ``plan``.

        Raises:
            WalkingError: a step the legs cannot reach (named: index, side, pose, time).
        """
        feet = self.foot_targets(plan)
        yaw = plan.pelvis_yaw
        offset = np.einsum("nij,j->ni", _rz(plan.pelvis_yaw), self.pelvis_minus_com)
        p = plan.com + offset
        # J at the standing pose, with the standing feet.
        stand_feet = {s: self._standing_foot(s) for s in SIDES}
        J_inv = self._com_jacobian_inv(stand_feet)
        iterations = int(self.params.com_iterations)
        for _ in range(iterations):
            q, ok, err = self.configurations(p, yaw, feet)
            c = self.com_of(q)
            p = p + (plan.com - c) @ J_inv.T
        roll = None
        if self.trades_pelvis():
            from passo.walking.pelvis_trade import trade_pelvis

            p, yaw, roll = trade_pelvis(self, plan, feet, p, yaw.copy(), J_inv)
        q, ok, err = self.configurations(p, yaw, feet, roll)
        c = self.com_of(q)
        self._last_p, self._last_yaw, self._last_pelvis_roll = p, yaw, roll
        if not np.all(ok):
            ok = self._clamp_swing(plan, q, ok, err, p, yaw)
        if not np.all(ok):
            ok = self._bridge(plan, q, err, p, yaw, feet)
            if not np.all(ok):
                self._raise_unreachable(plan, ok, q, feet)
        joints = q[:, [self.robot.joint_q_index(j) for j in self.robot.joint_names]]
        traj = JointTrajectory(time=plan.time, base=q[:, :7], joint_names=list(self.robot.joint_names),
                               positions=joints)
        return WholeBodyResult(traj, q, c, np.linalg.norm(c - plan.com, axis=1), err, ok, iterations)

    def trades_pelvis(self) -> bool:
        """Whether a leg cannot hold its foot's roll, so that the pelvis rolls and yaws for it."""
        return any(self.legs[s].kind == "analytic5_yaw" for s in SIDES)

    def _standing_foot(self, side: str) -> np.ndarray:
        data = self.model.createData()
        pin.framesForwardKinematics(self.model, data, self.q_nominal)
        return data.oMf[self.model.getFrameId(self.spec.legs[side].foot_frame)].homogeneous[None]

    def _clamp_swing(self, plan: CentroidalPlan, q: np.ndarray, ok: np.ndarray, err: dict[str, np.ndarray],
                     p: np.ndarray, yaw: np.ndarray) -> np.ndarray:
        """Accept a swinging leg's joints clamped into their limits where the sole then only tilts.

        In the air the sole's orientation does not matter, only where the foot is and that it
        stays off the ground: a tick of a foot that is not in contact whose exact IK passes a
        joint limit keeps :meth:`configurations`' clamped angles when the foot stays within
        ``swing_tolerance`` of its path, the sole tilts by at most :data:`SWING_TILT_MAX` and
        no sole corner dips below the ground it lifted off from or lands on (the higher of
        the two). Feet in contact — lift-off and touch-down ticks included — stay exact.
        Returns the ticks now fine; ``self._last_ok`` is updated so that :meth:`_bridge` only
        bridges what is still wrong.
        """
        from passo.walking.timeline import LEFT, RIGHT

        tol = self.params.swing_tolerance
        n = len(plan)
        idx = np.arange(n)
        T_wp = self.pelvis_poses(p, yaw, self._last_pelvis_roll)
        ok_sides = {}
        for s, bit in zip(SIDES, (LEFT, RIGHT), strict=True):
            good = self._last_ok[s].copy()
            contact = (plan.support & bit).astype(bool)
            cand = np.flatnonzero(~good & ~contact)
            if len(cand) and contact.any():
                z = plan.feet[s][:, 2]
                c_idx = np.flatnonzero(contact)
                prev = c_idx[np.clip(np.searchsorted(c_idx, idx, side="right") - 1, 0, len(c_idx) - 1)]
                nxt = c_idx[np.clip(np.searchsorted(c_idx, idx, side="left"), 0, len(c_idx) - 1)]
                ground = np.maximum(z[prev], z[nxt])[cand]
                far = cand[err[s][cand] > 1e-6]
                if len(far):  # several joints clamped: move the foot back onto its path
                    self._refine_swing(s, q, far, T_wp, plan)
                    cand_err = self._swing_errors(s, q, far, T_wp, plan)
                    err[s][far], self._last_rot[s][far] = cand_err
                T_sole = T_wp[cand] @ self.legs[s].fk(q[cand][:, self.leg_q_index[s]]) @ np.linalg.inv(
                    self.T_sole_foot[s])
                corners = np.asarray(self.spec.legs[s].sole, dtype=float)
                cz = (T_sole[:, 2, 3][:, None] + T_sole[:, 2, 0][:, None] * corners[None, :, 0]
                      + T_sole[:, 2, 1][:, None] * corners[None, :, 1])
                fine = ((err[s][cand] <= tol) & (self._last_rot[s][cand] <= SWING_TILT_MAX)
                        & (cz.min(axis=1) >= ground - 1e-4))
                good[cand[fine]] = True
                self._last_ok[s] = good
            ok_sides[s] = good
        return ok_sides[SIDES[0]] & ok_sides[SIDES[1]]

    def _swing_target(self, s: str, idx: np.ndarray, T_wp: np.ndarray, plan: CentroidalPlan) -> np.ndarray:
        f = plan.feet[s][idx]
        T = np.zeros((len(idx), 4, 4))
        T[:, :3, :3] = _rz(f[:, 3])
        T[:, :3, 3] = f[:, :3]
        T[:, 3, 3] = 1.0
        return _rigid_inverse(T_wp[idx]) @ T @ self.T_sole_foot[s]

    def _swing_errors(self, s: str, q: np.ndarray, idx: np.ndarray, T_wp: np.ndarray,
                      plan: CentroidalPlan) -> tuple[np.ndarray, np.ndarray]:
        """Foot position [m] and orientation [rad] errors of ``q``'s leg ``s`` at ticks ``idx``."""
        T = self.legs[s].fk(q[idx][:, self.leg_q_index[s]])
        target = self._swing_target(s, idx, T_wp, plan)
        pos = np.linalg.norm(T[:, :3, 3] - target[:, :3, 3], axis=1)
        rel = np.einsum("nji,njk->nik", T[:, :3, :3], target[:, :3, :3])
        rot = np.arccos(np.clip((np.trace(rel, axis1=1, axis2=2) - 1.0) / 2.0, -1.0, 1.0))
        return pos, rot

    def _refine_swing(self, s: str, q: np.ndarray, idx: np.ndarray, T_wp: np.ndarray, plan: CentroidalPlan,
                      iterations: int = 100, w_rot: float = 0.002) -> None:
        """Projected Levenberg–Marquardt on the foot's position, its orientation weighted by ``w_rot``.

        ``Δq = (JᵀWJ + λI)⁻¹ JᵀW e`` then clamped into the limits (compiled,
        :meth:`passo.kinematics.LegIK.refine`, the leg's analytic Jacobian): the position comes
        first, the sole tilts where the limits leave no other way. ``q`` is updated in place.
        """
        iq = self.leg_q_index[s]
        target = self._swing_target(s, idx, T_wp, plan)
        # residual rows weighted by w_rot: the normal equations see w_rot²
        q[np.ix_(idx, iq)] = self.legs[s].refine(q[idx][:, iq], target, rotation_weight=w_rot**2,
                                                 iterations=iterations)

    def _bridge(self, plan: CentroidalPlan, q: np.ndarray, err: dict[str, np.ndarray], p: np.ndarray,
                yaw: np.ndarray, feet: dict[str, np.ndarray]) -> np.ndarray:
        """Bridge brief stretches where a swinging foot's exact IK fails; the ticks now fine.

        Inside such a stretch the leg's angles are interpolated between the last and the next
        exact solution (inside the limits, continuous); the stretch is accepted when the foot
        stays within ``swing_tolerance`` of its path (×10 in rad) — e.g. a foot far behind
        lifting off, where the ankle's limit wins for a few ticks. A foot in contact is never
        bridged. ``q`` and ``err`` are updated in place.
        """
        from passo.walking.timeline import LEFT, RIGHT

        ok = np.ones(len(plan), dtype=bool)
        tol = self.params.swing_tolerance
        T_pw = _rigid_inverse(self.pelvis_poses(p, yaw, self._last_pelvis_roll))
        for s, bit in zip(SIDES, (LEFT, RIGHT), strict=True):
            good = self._last_ok[s]
            if good.all():
                continue
            iq = self.leg_q_index[s]
            bad = ~good
            edges = np.flatnonzero(np.diff(np.r_[0, bad.astype(np.int8), 0]))
            for a, b in zip(edges[::2], edges[1::2], strict=True):  # bad run [a, b)
                if a == 0 or b == len(plan) or np.any(plan.support[a:b] & bit):
                    ok[a:b] = False
                    continue
                u = (np.arange(a, b) - (a - 1)) / (b - (a - 1))
                q[a:b, iq] = q[a - 1, iq] + u[:, None] * (q[b, iq] - q[a - 1, iq])
                T = self.legs[s].fk(q[a:b, iq])
                target = T_pw[a:b] @ feet[s][a:b]
                pos = np.linalg.norm(T[:, :3, 3] - target[:, :3, 3], axis=1)
                rel = np.einsum("nji,njk->nik", T[:, :3, :3], target[:, :3, :3])
                rot = np.arccos(np.clip((np.trace(rel, axis1=1, axis2=2) - 1.0) / 2.0, -1.0, 1.0))
                err[s][a:b] = pos
                ok[a:b] &= (pos <= tol) & (rot <= 10.0 * tol)
        return ok

    def height_preference(self, plan: CentroidalPlan, tick: int, side: str, dz: float = 0.01) -> float:
        """Whether leg ``side`` at ``tick`` of the last :meth:`solve` gets closer to its target
        with the pelvis higher (+1) or lower (−1).

        The leg is solved with the pelvis ``dz`` above and below where the last solve put it,
        its angles clamped into their limits, and the clamped foot's position error plus
        its rotation error (× the sole's half length) compared: a stretched leg reaches with
        the pelvis lower, a leg bent against an ankle or knee limit with the pelvis higher.
        """
        p0 = getattr(self, "_last_p", None)
        if p0 is None or not 0 <= tick < len(p0):
            return -1.0
        feet = self.foot_targets(plan)
        P = p0[tick] + np.array([[0.0, 0.0, dz], [0.0, 0.0, -dz]])
        yaw = np.repeat(plan.pelvis_yaw[tick], 2)
        _, _, err = self.configurations(P, yaw, {s: np.repeat(feet[s][tick:tick + 1], 2, axis=0) for s in SIDES})
        half = 0.5 * float(self.spec.legs[side].sole_size[0])
        cost = err[side] + half * self._last_rot[side]
        return 1.0 if cost[0] < cost[1] else -1.0

    def _raise_unreachable(self, plan: CentroidalPlan, ok: np.ndarray, q: np.ndarray,
                           feet: dict[str, np.ndarray]) -> None:
        i = int(np.flatnonzero(~ok)[0])
        step = int(plan.step[i])
        bad_sides = [s for s in SIDES if not self._last_ok[s][i]] or list(SIDES)
        where = "the start stance" if step < 0 else f"step {step}"
        if step >= 0:
            side = plan.sides[step]
            x, y, z, yaw = plan.footsteps[step]
            where += f" ({side} foot to x={x:.3f}, y={y:.3f}, z={z:.3f}, yaw={yaw:.3f})"
        rolls = {s: float(abs(self._last_roll[s][i])) for s in bad_sides if s in self._last_roll}
        if rolls and all(r >= ROLL_TOL for r in rolls.values()):
            d = plan.feet["left"][i, :2] - plan.feet["right"][i, :2]
            heading = 0.5 * (plan.feet["left"][i, 3] + plan.feet["right"][i, 3])
            sep = float(abs(-np.sin(heading) * d[0] + np.cos(heading) * d[1]))
            raise StepUnreachable(
                f"{where} cannot be held flat by the {' and '.join(rolls)} leg at t={plan.time[i]:.3f} s: "
                f"the leg has no ankle roll, so its sole stays flat only while its hip stays in the plane "
                f"above the sole, and with the soles {sep:.3f} m apart sideways the pelvis cannot roll or turn "
                f"(within ±{ROLL_MAX:.2f} rad) to bring the CoM where the plan has it (the sole would roll "
                f"{max(rolls.values()):.2g} rad); a lower CoM cannot help: plan the soles closer together "
                "than the hips (the robot's step limits do, except at the start and goal stances) or "
                "give the legs an ankle roll",
                step=step, sides=list(rolls), time=float(plan.time[i]), cause="foot_roll",
            )
        raise StepUnreachable(
            f"{where} cannot be reached by the {' and '.join(bad_sides)} leg at t={plan.time[i]:.3f} s "
            f"(inverse kinematics out of reach or out of joint limits); shorten the step, lower "
            f"walking.com_height (now {plan.com_height:.3f} m) or plan footsteps within the robot's step limits",
            step=step, sides=bad_sides, time=float(plan.time[i]),
        )
