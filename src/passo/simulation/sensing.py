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
        self._robot_geom_list = self._robot_geom.tolist()
        self._geom_body_list = self._geom_body.tolist()
        self._foot_of_body_list = self._foot_of_body.tolist()

    def read(self, d: mujoco.MjData) -> ContactState:
        """The contact state of ``d`` (after a step or ``mj_forward``).

        A loop over the few contacts in plain Python floats: at a handful of contacts, each
        numpy call on them costs more than the arithmetic (measured: ~10x faster than the
        same sums as array operations, and the same numbers — the sums run in the same order;
        ``tests/simulation/test_sensing_fast.py`` holds the array version as the oracle).
        """
        n = d.ncon
        if n == 0:
            return self._empty()
        con = d.contact
        geom = con.geom.tolist()
        adr = con.efc_address.tolist()
        rg = self._robot_geom_list
        sel = [c for c in range(n) if rg[geom[c][0]] != rg[geom[c][1]] and adr[c] >= 0]
        if not sel:
            return self._empty()
        frame = con.frame.tolist()
        pos = con.pos.tolist()
        elliptic = self._elliptic and min(con.dim[sel].tolist()) >= 3
        ef = d.efc_force.tolist() if elliptic else None
        gb, fb, floor = self._geom_body_list, self._foot_of_body_list, self._floor
        w, mx, my = [0.0, 0.0, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]
        bumped: set[int] = set()
        for c in sel:
            fr = frame[c]
            if ef is not None:
                a = adr[c]
                fz = abs(ef[a] * fr[2] + ef[a + 1] * fr[5] + ef[a + 2] * fr[8])
            else:
                fz = self._normal_force(d, c) * abs(fr[2])
            g0, g1 = geom[c]
            body, other = (gb[g0], g1) if rg[g0] else (gb[g1], g0)
            if other != floor:
                bumped.add(body)
            f = fb[body] + 1
            w[f] += fz
            mx[f] += fz * pos[c][0]
            my[f] += fz * pos[c][1]
        total = w[0] + w[1] + w[2]
        cop = (np.array([mx[0] + mx[1] + mx[2], my[0] + my[1] + my[2]]) / total if total > 1e-9
               else np.full(2, np.nan))
        foot_cop = np.full((2, 2), np.nan)
        for k in (1, 2):
            if w[k] > 1e-9:
                foot_cop[k - 1] = (mx[k] / w[k], my[k] / w[k])
        return ContactState(cop=cop, fz=float(total), foot_fz=np.array(w[1:]), foot_cop=foot_cop,
                            obstacle_bodies=tuple(sorted(bumped)))

    @staticmethod
    def _empty() -> ContactState:
        return ContactState(cop=np.full(2, np.nan), fz=0.0, foot_fz=np.zeros(2), foot_cop=np.full((2, 2), np.nan))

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
