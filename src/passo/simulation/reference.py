"""What the servos are asked to do at each tick: positions, rates and feed-forward torques.

The planned trajectory gives ``q(t)`` of the whole body (base pose and joints). MuJoCo's
``mj_differentiatePos`` turns consecutive ticks into ``v`` (free-joint rates included) and a
central difference gives ``a``. Feed-forward torques come from inverse dynamics of the plan:

    M(q) a + h(q, v) = [0; tau] + J_c(q)^T w

with contacts off, ``mj_inverse`` gives the left side ``f``; the base rows
``J_c,base^T w = f_base`` fix the contact wrenches ``w`` of the support feet (weighted least
squares, each foot weighted by how close the planned ZMP is to it, so the load follows the ZMP
as in Kajita et al., "Introduction to Humanoid Robotics", 2014, sec. 4.6), and the joint rows
give ``tau = f_joints - J_c,joints^T w``.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from passo.simulation.model import SIDES, SimModel
from passo.trajectory import JointTrajectory


@dataclass
class Reference:
    """The planned motion in MuJoCo's coordinates, one row per trajectory tick.

    Attributes:
        time: ``(N,)`` trajectory times [s].
        qpos: ``(N, nq)`` MuJoCo positions (base quaternion ``w, x, y, z``).
        qvel: ``(N, nv)`` rates.
        tau_ff: ``(N, n)`` feed-forward joint torques [N m] (zeros unless asked for).
        ctrl: ``(N, n)`` servo set-points ``q_ref + (kd qd_ref + tau_ff) / kp``.
        sole: ``(N, 2, 3)`` planned sole-centre positions, left and right [m].
        com: ``(N, 3)`` planned centre of mass [m].
        support: ``(N, 2) bool``, which feet carry weight (left, right).
    """

    time: np.ndarray
    qpos: np.ndarray
    qvel: np.ndarray
    tau_ff: np.ndarray
    ctrl: np.ndarray
    sole: np.ndarray
    com: np.ndarray
    support: np.ndarray

    def index(self, t: float) -> tuple[int, float]:
        """The tick ``i`` and fraction ``a`` with ``time[i] <= t <= time[i+1]`` (clamped)."""
        n = len(self.time)
        if n == 1 or t <= self.time[0]:
            return 0, 0.0
        if t >= self.time[-1]:
            return n - 1, 0.0
        i = int(np.searchsorted(self.time, t, side="right")) - 1
        return i, float((t - self.time[i]) / (self.time[i + 1] - self.time[i]))


def support_from_phases(time: np.ndarray, phases: list[dict] | None, sole_speed: np.ndarray) -> np.ndarray:
    """``(N, 2)`` support flags from the plan's phases, else from still planned soles (< 2 cm/s)."""
    if phases:
        support = np.zeros((len(time), 2), dtype=bool)
        for ph in phases:
            inside = (time >= float(ph["t0"]) - 1e-9) & (time <= float(ph["t1"]) + 1e-9)
            for k, side in enumerate(SIDES):
                if side in ph.get("support", []):
                    support[inside, k] = True
        none = ~support.any(axis=1)
        support[none] = True
        return support
    support = sole_speed < 0.02
    none = ~support.any(axis=1)
    support[none] = True
    return support


def foot_weights(point_xy: np.ndarray, sole_xy: np.ndarray, support: np.ndarray) -> np.ndarray:
    """``(N, 2)`` load shares of the feet: the ZMP's position between the two sole centres."""
    d = np.linalg.norm(sole_xy - point_xy[:, None, :], axis=2)  # (N, 2)
    w = np.where(support, d[:, ::-1], 0.0)
    s = w.sum(axis=1, keepdims=True)
    w = np.where(s > 1e-9, w / np.where(s > 1e-9, s, 1.0), support / np.maximum(support.sum(1, keepdims=True), 1))
    return np.clip(w, 0.02, 1.0) * support


def build_reference(sim: SimModel, traj: JointTrajectory, *, feedforward: str = "torque",
                    zmp_xy: np.ndarray | None = None, phases: list[dict] | None = None) -> Reference:
    """The servo set-points of ``traj`` (columns checked against the robot's joints).

    Args:
        sim: the compiled model.
        traj: the planned trajectory (``check_joints`` raises ``TrajectoryError`` on mismatch).
        feedforward: ``"none"``, ``"velocity"`` or ``"torque"``.
        zmp_xy: ``(N, 2)`` planned ZMP at the trajectory's ticks, or ``None`` (CoM used).
        phases: the plan's support phases, or ``None`` (inferred from the soles).
    """
    m = sim.model
    joints = traj.reorder(sim.joint_names)
    n_tick = len(traj)
    qpos = np.stack([sim.qpos_from(traj.base[i], joints[i]) for i in range(n_tick)])
    qvel = np.zeros((n_tick, m.nv))
    for i in range(n_tick - 1):
        dt = traj.time[i + 1] - traj.time[i]
        mujoco.mj_differentiatePos(m, qvel[i], dt, qpos[i], qpos[i + 1])
    if n_tick > 1:
        qvel[1:-1] = 0.5 * (qvel[:-2] + qvel[1:-1])
        qvel[-1] = 0.0
    qacc = np.gradient(qvel, traj.time, axis=0) if n_tick > 2 else np.zeros_like(qvel)
    d = mujoco.MjData(m)
    sole = np.zeros((n_tick, 2, 3))
    com = np.zeros((n_tick, 3))
    for i in range(n_tick):
        d.qpos[:] = qpos[i]
        mujoco.mj_kinematics(m, d)
        mujoco.mj_comPos(m, d)
        for k, side in enumerate(SIDES):
            sole[i, k] = d.site_xpos[sim.sole_sites[side]]
        com[i] = d.subtree_com[sim.root_body]
    speed = np.linalg.norm(np.gradient(sole, traj.time, axis=0), axis=2) if n_tick > 1 else np.zeros((1, 2))
    support = support_from_phases(traj.time, phases, speed)
    tau_ff = np.zeros((n_tick, len(sim.joint_names)))
    if feedforward == "torque":
        tau_ff = _inverse_dynamics(sim, qpos, qvel, qacc, sole, support,
                                   zmp_xy if zmp_xy is not None else com[:, :2])
    qd_ref = qvel[:, sim.dof_adr] if feedforward != "none" else np.zeros_like(tau_ff)
    kp = np.maximum(sim.kp, 1e-9)
    ctrl = qpos[:, sim.qpos_adr] + (sim.kd * qd_ref + tau_ff) / kp
    return Reference(time=traj.time.copy(), qpos=qpos, qvel=qvel, tau_ff=tau_ff, ctrl=ctrl,
                     sole=sole, com=com, support=support)


def _inverse_dynamics(sim: SimModel, qpos: np.ndarray, qvel: np.ndarray, qacc: np.ndarray,
                      sole: np.ndarray, support: np.ndarray, point_xy: np.ndarray) -> np.ndarray:
    """Joint torques of the plan with the base wrench carried by the support feet."""
    m = sim.model
    saved = m.opt.disableflags
    m.opt.disableflags = saved | int(mujoco.mjtDisableBit.mjDSBL_CONSTRAINT)
    d = mujoco.MjData(m)
    weights = foot_weights(point_xy, sole[:, :, :2], support)
    jacp = np.zeros((3, m.nv))
    jacr = np.zeros((3, m.nv))
    tau = np.zeros((len(qpos), len(sim.joint_names)))
    try:
        for i in range(len(qpos)):
            d.qpos[:], d.qvel[:], d.qacc[:] = qpos[i], qvel[i], qacc[i]
            mujoco.mj_inverse(m, d)
            f = d.qfrc_inverse.copy()
            blocks = []
            for k, side in enumerate(SIDES):
                if weights[i, k] > 0:
                    mujoco.mj_jacSite(m, d, jacp, jacr, sim.sole_sites[side])
                    blocks.append(np.sqrt(weights[i, k]) * np.vstack([jacp, jacr]))
            Jc = np.vstack(blocks)  # (6k, nv), columns scaled by sqrt(weight)
            w, *_ = np.linalg.lstsq(Jc[:, :6].T, f[:6], rcond=None)
            tau[i] = (f - Jc.T @ w)[sim.dof_adr]
    finally:
        m.opt.disableflags = saved
    return np.clip(tau, -sim.effort, sim.effort)
