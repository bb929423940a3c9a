"""What the simulated robot feels: contact forces, centre of pressure, tilt, centre of mass.

The centre of pressure of the robot's contacts with the world is

    p_cop = sum_i f_z,i p_i / sum_i f_z,i,

over the contact points ``p_i`` with vertical force ``f_z,i`` (the constraint forces
``efc_force`` of each contact, in the contact frame, rotated into the world — what
``mj_contactForce`` returns, read for all contacts at once). On flat ground it is the measured ZMP (Vukobratović
& Borovac, "Zero-moment point — thirty five years of its life", 2004). The tilt is the angle
between the base's planned up direction and the world's z axis after the simulated rotation.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from passo.simulation.model import SIDES, SimModel


@dataclass
class ContactState:
    """The robot's contacts with the world at one instant.

    Attributes:
        cop: ``(2,)`` centre of pressure [m], NaN without contact.
        fz: total vertical contact force [N].
        foot_fz: ``(2,)`` vertical force on the left and right foot [N].
        foot_cop: ``(2, 2)`` centre of pressure under each foot [m] (NaN when unloaded).
        obstacle_bodies: robot bodies touching world geoms other than the floor.
    """

    cop: np.ndarray
    fz: float
    foot_fz: np.ndarray
    foot_cop: np.ndarray
    obstacle_bodies: tuple[int, ...] = ()


class ContactSensor:
    """Reads the robot-world contacts of a :class:`SimModel`'s data."""

    def __init__(self, sim: SimModel) -> None:
        m = sim.model
        self.sim = sim
        self._robot_geom = sim.robot_bodies[m.geom_bodyid]
        self._foot_of_body = np.full(m.nbody, -1, dtype=int)
        for k, side in enumerate(SIDES):
            foot = sim.foot_bodies[side]
            for b in range(m.nbody):
                a = b
                while a > 0 and a != foot:
                    a = m.body_parentid[a]
                if a == foot:
                    self._foot_of_body[b] = k
        self._geom_body = m.geom_bodyid.copy()
        self._floor = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, "passo_floor")
        self._elliptic = m.opt.cone == mujoco.mjtCone.mjCONE_ELLIPTIC
        self._f6 = np.zeros(6)

    def read(self, d: mujoco.MjData) -> ContactState:
        """The contact state of ``d`` (after a step or ``mj_forward``), vectorized over contacts."""
        n = d.ncon
        con = d.contact
        if n:
            geom = con.geom
            adr = con.efc_address
            rg = self._robot_geom[geom]
            idx = np.flatnonzero((rg[:, 0] != rg[:, 1]) & (adr >= 0))
        if n == 0 or len(idx) == 0:
            return ContactState(cop=np.full(2, np.nan), fz=0.0, foot_fz=np.zeros(2),
                                foot_cop=np.full((2, 2), np.nan))
        a = adr[idx]
        frame = con.frame[idx]
        ef = d.efc_force
        if self._elliptic and np.all(con.dim[idx] >= 3):
            fz = np.abs(ef[a] * frame[:, 2] + ef[a + 1] * frame[:, 5] + ef[a + 2] * frame[:, 8])
        else:
            fz = np.array([self._normal_force(d, int(i)) for i in idx]) * np.abs(frame[:, 2])
        p = con.pos[idx, :2]
        g = geom[idx]
        robot_first = rg[idx, 0]
        body = self._geom_body[np.where(robot_first, g[:, 0], g[:, 1])]
        other = np.where(robot_first, g[:, 1], g[:, 0])
        bumped = tuple(int(b) for b in np.unique(body[other != self._floor]))
        foot = self._foot_of_body[body] + 1
        w = np.bincount(foot, weights=fz, minlength=3)
        mx = np.bincount(foot, weights=fz * p[:, 0], minlength=3)
        my = np.bincount(foot, weights=fz * p[:, 1], minlength=3)
        total = w.sum()
        cop = np.array([mx.sum(), my.sum()]) / total if total > 1e-9 else np.full(2, np.nan)
        with np.errstate(invalid="ignore", divide="ignore"):
            foot_cop = np.where(w[1:, None] > 1e-9, np.column_stack([mx[1:], my[1:]]) / w[1:, None], np.nan)
        return ContactState(cop=cop, fz=float(total), foot_fz=w[1:].copy(), foot_cop=foot_cop,
                            obstacle_bodies=bumped)

    def _normal_force(self, d: mujoco.MjData, i: int) -> float:
        mujoco.mj_contactForce(self.sim.model, d, i, self._f6)
        return float(self._f6[0])


def quat_to_mat(quat_wxyz: np.ndarray) -> np.ndarray:
    """Rotation matrix of a MuJoCo ``w, x, y, z`` quaternion."""
    R = np.zeros(9)
    mujoco.mju_quat2Mat(R, np.asarray(quat_wxyz, dtype=float))
    return R.reshape(3, 3)


def tilt_angle(R_sim: np.ndarray, R_plan: np.ndarray) -> float:
    """Angle [rad] between world z and the planned-up axis of the base after ``R_sim``."""
    up_local = R_plan.T[:, 2]
    up = R_sim @ up_local
    return float(np.arccos(np.clip(up[2], -1.0, 1.0)))


def yaw_of(R: np.ndarray) -> float:
    """Yaw [rad] of a rotation (z-y-x Euler)."""
    return float(np.arctan2(R[1, 0], R[0, 0]))
