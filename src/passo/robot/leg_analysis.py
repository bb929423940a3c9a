"""What a leg's joints are: the knee, which way the knee bends, which way the robot faces.

Read from the kinematics at the neutral configuration, never from names:

* the **knee** is the leg's pitch joint (axis along the lateral direction) farthest from both
  the hip and the foot;
* a knee bends one way only, so its **flex direction** is the side of its range with most
  room (at least twice the other side); bending it moves the ankle **backwards** — which tells
  the robot's forward direction along the root frame's x axis (REP 103 says +x, but some
  models, iCub for one, face −x);
* when the knee's range does not say, the sole's centre lies ahead of the ankle (feet reach
  further forward than back); when neither says, +x.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
import pinocchio as pin

if TYPE_CHECKING:
    from passo.robot.robot import Robot


def joint_axis_world(robot: Robot, data: pin.Data, joint: str) -> np.ndarray:
    """The unit axis of a one-DoF joint in the world, at ``data``'s kinematics."""
    axis = np.asarray(robot.description.joints[joint].axis, float)
    return data.oMi[robot.model.getJointId(joint)].rotation @ (axis / np.linalg.norm(axis))


def find_knee(robot: Robot, data: pin.Data, joints: list[str], foot_frame: int) -> str | None:
    """The pitch joint farthest from both the hip and the foot (``None`` when the leg has none)."""
    hip = data.oMi[robot.model.getJointId(joints[0])].translation
    foot = data.oMf[foot_frame].translation
    best, best_d = None, 0.05 * float(np.linalg.norm(hip - foot))
    for j in joints:
        if robot.description.joints[j].type not in ("revolute", "continuous"):
            continue
        if abs(joint_axis_world(robot, data, j)[1]) < 0.9:
            continue
        p = data.oMi[robot.model.getJointId(j)].translation
        d = min(float(np.linalg.norm(p - hip)), float(np.linalg.norm(p - foot)))
        if d > best_d:
            best, best_d = j, d
    return best


def flex_sign(lower: float, upper: float, value: float) -> float:
    """+1 or −1 when the range from ``value`` is lopsided enough to tell the bend, else 0."""
    up, down = upper - value, value - lower
    if max(up, down) < 0.3 or max(up, down) < 2.0 * min(up, down):
        return 0.0
    return 1.0 if up > down else -1.0


def ankle_shift_x(model: pin.Model, q0: np.ndarray, iq: int, foot_frame: int, dtheta: float) -> float:
    """How far the foot frame moves along the root's x [m] when joint ``iq`` turns by ``dtheta``."""
    data = model.createData()
    pin.framesForwardKinematics(model, data, q0)
    x0 = float(data.oMf[foot_frame].translation[0])
    q = q0.copy()
    q[iq] += dtheta
    pin.framesForwardKinematics(model, data, q)
    return float(data.oMf[foot_frame].translation[0]) - x0


def forward_sign(model: pin.Model, q0: np.ndarray, knees: list[tuple[int, int]],
                 sole_minus_ankle_x: list[float]) -> float:
    """+1 when the robot faces the root's +x, −1 when it faces −x (see the module docstring).

    Args:
        knees: ``(q index, foot frame id)`` of each leg's knee.
        sole_minus_ankle_x: per leg, sole centre x − ankle x in the root frame [m].
    """
    for iq, fid in knees:
        s = flex_sign(model.lowerPositionLimit[iq], model.upperPositionLimit[iq], q0[iq])
        if s != 0.0:
            dx = ankle_shift_x(model, q0, iq, fid, 0.2 * s)
            if abs(dx) > 1e-6:
                return -float(np.sign(dx))
    offset = float(np.mean(sole_minus_ankle_x)) if sole_minus_ankle_x else 0.0
    if abs(offset) > 0.002:
        return float(np.sign(offset))
    return 1.0


def knee_bend(model: pin.Model, q0: np.ndarray, iq: int, foot_frame: int, forward: float,
              angle: float = 0.5) -> float:
    """A knee value [rad] bent by up to ``angle``: the way that moves the ankle backwards,
    within the limits (the other way if that one is blocked)."""
    lo, hi, v = model.lowerPositionLimit[iq], model.upperPositionLimit[iq], q0[iq]
    s = flex_sign(lo, hi, v)
    if s == 0.0:
        dx = ankle_shift_x(model, q0, iq, foot_frame, 0.1)
        s = 1.0 if dx * forward < 0 else -1.0
    room = hi - v if s > 0 else v - lo
    if room < 0.05:
        s, room = -s, (v - lo if s > 0 else hi - v)
    return float(v + s * min(angle, 0.8 * room))
