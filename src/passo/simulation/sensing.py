"""What the simulated robot feels: contact forces, centre of pressure, tilt, centre of mass.

The centre of pressure of the robot's contacts with the world is

    p_cop = sum_i f_z,i p_i / sum_i f_z,i,

over the contact points ``p_i`` with vertical force ``f_z,i`` (MuJoCo's ``mj_contactForce`` in
the contact frame, rotated into the world). On flat ground it is the measured ZMP (Vukobratović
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
    """

    cop: np.ndarray
    fz: float
    foot_fz: np.ndarray
    foot_cop: np.ndarray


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
        self._f6 = np.zeros(6)

    def read(self, d: mujoco.MjData) -> ContactState:
        """The contact state of ``d`` (after a step or ``mj_forward``)."""
        m = self.sim.model
        foot_fz = np.zeros(2)
        foot_m = np.zeros((2, 2))
        total_fz = 0.0
        total_m = np.zeros(2)
        for i in range(d.ncon):
            c = d.contact[i]
            g1, g2 = c.geom[0], c.geom[1]
            r1, r2 = self._robot_geom[g1], self._robot_geom[g2]
            if r1 == r2:
                continue
            mujoco.mj_contactForce(m, d, i, self._f6)
            frame = c.frame.reshape(3, 3)
            f_world = frame.T @ self._f6[:3]
            fz = abs(f_world[2])
            p = c.pos[:2]
            total_fz += fz
            total_m += fz * p
            k = self._foot_of_body[m.geom_bodyid[g1 if r1 else g2]]
            if k >= 0:
                foot_fz[k] += fz
                foot_m[k] += fz * p
        cop = total_m / total_fz if total_fz > 1e-9 else np.full(2, np.nan)
        with np.errstate(invalid="ignore", divide="ignore"):
            foot_cop = np.where(foot_fz[:, None] > 1e-9, foot_m / foot_fz[:, None], np.nan)
        return ContactState(cop=cop, fz=total_fz, foot_fz=foot_fz, foot_cop=foot_cop)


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
