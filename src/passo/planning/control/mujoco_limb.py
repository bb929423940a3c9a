"""The MuJoCo model of a robot's limb: the rest of the robot welded in its stance.

:func:`build_limb_model` parses the robot's URDF into MuJoCo (passo's importer, meshes and
``package://`` resolved), fixes the root link to the world at the stance's base pose, and welds
every joint outside the group at its stance value: the joint is removed and its child body
turned by the joint's angle about the joint axis (moved along it, for a prismatic joint), so
the welded robot has the standing pose exactly. Each group joint gets a torque motor (gear 1,
control range the torque limit). Constraints (contacts, joint limits) are disabled: collisions
and limits are passo's validity, checked at every step; a valid motion never reaches them, and
without constraints a step is a function of ``(q, v, ctrl)`` alone — what makes planning with
one MuJoCo state per tree node and replaying the plan from the start give the same states.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import mujoco
import numpy as np

from passo.errors import InvalidArgument, SimulationError

#: the limb model's time step [s]: without contacts (passo's checks keep the limb clear) a
#: smooth limb needs no 1-2 ms step; 4 ms halves the cost of a propagation
LIMB_TIMESTEP = 0.004


@dataclass
class LimbModel:
    """A compiled limb model and where the group lives in it.

    Attributes:
        model: the ``mujoco.MjModel``.
        joint_names: the group's joints, in state order.
        qpos_adr, dof_adr: ``(k,)`` addresses of those joints in ``qpos`` / ``qvel``.
        torque_limit: ``(k,)`` the motors' limits [N m].
    """

    model: mujoco.MjModel
    joint_names: list[str]
    qpos_adr: np.ndarray
    dof_adr: np.ndarray
    torque_limit: np.ndarray


def _quat_axis_angle(axis: np.ndarray, angle: float) -> np.ndarray:
    q = np.zeros(4)
    mujoco.mju_axisAngle2Quat(q, np.asarray(axis, float) / np.linalg.norm(axis), float(angle))
    return q


def _weld(body: Any, joint: Any, value: float) -> None:
    """Fix ``joint`` of ``body`` at ``value``: move the body frame as the joint would.

    The body frame ``T`` becomes ``T · Tr(p) · M(value) · Tr(-p)``, ``p`` the joint's position in
    the body, ``M`` the joint's motion (rotation about the axis, or translation along it)."""
    r9 = np.zeros(9)
    mujoco.mju_quat2Mat(r9, np.asarray(body.quat, float))
    R = r9.reshape(3, 3)
    p = np.asarray(joint.pos, float)
    axis = np.asarray(joint.axis, float)
    if joint.type == mujoco.mjtJoint.mjJNT_HINGE:
        qm = _quat_axis_angle(axis, value)
        Rm = np.zeros(9)
        mujoco.mju_quat2Mat(Rm, qm)
        body.pos = (np.asarray(body.pos, float) + R @ (p - Rm.reshape(3, 3) @ p)).tolist()
        out = np.zeros(4)
        mujoco.mju_mulQuat(out, np.asarray(body.quat, float), qm)
        body.quat = out.tolist()
    elif joint.type == mujoco.mjtJoint.mjJNT_SLIDE:
        body.pos = (np.asarray(body.pos, float) + R @ (axis / np.linalg.norm(axis) * value)).tolist()
    else:
        raise SimulationError(f"joint {joint.name!r} is neither revolute nor prismatic; "
                              "it cannot be welded in the limb model")


def build_limb_model(robot: Any, joint_names: Sequence[str], q_stance: np.ndarray,
                     torque_limit: Sequence[float] | np.ndarray, *,
                     timestep: float = LIMB_TIMESTEP, armature: float | None = None,
                     damping: float | None = None) -> LimbModel:
    """The MuJoCo model of ``joint_names`` moving, the rest of ``robot`` welded at ``q_stance``.

    Args:
        robot: a :class:`passo.robot.Robot`.
        joint_names: the group's joints (revolute or prismatic).
        q_stance: pinocchio configuration ``(nq,)`` (floating base ``x, y, z, qx, qy, qz, qw``
            first) of the standing robot.
        torque_limit: ``(k,)`` or scalar motor limits [N m].
        timestep: MuJoCo's step [s].
        armature, damping: reflected rotor inertia [kg m²] and viscous friction [N m s/rad] of
            the group joints (default: :class:`~passo.simulation.SimulationParams`' values, the
            servos of passo's simulation).

    Raises:
        InvalidArgument: a bad torque limit or time step.
        SimulationError: MuJoCo rejects the robot.
    """
    from passo.planning.control.propagator import check_step
    from passo.simulation.model import compile_spec
    from passo.simulation.urdf_import import urdf_to_spec

    timestep = check_step(timestep, "MuJoCo time step")
    names = list(joint_names)
    tau = np.broadcast_to(np.asarray(torque_limit, float), (len(names),)).copy()
    if not np.all(np.isfinite(tau) & (tau > 0)):
        raise InvalidArgument(f"torque limits must be positive numbers, got {tau.tolist()}")
    roots = [str(p) for p in getattr(getattr(robot, "description", None), "package_roots", ())]
    spec = urdf_to_spec(robot.urdf_path, roots,
                        collada_up_axis=bool(getattr(robot, "collada_up_axis", False)))
    bodies = list(spec.worldbody.bodies)
    if len(bodies) != 1:
        raise SimulationError(f"the URDF {robot.urdf_path} has {len(bodies)} root bodies in MuJoCo")
    root = bodies[0]
    q = np.asarray(q_stance, float)
    if not list(root.joints):  # a free base: the root link is placed at the stance's base pose
        root.pos = q[:3].tolist()
        root.quat = [q[6], q[3], q[4], q[5]]  # pinocchio x,y,z,w -> MuJoCo w,x,y,z
    for j in list(spec.joints):
        if j.name in names:
            continue
        if j.name not in robot.joint_names:
            raise SimulationError(f"MuJoCo's joint {j.name!r} is not one of the robot's joints")
        value = float(q[robot.joint_q_index(j.name)])
        _weld(j.parent, j, value)
        spec.delete(j)
    have = {j.name for j in spec.joints}
    missing = [n for n in names if n not in have]
    if missing:
        raise SimulationError(f"MuJoCo's model lacks the group joint(s) {', '.join(missing)}")
    from passo.simulation.params import SimulationParams

    defaults = SimulationParams()
    joints = {j.name: j for j in spec.joints}
    for n, t in zip(names, tau):
        joints[n].armature = float(defaults.armature if armature is None else armature)
        joints[n].damping = [float(defaults.joint_damping if damping is None else damping), 0.0, 0.0]
        a = spec.add_actuator(name=f"motor_{n}", target=n, trntype=mujoco.mjtTrn.mjTRN_JOINT)
        a.gainprm = [1.0] + [0.0] * 9
        a.ctrllimited = mujoco.mjtLimited.mjLIMITED_TRUE
        a.ctrlrange = [-float(t), float(t)]
    for g in list(spec.geoms):  # inertias come from the URDF's <inertial>; shapes are passo's
        spec.delete(g)
    spec.compiler.fusestatic = True  # the welded bodies merge: MuJoCo steps the limb alone
    spec.option.timestep = timestep
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    spec.option.disableflags |= int(mujoco.mjtDisableBit.mjDSBL_CONSTRAINT)
    model = compile_spec(spec, f"the limb model of {robot.urdf_path}")
    jid = [mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, n) for n in names]
    return LimbModel(model=model, joint_names=names,
                     qpos_adr=np.array([model.jnt_qposadr[i] for i in jid], int),
                     dof_adr=np.array([model.jnt_dofadr[i] for i in jid], int),
                     torque_limit=tau)
