"""What a leg's joints are: the knee, which way the knee bends, which way the robot faces.

Read from the kinematics at the neutral configuration, never from names and never from the
root frame's axes (REP 103 says the root's +x is forward, but iCub faces −x and CAD exports
face ±y):

* the **lateral axis** is the horizontal direction from one foot to the other; the robot
  faces one of the two horizontal directions perpendicular to it (``±f₀``, ``f₀ = z × lateral``);
* the **knee** of a leg is its joint whose axis lies along the lateral axis (a pitch joint)
  farthest from both the hip and the foot;
* a knee bends one way only, so its **flex direction** is the side of its range with most
  room (at least twice the other side); bending it moves the ankle **backwards**. Each leg's
  knee is read on its own (mirrored axes and limits between left and right are normal) and
  the knees vote;
* when the knees' ranges do not say, the soles' centres lie ahead of the ankles (toes reach
  further forward than heels back); when that does not say either, the direction nearest the
  root's +x.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
import pinocchio as pin

if TYPE_CHECKING:
    from passo.robot.robot import Robot

FORWARD_KEYS = {"+x": (1.0, 0.0), "-x": (-1.0, 0.0), "+y": (0.0, 1.0), "-y": (0.0, -1.0)}
"""The override file's ``forward`` values: the robot's forward direction in its root frame."""


def joint_axis_world(robot: Robot, data: pin.Data, joint: str) -> np.ndarray:
    """The unit axis of a one-DoF joint in the world, at ``data``'s kinematics."""
    axis = np.asarray(robot.description.joints[joint].axis, float)
    return data.oMi[robot.model.getJointId(joint)].rotation @ (axis / np.linalg.norm(axis))


def lateral_axis(p_left: np.ndarray, p_right: np.ndarray) -> np.ndarray:
    """The unit horizontal direction from one foot's points to the other's (``(3,)``, z = 0)."""
    d = np.asarray(p_left, float)[:, :2].mean(axis=0) - np.asarray(p_right, float)[:, :2].mean(axis=0)
    n = float(np.linalg.norm(d))
    return np.r_[d / n, 0.0] if n > 1e-9 else np.array([0.0, 1.0, 0.0])


def find_knee(robot: Robot, data: pin.Data, joints: list[str], foot_frame: int,
              lateral: np.ndarray | None = None) -> str | None:
    """The pitch joint (axis along ``lateral``, default the world's y) farthest from both the
    hip and the foot (``None`` when the leg has none)."""
    lat = np.array([0.0, 1.0, 0.0]) if lateral is None else np.asarray(lateral, float)
    hip = data.oMi[robot.model.getJointId(joints[0])].translation
    foot = data.oMf[foot_frame].translation
    best, best_d = None, 0.05 * float(np.linalg.norm(hip - foot))
    for j in joints:
        if robot.description.joints[j].type not in ("revolute", "continuous"):
            continue
        if abs(float(joint_axis_world(robot, data, j) @ lat)) < 0.9:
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


def ankle_shift(model: pin.Model, q0: np.ndarray, iq: int, foot_frame: int, dtheta: float,
                direction: np.ndarray) -> float:
    """How far the foot frame moves along ``direction`` [m] when joint ``iq`` turns by ``dtheta``."""
    data = model.createData()
    pin.framesForwardKinematics(model, data, q0)
    p0 = data.oMf[foot_frame].translation.copy()
    q = q0.copy()
    q[iq] += dtheta
    pin.framesForwardKinematics(model, data, q)
    return float((data.oMf[foot_frame].translation - p0) @ np.asarray(direction, float))


def forward_direction(model: pin.Model, q0: np.ndarray, lateral: np.ndarray, knees: list[tuple[int, int]],
                      sole_minus_ankle: list[np.ndarray]) -> tuple[np.ndarray, str]:
    """The robot's forward direction ``(3,)`` (horizontal, ⟂ ``lateral``) and what told it.

    Args:
        lateral: :func:`lateral_axis` of the feet.
        knees: ``(q index, foot frame id)`` of each leg's knee.
        sole_minus_ankle: per leg, sole centre − ankle joint position [m] (world, at ``q0``).

    Returns:
        ``(forward, cue)``, ``cue`` one of ``"knees"``, ``"toes"``, ``"root x"``.
    """
    f0 = np.cross([0.0, 0.0, 1.0], np.asarray(lateral, float))
    f0 /= np.linalg.norm(f0)
    vote = 0.0
    for iq, fid in knees:
        s = flex_sign(model.lowerPositionLimit[iq], model.upperPositionLimit[iq], q0[iq])
        if s != 0.0:
            d = ankle_shift(model, q0, iq, fid, 0.2 * s, f0)
            if abs(d) > 1e-6:
                vote -= float(np.sign(d))  # the ankle moves backwards
    if vote != 0.0:
        return float(np.sign(vote)) * f0, "knees"
    offset = float(np.mean([np.asarray(o) @ f0 for o in sole_minus_ankle])) if sole_minus_ankle else 0.0
    if abs(offset) > 0.002:
        return float(np.sign(offset)) * f0, "toes"
    return (f0 if f0[0] >= -1e-9 else -f0), "root x"


SNAP = 0.2
"""[rad]: a heading this close to a horizontal axis of the world at the neutral configuration
is that axis (feet a little apart along the heading, e.g. differing meshes, do not turn it)."""


def heading_rotation(forward: np.ndarray) -> np.ndarray:
    """``R_z(θ)`` whose x axis is the horizontal ``forward`` (world ← heading frame), snapped
    to the nearest world axis within :data:`SNAP`."""
    theta = float(np.arctan2(forward[1], forward[0]))
    axis = 0.5 * np.pi * np.round(theta / (0.5 * np.pi))
    if abs(theta - axis) < SNAP:
        theta = float(axis)
    return pin.utils.rpyToMatrix(0.0, 0.0, theta)


def knee_bend(model: pin.Model, q0: np.ndarray, iq: int, foot_frame: int, forward: np.ndarray,
              angle: float = 0.5) -> float:
    """A knee value [rad] bent by up to ``angle``: the way that moves the ankle backwards
    (against ``forward``), within the limits (the other way if that one is blocked)."""
    lo, hi, v = model.lowerPositionLimit[iq], model.upperPositionLimit[iq], q0[iq]
    s = flex_sign(lo, hi, v)
    if s == 0.0:
        d = ankle_shift(model, q0, iq, foot_frame, 0.1, forward)
        s = 1.0 if d < 0 else -1.0
    room = hi - v if s > 0 else v - lo
    if room < 0.05:
        s, room = -s, (v - lo if s > 0 else hi - v)
    return float(v + s * min(angle, 0.8 * room))
