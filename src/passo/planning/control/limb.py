"""Kinodynamic limb set-ups: a humanoid standing, one joint group driven by torques (or
accelerations) in MuJoCo, the rest of the body welded in its stance.

:class:`KinodynamicLimbSetup` (build apart from solve) joins the geometric limb set-up
(:class:`~passo.planning.limb_setup.LimbSetup`: the group's joint space and the batched
sphere check with the exact check behind it) with the MuJoCo limb model
(:func:`~passo.planning.control.mujoco_limb.build_limb_model`) and its propagator. A state is
``[q, v]`` of the group; it is valid within the joint and velocity limits and when the batched
check finds the robot at ``q`` free of self-collision and of the world.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import mujoco
import numpy as np

from passo.errors import InvalidArgument
from passo.planning.control.control_space import RealVectorControlSpace, check_control_type
from passo.planning.control.goal import GoalRegion
from passo.planning.control.mujoco_limb import LIMB_TIMESTEP, build_limb_model
from passo.planning.control.mujoco_propagator import MuJoCoPropagator
from passo.planning.control.phase_space import PhaseSpace
from passo.planning.control.problem import ControlProblem

#: the propagation step of limb problems [s] (5 MuJoCo steps of 4 ms)
LIMB_STEP = 0.02
#: acceleration bound of ``control="acceleration"`` when none is given [rad/s²]
DEFAULT_ACCELERATION = 20.0


class KinodynamicLimbSetup:
    """A robot standing at ``base_pose``, ``group`` driven through MuJoCo.

    Args:
        robot: a :class:`passo.robot.Robot`; world: a world, a ``WorldGeometry`` or ``None``.
        group: planning group(s) or joint names (as :class:`LimbSetup`).
        base_pose: ``(x, y, yaw)`` stance.
        control: ``"torque"`` or ``"acceleration"``.
        torque_limit: per joint or scalar [N m] (default: the URDF's effort limits).
        velocity_limit: per joint or scalar [rad/s] (default: the URDF's velocity limits).
        acceleration_limit: bound of acceleration controls [rad/s²].
        dt: propagation step [s]; timestep: MuJoCo's step [s].
        limb: an existing :class:`LimbSetup` of the same robot, group and pose to reuse.
    """

    def __init__(self, robot: Any, world: Any, group: str, *,
                 base_pose: Sequence[float] = (0.0, 0.0, 0.0), control: str = "torque",
                 torque_limit: float | Sequence[float] | None = None,
                 velocity_limit: float | Sequence[float] | None = None,
                 acceleration_limit: float | Sequence[float] = DEFAULT_ACCELERATION,
                 dt: float = LIMB_STEP, timestep: float = LIMB_TIMESTEP, limb: Any = None) -> None:
        from passo.planning.limb_setup import LimbSetup

        self.control = check_control_type(control)
        if self.control == "velocity":
            raise InvalidArgument("a limb in MuJoCo takes --control torque or acceleration")
        self.robot = robot
        self.limb = limb if limb is not None else LimbSetup(robot, world, group, base_pose=base_pose)
        names = list(self.limb.joint_names)
        ji = [robot.joint_names.index(j) for j in names]
        tau = (np.asarray(robot.effort_limit, float)[ji] if torque_limit is None
               else np.broadcast_to(np.asarray(torque_limit, float), (len(names),)).copy())
        vel = (np.asarray(robot.velocity_limit, float)[ji] if velocity_limit is None
               else np.broadcast_to(np.asarray(velocity_limit, float), (len(names),)).copy())
        self.model = build_limb_model(robot, names, self.limb.q_fixed, tau, timestep=timestep)
        self.space = PhaseSpace(self.limb.space, vel, velocity_names=[f"v_{j}" for j in names])
        if self.control == "torque":
            self.control_space = RealVectorControlSpace(-tau, tau, "torque", names)
        else:
            acc = np.broadcast_to(np.asarray(acceleration_limit, float), (len(names),))
            self.control_space = RealVectorControlSpace(-acc, acc, "acceleration", names)
        self.propagator = MuJoCoPropagator(self.model, self.space, self.control_space, dt)
        self.joint_names = names

    def is_valid(self, x: np.ndarray) -> np.ndarray:
        """The batched collision check of the states' positions (limits are the problem's)."""
        return np.asarray(self.limb.valid_spheres(self.space.q(np.atleast_2d(x))), bool)

    def collision_free_exact(self, x: np.ndarray) -> np.ndarray:
        """coal's exact check without margin of the states' positions."""
        return np.asarray(self.limb.valid_exact_no_margin(self.space.q(np.atleast_2d(x))), bool)

    def problem(self, start: Sequence[float], goal: Sequence[float], tolerance: float, *,
                start_velocity: Sequence[float] | None = None,
                goal_velocity: Sequence[float] | None = None,
                velocity_tolerance: float | None = None, name: str | None = None,
                **kw: Any) -> ControlProblem:
        """The :class:`ControlProblem` from ``start`` (at rest unless ``start_velocity``) to
        the goal region; raises when the start is outside the limits or collides."""
        from passo.planning.limb_setup import check_group_values

        q0 = check_group_values(self.limb.space, start, "start")
        qg = check_group_values(self.limb.space, goal, "goal")
        v0 = np.zeros(len(q0)) if start_velocity is None else np.asarray(start_velocity, float)
        region = GoalRegion(self.space, qg, tolerance, velocity=goal_velocity,
                            velocity_tolerance=velocity_tolerance)
        p = ControlProblem(self.propagator, self.is_valid, np.concatenate([q0, v0]), region,
                           name=name or f"{self.robot.name}:{self.limb.group}", **kw)
        if not bool(self.is_valid(p.start[None])[0]):
            self.limb._check_ends(q0, q0)  # names the colliding links
        p.check()
        p.meta["setup"] = self
        return p

    def required_torques(self, t: np.ndarray, q: np.ndarray) -> np.ndarray:
        """``(T, k)`` the torques MuJoCo's inverse dynamics needs to follow the timed group
        path ``q (T, k)`` at times ``t (T,)`` (velocities and accelerations by central
        differences): what a geometric plan's time parameterization asks of the motors."""
        t = np.asarray(t, float)
        q = np.asarray(q, float)
        v = np.gradient(q, t, axis=0)
        a = np.gradient(v, t, axis=0)
        m = self.model.model
        d = mujoco.MjData(m)
        iq, iv = self.model.qpos_adr, self.model.dof_adr
        out = np.empty_like(q)
        for k in range(len(t)):
            d.qpos[iq], d.qvel[iv], d.qacc[iv] = q[k], v[k], a[k]
            mujoco.mj_inverse(m, d)
            out[k] = d.qfrc_inverse[iv]
        return out
