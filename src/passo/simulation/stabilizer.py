"""Balance feedback at the ankles: move the measured centre of pressure to where it should be.

The planned ZMP ``p_ref`` is where the centre of pressure ``p`` should be if the robot followed
the plan; when its centre of mass ``c`` strays, the target moves so that the pressure pushes it
back. The ``"zmp"`` mode feeds back the CoM position (Sugihara, "Simple control of CoM-ZMP",
ICRA 2009), the ``"dcm"`` mode the divergent component of motion ``xi = c + c_dot / omega``,
``omega = sqrt(g / z_c)`` (Englsberger, Ott & Albu-Schäffer, "Three-dimensional bipedal
walking control based on divergent component of motion", IEEE T-RO 2015):

    p_des = p_ref + (1 + k / omega) (c - c_ref)        ("zmp")
    p_des = p_ref + (1 + k / omega) (xi - xi_ref)      ("dcm")

(tracking ``p_ref`` alone would fight the servos: tilting the feet to move the pressure also
tilts the body the other way, so the CoM term is what makes the loop converge).

Both modes then turn the ZMP error into a rotation of each loaded foot relative to the pelvis,
integrated with a leak back to the plan (ankle damping control, Kajita et al., "Biped walking
stabilization based on linear inverted pendulum tracking", IROS 2010):

    theta_dot = K [-(e_y), e_x] - theta / T,        e = p_des - p,

(toes down moves the pressure forward, outer edge down moves it sideways) and turns the foot with
the leg's two joints nearest the foot (the ankle), ``dq = J_ankle^+ [w_x, w_y]`` with the
angular Jacobian of the sole; ``whole_leg=True`` instead uses all joints of a 6-DoF leg,
``dq = J_leg^+ [0, 0, 0, w_x, w_y, 0]``, so the sole turns about its centre without moving (no
better on the built-in robots, measured). No joint names are assumed.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np

from passo.simulation.model import SIDES, SimModel
from passo.simulation.sensing import ContactState

G = 9.81


class AnkleStabilizer:
    """ZMP or DCM feedback through the support legs (see the module docstring)."""

    def __init__(self, sim: SimModel, mode: str, *, gain: float, dcm_gain: float,
                 max_rad: float, leak_time: float = 0.5, whole_leg: bool = False) -> None:
        self.sim = sim
        self.mode = mode
        self.gain = gain
        self.dcm_gain = dcm_gain
        self.max_rad = max_rad
        self.leak_time = leak_time
        self.whole_leg = whole_leg
        # the LIP's height is over the floor the robot walks on (a building's slab top)
        self.floor_z = float((getattr(sim, "world_info", None) or {}).get("floor_z", 0.0))
        self.theta = np.zeros((2, 2))  # per foot: rotation about world x, y [rad]
        self._jacp = np.zeros((3, sim.model.nv))
        self._jacr = np.zeros((3, sim.model.nv))
        self._col = {s: np.array([sim.dof_adr.tolist().index(a) for a in sim.leg_dofs[s]], dtype=int)
                     for s in SIDES}

    def target_zmp(self, zmp_ref: np.ndarray, com: np.ndarray, com_vel: np.ndarray,
                   com_ref: np.ndarray, com_vel_ref: np.ndarray) -> np.ndarray:
        """Where the centre of pressure should be now [m]."""
        omega = np.sqrt(G / max(float(com_ref[2]) - self.floor_z, 1e-3))
        k = 1.0 + self.dcm_gain / omega
        if self.mode == "zmp":
            return zmp_ref + k * (com[:2] - com_ref[:2])
        xi = com[:2] + com_vel[:2] / omega
        xi_ref = com_ref[:2] + com_vel_ref[:2] / omega
        return zmp_ref + k * (xi - xi_ref)

    def update(self, d: mujoco.MjData, contact: ContactState, p_des: np.ndarray, dt: float,
               weight: float) -> np.ndarray:
        """Joint set-point corrections ``(n,)`` [rad] after ``dt`` [s] of feedback."""
        fz = contact.foot_fz.tolist()
        cop = contact.cop.tolist()
        ex, ey = (p_des[0] - cop[0], p_des[1] - cop[1]) if math.isfinite(cop[0] + cop[1]) else (0.0, 0.0)
        rate = (self.gain * -ey, self.gain * ex)
        dq = np.zeros(len(self.sim.joint_names))
        lim, leak = self.max_rad, self.leak_time
        for k, side in enumerate(SIDES):
            drive = rate if fz[k] > 0.1 * weight else (0.0, 0.0)
            t0, t1 = self.theta[k].tolist()
            t0 = min(max(t0 + dt * (drive[0] - t0 / leak), -lim), lim)
            t1 = min(max(t1 + dt * (drive[1] - t1 / leak), -lim), lim)
            self.theta[k] = (t0, t1)
            if (t0 == 0.0 and t1 == 0.0) or len(self._col[side]) < 2:
                continue
            mujoco.mj_jacSite(self.sim.model, d, self._jacp, self._jacr, self.sim.sole_sites[side])
            dofs = self.sim.leg_dofs[side]
            cols = self._col[side]
            if len(dofs) >= 6 and self.whole_leg:
                # the whole leg turns the sole about its centre, which stays put
                J = np.vstack([self._jacp[:, dofs], self._jacr[:, dofs]])
                twist = np.array([0.0, 0.0, 0.0, t0, t1, 0.0])
                dq[cols] += np.linalg.solve(J.T @ J + 1e-8 * np.eye(J.shape[1]), J.T @ twist)
            else:
                # fewer joints cannot hold the sole still while turning it: the two joints
                # nearest the foot (the ankle) take the roll and pitch alone
                x0, x1 = _ankle_solve(self._jacr, int(dofs[-2]), int(dofs[-1]), t0, t1)
                dq[cols[-2]] += x0
                dq[cols[-1]] += x1
        return dq


def _ankle_solve(jacr: np.ndarray, a: int, b: int, t0: float, t1: float) -> tuple[float, float]:
    """``(J^T J + 1e-8 I)^-1 J^T theta`` for the 2 × 2 ``J = jacr[:2, [a, b]]``, in closed form.

    The same regularised least squares as ``np.linalg.solve`` (equal to rounding), without its
    per-call overhead: with the contact sums in plain floats, this took the DCM stabilizer's
    update from ~2 ms to ~0.5 ms per call on the loaded 2-core machine (robovie-x demo walk).
    """
    r = jacr[:2, [a, b]].tolist()
    j00, j01, j10, j11 = r[0][0], r[0][1], r[1][0], r[1][1]
    m00 = j00 * j00 + j10 * j10 + 1e-8
    m01 = j00 * j01 + j10 * j11
    m11 = j01 * j01 + j11 * j11 + 1e-8
    r0 = j00 * t0 + j10 * t1
    r1 = j01 * t0 + j11 * t1
    det = m00 * m11 - m01 * m01
    return (m11 * r0 - m01 * r1) / det, (m00 * r1 - m01 * r0) / det
