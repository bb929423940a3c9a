"""Putting the humanoid description together for a loaded robot (see :mod:`passo.robot.humanoid`)."""

from __future__ import annotations

from dataclasses import replace
from typing import TYPE_CHECKING, Any

import numpy as np
import pinocchio as pin

from passo.errors import FrameNotFound, InvalidArgument, NotAHumanoid
from passo.robot.geometry import link_points_world
from passo.robot.humanoid import (
    SIDES,
    HumanoidSpec,
    LegSpec,
    Tree,
    common_ancestor,
    find_feet,
    find_limbs,
    lowest_point_sole,
    sole_from_points,
    step_limits_for,
)
from passo.robot.standing import LegChain, solve_standing

if TYPE_CHECKING:
    from passo.robot.robot import Robot


def link_tree(robot: Robot) -> Tree:
    """The URDF link tree of ``robot``."""
    desc = robot.description
    parent = {j.child: j.parent for j in desc.joints.values()}
    pj = {j.child: j.name for j in desc.joints.values()}
    children: dict[str, list[str]] = {n: [] for n in desc.links}
    for j in desc.joints.values():
        children[j.parent].append(j.child)
    actuated = {j.name for j in desc.joints.values() if j.type != "fixed"}
    return Tree(desc.root, parent, pj, children, actuated)


def _joint_axis_world(robot: Robot, data: pin.Data, joint: str) -> np.ndarray:
    j = robot.description.joints[joint]
    axis = np.asarray(j.axis, float)
    axis = axis / np.linalg.norm(axis)
    return data.oMi[robot.model.getJointId(joint)].rotation @ axis


def _knee(robot: Robot, data: pin.Data, joints: list[str], foot_frame: int) -> str | None:
    """The pitch joint (axis along y) farthest from both the hip and the foot."""
    hip = data.oMi[robot.model.getJointId(joints[0])].translation
    foot = data.oMf[foot_frame].translation
    best, best_d = None, 0.2 * float(np.linalg.norm(hip - foot))
    for j in joints:
        if robot.description.joints[j].type not in ("revolute", "continuous"):
            continue
        if abs(_joint_axis_world(robot, data, j)[1]) < 0.9:
            continue
        p = data.oMi[robot.model.getJointId(j)].translation
        d = min(float(np.linalg.norm(p - hip)), float(np.linalg.norm(p - foot)))
        if d > best_d:
            best, best_d = j, d
    return best


def _check_frame(robot: Robot, name: str) -> None:
    if not robot.model.existFrame(name):
        raise FrameNotFound(name, [f.name for f in robot.model.frames])


def describe_humanoid(robot: Robot, overrides: dict[str, Any]) -> tuple[HumanoidSpec, np.ndarray]:
    """The humanoid description and standing configuration of ``robot``.

    Raises:
        NotAHumanoid: no two legs with feet (the message says what was looked for).
        FrameNotFound, InvalidArgument: an override names something the robot lacks.
    """
    model = robot.model
    tree = link_tree(robot)
    data = model.createData()
    q0 = robot.neutral()
    pin.framesForwardKinematics(model, data, q0)
    pts = link_points_world(model, data, robot.collision_model, robot.geometry_link())
    leg_over = dict(overrides.get("legs", {}))
    feet = {s: leg_over.get(s, {}).get("foot_frame") for s in SIDES}
    if not all(feet.values()):
        found = find_feet(tree, pts)
        feet = {s: feet[s] or found[s] for s in SIDES}
    for f in feet.values():
        _check_frame(robot, f)
    pelvis = overrides.get("pelvis")
    if pelvis is None:
        if feet["left"] in tree.ancestors(feet["right"]) or feet["right"] in tree.ancestors(feet["left"]):
            raise NotAHumanoid(f"foot {feet['left']!r} and foot {feet['right']!r} are on one chain")
        pelvis = common_ancestor(tree, feet["left"], feet["right"])
    _check_frame(robot, pelvis)

    legs: dict[str, LegSpec] = {}
    chains: list[LegChain] = []
    leg_joints: dict[str, list[str]] = {}
    for side in SIDES:
        over = leg_over.get(side, {})
        foot = feet[side]
        joints = list(over.get("joints") or tree.joints_between(pelvis, foot))
        for j in joints:
            if j not in robot.joint_names:
                raise FrameNotFound(j, robot.joint_names, kind="leg joint")
        if len(joints) < 3:
            raise NotAHumanoid(f"the {side} leg ({pelvis} → {foot}) has {len(joints)} actuated "
                               "joints; a leg needs at least 3")
        fid = robot.frame_id(foot)
        T_world_foot = data.oMf[fid]
        if foot in pts:
            try:
                T_foot_sole, size = sole_from_points(pts[foot], T_world_foot, link=foot)
            except NotAHumanoid:
                if "sole" not in over:
                    raise
                T_foot_sole, size = lowest_point_sole(pts[foot], T_world_foot), (0.0, 0.0)
        elif "sole" in over:
            T_foot_sole, size = pin.SE3.Identity(), (0.0, 0.0)
        else:
            raise NotAHumanoid(f"foot {foot!r} has no collision geometry to find the sole from; "
                               f"give [legs.{side}] sole = [length, width] in an override file")
        if "sole" in over:
            size = (float(over["sole"][0]), float(over["sole"][1]))
        if "sole_center" in over:
            T_foot_sole = pin.SE3(T_foot_sole.rotation, np.asarray(over["sole_center"], float))
        hip = over.get("hip_frame", joints[0])
        _check_frame(robot, hip)
        legs[side] = LegSpec(side, tuple(joints), hip, foot, T_foot_sole, size)
        leg_joints[side] = joints
        knee = _knee(robot, data, joints, fid)
        chains.append(LegChain(
            iq=np.array([robot.joint_q_index(j) for j in joints]),
            iv=np.array([robot.joint_v_index(j) for j in joints]),
            foot_frame=fid, T_foot_sole=T_foot_sole,
            knee_iq=robot.joint_q_index(knee) if knee else None,
        ))

    T_sole0 = {s: data.oMf[robot.frame_id(legs[s].foot_frame)] * legs[s].T_foot_sole for s in SIDES}
    hip_z = np.mean([data.oMi[model.getJointId(legs[s].joints[0])].translation[2] for s in SIDES])
    leg_length = float(hip_z - np.mean([T_sole0[s].translation[2] for s in SIDES]))
    if leg_length <= 0:
        raise NotAHumanoid(f"the hips are not above the soles (leg length {leg_length:.3f} m); "
                           "at q = 0 the legs must hang down")

    standing_over = dict(overrides.get("standing", {}))
    q = q0.copy()
    if not all(j in standing_over for js in leg_joints.values() for j in js):
        q, residual = solve_standing(model, q0, chains, leg_length=leg_length)
        if residual > 1e-4:
            raise NotAHumanoid(
                f"no standing pose with flat feet under the hips found (pose error {residual:.2g}); "
                "give the leg joints' standing values in an override file (standing = {joint = value})")
    for j, v in standing_over.items():
        q[robot.joint_q_index(j)] = float(v)
    pin.framesForwardKinematics(model, data, q)
    soles = {s: data.oMf[robot.frame_id(legs[s].foot_frame)] * legs[s].T_foot_sole for s in SIDES}
    mid = (soles["left"].translation + soles["right"].translation) / 2
    z_sole = min(soles[s].translation[2] for s in SIDES)
    q[0:3] = q[0:3] - np.array([mid[0], mid[1], z_sole])
    q[3:7] = [0.0, 0.0, 0.0, 1.0]
    pin.framesForwardKinematics(model, data, q)
    pts_std = link_points_world(model, data, robot.collision_model, robot.geometry_link())
    vis_std = link_points_world(model, data, robot.visual_model, robot.geometry_link(robot.visual_model))
    height = max(float(p[:, 2].max()) for p in [*pts_std.values(), *vis_std.values()])
    foot_sep = float(np.linalg.norm((soles["left"].translation - soles["right"].translation)[:2]))

    # arms and head
    pin.framesForwardKinematics(model, data, q0)
    link_y = {}
    for lk in tree.children:
        if lk in pts:
            link_y[lk] = float(pts[lk][:, 1].mean())
        elif model.existFrame(lk):
            link_y[lk] = float(data.oMf[model.getFrameId(lk)].translation[1])
    half = 0.25 * abs(T_sole0["left"].translation[1] - T_sole0["right"].translation[1])
    arms, head, limb_chains = find_limbs(tree, leg_joints, pelvis, link_y, half)
    arm_over = dict(overrides.get("arms", {}))
    arms = {s: tuple(arm_over.get(s, arms[s])) for s in SIDES}
    head = tuple(overrides.get("head", head))
    for j in [*arms["left"], *arms["right"], *head]:
        if j not in robot.joint_names:
            raise FrameNotFound(j, robot.joint_names, kind="joint")

    yaw_range = None
    for side in SIDES:
        yaw_j = [j for j in legs[side].joints if abs(_joint_axis_world(robot, data, j)[2]) > 0.9
                 and robot.description.joints[j].type in ("revolute", "continuous")]
        if not yaw_j:
            yaw_range = None
            break
        if side == "left":
            i = robot.joint_names.index(yaw_j[0])
            sign = np.sign(_joint_axis_world(robot, data, yaw_j[0])[2])
            lo, hi = robot.lower[i] * sign, robot.upper[i] * sign
            yaw_range = (float(min(lo, hi)), float(max(lo, hi)))
    limits = step_limits_for(leg_length, foot_sep, min(legs[s].sole_size[1] for s in SIDES), yaw_range)
    step_over = dict(overrides.get("step_limits", {}))
    if step_over:
        try:
            limits = replace(limits, **step_over)
        except TypeError as e:
            raise InvalidArgument(f"step_limits override: {e}") from e
    standing = {n: float(q[robot.joint_q_index(n)]) for n in robot.joint_names}
    chains_out = {f"{s}_leg": (pelvis, legs[s].foot_frame) for s in SIDES}
    chains_out.update(limb_chains)
    spec = HumanoidSpec(
        pelvis=pelvis, legs=legs, arms=arms, head=head, foot_separation=foot_sep,
        leg_length=leg_length, height=height, mass=float(pin.computeTotalMass(model)),
        standing=standing, step_limits=limits, chains=chains_out,
    )
    return spec, q
