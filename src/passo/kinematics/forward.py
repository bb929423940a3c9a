"""Forward kinematics, frame Jacobians and link twists over the link tree (Kajita ch. 2; thesis §7).

Pinocchio does the tree recursion (Featherstone's algorithms): placements ``oMf`` of every
frame from ``q`` and the spatial velocity of every link from ``(q, v)`` with the floating base.
Kajita's link velocity recursion (thesis eq. 7.27–7.30),

    v_j = v_i + ω_i × (p_j − p_i) + ...,     ω_j = ω_i + R_i a_j q̇_j,

is what ``pin.forwardKinematics(model, data, q, v)`` computes; here it is exposed by frame
name with the reference frame spelled out.

Jacobians are **world-aligned** (``pin.LOCAL_WORLD_ALIGNED``): rows ``[v; ω]`` of the frame
origin, expressed in world axes, columns over the model's ``nv`` velocity coordinates
(pinocchio's free-flyer convention: base linear and angular velocity in the base frame first).
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pinocchio as pin

from passo.kinematics._model import check_q, check_v, data_of, frame_id, model_of

WORLD_ALIGNED = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED


def frame_pose(robot: Any, q: Any, frame: str | int, *, data: pin.Data | None = None) -> pin.SE3:
    """World pose ``T_world_frame`` of a frame (link, joint or fixed frame) at ``q``.

    Args:
        robot: a passo ``Robot`` or a ``pin.Model``.
        q: ``(nq,)`` configuration.
        frame: frame name (any frame of the model: links, joints, fixed frames) or index.
        data: optional ``pin.Data`` to work in.

    Returns:
        ``pin.SE3`` (a copy, safe to keep).

    Raises:
        FrameNotFound: ``frame`` is not a frame of the model.
        InvalidArgument: ``q`` has the wrong size.
    """
    model = model_of(robot)
    d = data_of(model, data)
    fid = frame_id(model, frame)
    pin.forwardKinematics(model, d, check_q(model, q))
    return pin.SE3(pin.updateFramePlacement(model, d, fid))


def frame_poses(robot: Any, q: Any, *, data: pin.Data | None = None) -> dict[str, pin.SE3]:
    """World pose of every frame of the model, by name (FK of the whole link tree)."""
    model = model_of(robot)
    d = data_of(model, data)
    pin.framesForwardKinematics(model, d, check_q(model, q))
    return {f.name: pin.SE3(d.oMf[i]) for i, f in enumerate(model.frames)}


def frame_jacobian(
    robot: Any, q: Any, frame: str | int, *, data: pin.Data | None = None
) -> np.ndarray:
    """World-aligned ``(6, nv)`` Jacobian of a frame: ``[v_origin; ω] = J(q) v``.

    ``v_origin`` is the velocity of the frame's origin and ``ω`` its angular velocity, both in
    world axes (``pin.LOCAL_WORLD_ALIGNED``).

    Raises:
        FrameNotFound: ``frame`` is not a frame of the model.
    """
    model = model_of(robot)
    d = data_of(model, data)
    fid = frame_id(model, frame)
    return np.array(pin.computeFrameJacobian(model, d, check_q(model, q), fid, WORLD_ALIGNED))


def frame_velocity(
    robot: Any, q: Any, v: Any, frame: str | int, *, data: pin.Data | None = None
) -> np.ndarray:
    """Twist ``[v_origin; ω]`` (world axes, ``(6,)``) of a frame for the motion ``(q, v)``.

    The floating base's twist is part of ``v`` (free-flyer convention), so this is the link
    twist of Kajita's recursion (thesis eq. 7.27–7.30) including the moving base.
    """
    model = model_of(robot)
    d = data_of(model, data)
    fid = frame_id(model, frame)
    pin.forwardKinematics(model, d, check_q(model, q), check_v(model, v))
    return np.array(pin.getFrameVelocity(model, d, fid, WORLD_ALIGNED).vector)


def link_twists(
    robot: Any, q: Any, v: Any, *, data: pin.Data | None = None
) -> dict[str, np.ndarray]:
    """World-aligned twist ``[v_origin; ω]`` of every body frame (link) of the model, by name."""
    model = model_of(robot)
    d = data_of(model, data)
    pin.forwardKinematics(model, d, check_q(model, q), check_v(model, v))
    out: dict[str, np.ndarray] = {}
    for i, f in enumerate(model.frames):
        if f.type == pin.FrameType.BODY:
            pin.updateFramePlacement(model, d, i)
            out[f.name] = np.array(pin.getFrameVelocity(model, d, i, WORLD_ALIGNED).vector)
    return out


def base_twist_to_v(q: np.ndarray, twist_world: np.ndarray) -> np.ndarray:
    """Free-flyer ``v[:6]`` (local base frame) for a base twist given in world axes.

    Args:
        q: configuration whose ``q[3:7]`` is the base quaternion ``qx, qy, qz, qw``.
        twist_world: ``(6,)`` ``[v_base_origin; ω]`` in world axes.
    """
    R = pin.Quaternion(np.asarray(q[3:7], dtype=float)).normalized().toRotationMatrix()
    tw = np.asarray(twist_world, dtype=float)
    return np.concatenate([R.T @ tw[:3], R.T @ tw[3:]])
