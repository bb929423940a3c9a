"""Joint velocities for a desired end-effector twist relative to a moving base (thesis eq. 7.27–7.29).

Kajita et al., *Introduction to Humanoid Robotics* (2014), §2.5: with the body (floating base)
moving at ``(v_B, ω_B)`` and the foot (or hand) asked to move at ``(v_F, ω_F)``, both in world
axes, the limb's joint rates are

    q̇ = J_limb(q)⁻¹ [ v_F − v_B − ω_B × (p_F − p_B) ;  ω_F − ω_B ],

where ``J_limb`` holds the world-aligned Jacobian columns of the limb's joints (the other joints
are held still). For a non-square ``J_limb`` (5-DoF leg, 7-DoF arm) the least-squares /
minimum-norm solution ``J⁺`` is used.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
import pinocchio as pin

from passo.errors import InvalidArgument
from passo.kinematics._model import check_q, data_of, frame_id, joint_id, joint_table, model_of
from passo.kinematics.forward import WORLD_ALIGNED


def joint_velocity_indices(model: pin.Model, joints: Sequence[str]) -> np.ndarray:
    """Indices in ``v`` of 1-DoF joints named in ``joints``."""
    table = joint_table(model)
    idx = []
    for name in joints:
        jid = table.by_name.get(name)
        if jid is None or jid == 0:
            jid = joint_id(model, name)  # raises FrameNotFound listing the joints
        if table.nv[jid] != 1:
            raise InvalidArgument(
                f"joint {name!r} has {table.nv[jid]} velocity coordinates; expected 1"
            )
        idx.append(table.idx_v[jid])
    return np.asarray(idx, dtype=int)


def joint_velocities_for_twist(
    robot: Any,
    q: Any,
    frame: str | int,
    twist: Any,
    joints: Sequence[str],
    *,
    base_twist: Any | None = None,
    data: pin.Data | None = None,
) -> np.ndarray:
    """Joint rates of ``joints`` that give ``frame`` the world twist ``twist`` (eq. 7.27–7.29).

    Args:
        robot: a passo ``Robot`` or a ``pin.Model`` with a free-flyer root.
        q: ``(nq,)`` configuration (base pose in ``q[:7]``).
        frame: the end-effector frame (e.g. a foot frame).
        twist: ``(6,)`` desired ``[v; ω]`` of the frame's origin, world axes [m/s, rad/s].
        joints: the limb's joints (e.g. ``LegSpec.joints``); the other joints are held still.
        base_twist: ``(6,)`` ``[v_B; ω_B]`` of the base origin in world axes; ``None`` = still.

    Returns:
        ``(len(joints),)`` joint rates [rad/s].
    """
    model = model_of(robot)
    d = data_of(model, data)
    qa = check_q(model, q)
    fid = frame_id(model, frame)
    tw = np.asarray(twist, dtype=float).reshape(6)
    J = pin.computeFrameJacobian(model, d, qa, fid, WORLD_ALIGNED)
    rel = tw.copy()
    if base_twist is not None:
        bt = np.asarray(base_twist, dtype=float).reshape(6)
        p_F = d.oMf[fid].translation
        p_B = qa[:3]
        rel[:3] -= bt[:3] + np.cross(bt[3:], p_F - p_B)
        rel[3:] -= bt[3:]
    J_limb = J[:, joint_velocity_indices(model, joints)]
    if J_limb.shape[1] == 6:
        try:
            return np.linalg.solve(J_limb, rel)
        except np.linalg.LinAlgError:
            pass
    return np.linalg.lstsq(J_limb, rel, rcond=None)[0]
