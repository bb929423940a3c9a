"""Putting the humanoid description together for a loaded robot (see :mod:`passo.robot.humanoid`)."""

from __future__ import annotations

from dataclasses import replace
from typing import TYPE_CHECKING, Any

import numpy as np
import pinocchio as pin

from passo.errors import FrameNotFound, InvalidArgument, NotAHumanoid, PassoError
from passo.robot.geometry import link_points_world
from passo.robot.humanoid import (
    SIDES,
    HumanoidSpec,
    LegSpec,
    Tree,
    common_ancestor,
    find_feet,
    find_limbs,
    lateral_tilt_of,
    lowest_point_sole,
    sole_from_points,
    step_limits_for,
    walking_separation,
)
from passo.robot.leg_analysis import (
    FORWARD_KEYS,
    find_knee,
    forward_direction,
    heading_rotation,
    joint_axis_world,
    knee_bend,
    lateral_axis,
)
from passo.robot.self_collision import default_configuration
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


def _rolls_with_the_pelvis(robot: Robot, leg: LegSpec, pelvis: str) -> bool:
    """Whether the walk rolls the pelvis for this leg (the hip yaw, roll, pitch, knee, ankle
    pitch leg without ankle roll: ``analytic5_yaw``, :mod:`passo.walking.pelvis_trade`)."""
    from passo.kinematics.leg_structure import leg_geometry

    try:
        return leg_geometry(robot.model, leg.joints, pelvis, leg.foot_frame).kind == "analytic5_yaw"
    except PassoError:
        return False


def forward_of(value: Any) -> np.ndarray:
    """The override's ``forward`` (``"+x"``, ``"-x"``, ``"+y"``, ``"-y"`` or ``[x, y]`` in the root
    frame) as a horizontal unit vector."""
    if isinstance(value, str) and value in FORWARD_KEYS:
        return np.asarray(FORWARD_KEYS[value], float)
    try:
        v = np.asarray(value, dtype=float).reshape(2)
    except (TypeError, ValueError):
        v = np.zeros(2)
    if not np.all(np.isfinite(v)) or np.linalg.norm(v) < 1e-9:
        raise InvalidArgument(f"forward = {value!r} in the robot overrides: give one of "
                              f"{', '.join(FORWARD_KEYS)} or [x, y] in the root frame")
    return v / np.linalg.norm(v)


def _check_frame(robot: Robot, name: str) -> None:
    if not robot.model.existFrame(name):
        raise FrameNotFound(name, [f.name for f in robot.model.frames])


def _sole(robot: Robot, side: str, foot: str, pts: dict[str, np.ndarray], T_world_foot: pin.SE3,
          R_world_sole: np.ndarray, over: dict[str, Any]) -> tuple[pin.SE3, tuple[float, float]]:
    """``T_foot_sole`` and sole size of one foot, from its geometry and the overrides."""
    if foot in pts:
        try:
            T_foot_sole, size = sole_from_points(pts[foot], T_world_foot, R_world_sole, link=foot)
        except NotAHumanoid:
            if "sole" not in over:
                raise
            T_foot_sole, size = lowest_point_sole(pts[foot], T_world_foot, R_world_sole), (0.0, 0.0)
    elif "sole" in over:
        T_foot_sole, size = T_world_foot.actInv(pin.SE3(R_world_sole, T_world_foot.translation)), (0.0, 0.0)
    else:
        raise NotAHumanoid(f"foot {foot!r} has no collision geometry to find the sole from; "
                           f"give [legs.{side}] sole = [length, width] in an override file")
    if "sole" in over:
        size = (float(over["sole"][0]), float(over["sole"][1]))
    if "sole_center" in over:
        T_foot_sole = pin.SE3(T_foot_sole.rotation, np.asarray(over["sole_center"], float))
    return T_foot_sole, size


def describe_humanoid(robot: Robot, overrides: dict[str, Any], *,
                      base_rotation: np.ndarray | None = None) -> tuple[HumanoidSpec, np.ndarray]:
    """The humanoid description and standing configuration of ``robot``.

    ``base_rotation`` (world ← root, default identity) is the root's orientation in which its
    legs hang down (−z) at the neutral configuration: a model drawn y-up (OpenSim-style
    biomechanics models) is read turned by ``R_x(90°)``.

    The robot's heading (any horizontal direction of the root frame, from the knees' bend and
    the toes, :func:`passo.robot.leg_analysis.forward_direction`, or the override's
    ``forward``) decides which leg is left (+y of the heading) and the soles' x axes;
    ``q_standing`` turns the root so that the robot faces the world's +x.

    Raises:
        NotAHumanoid: no two legs with feet (the message says what was looked for).
        FrameNotFound, InvalidArgument: an override names something the robot lacks.
    """
    model = robot.model
    tree = link_tree(robot)
    data = model.createData()
    q0 = robot.neutral()
    R_up = np.eye(3) if base_rotation is None else np.asarray(base_rotation, dtype=float)
    q0[3:7] = pin.Quaternion(R_up).coeffs()
    pin.framesForwardKinematics(model, data, q0)
    pts = link_points_world(model, data, robot.collision_model, robot.geometry_link())
    if not pts:  # a URDF with visuals only: find the feet and soles from what it shows
        pts = link_points_world(model, data, robot.visual_model, robot.geometry_link(robot.visual_model))
    tree.origin = {lk: data.oMf[model.getFrameId(lk, pin.FrameType.BODY)].translation.copy()
                   for lk in tree.children if model.existFrame(lk, pin.FrameType.BODY)}
    leg_over = dict(overrides.get("legs", {}))
    given = {s: leg_over.get(s, {}).get("foot_frame") for s in SIDES}
    feet = dict(given)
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

    def leg_joints_of(side: str, foot: str) -> list[str]:
        joints = list(leg_over.get(side, {}).get("joints") or tree.joints_between(pelvis, foot))
        for j in joints:
            if j not in robot.joint_names:
                raise FrameNotFound(j, robot.joint_names, kind="leg joint")
        if len(joints) < 3:
            raise NotAHumanoid(f"the {side} leg ({pelvis} → {foot}) has {len(joints)} actuated "
                               "joints; a leg needs at least 3")
        return joints

    # which way the robot faces: from the knees (and the soles' offsets), see leg_analysis
    lateral = lateral_axis(pts[feet["left"]], pts[feet["right"]]) if all(f in pts for f in feet.values()) \
        else lateral_axis(*(data.oMf[robot.frame_id(feet[s])].translation[None] for s in SIDES))
    knees: dict[str, str | None] = {}
    offsets = []
    for side in SIDES:
        joints = leg_joints_of(side, feet[side])
        fid = robot.frame_id(feet[side])
        knees[side] = find_knee(robot, data, joints, fid, lateral)
        if feet[side] in pts:
            p = pts[feet[side]]
            centre = 0.5 * (p.min(axis=0) + p.max(axis=0))
            offsets.append(centre - data.oMi[model.getJointId(joints[-1])].translation)
    knee_list = [(robot.joint_q_index(k), robot.frame_id(feet[s])) for s, k in knees.items() if k]
    if "forward" in overrides:
        f = np.asarray(R_up @ np.r_[forward_of(overrides["forward"]), 0.0], float)
        forward = np.r_[f[:2] / np.linalg.norm(f[:2]), 0.0]
    else:
        forward, _cue = forward_direction(model, q0, lateral, knee_list, offsets)
    R_heading = heading_rotation(forward)  # world ← heading at q0: x forward, y to the left
    if (data.oMf[robot.frame_id(feet["left"])].translation
            - data.oMf[robot.frame_id(feet["right"])].translation) @ R_heading[:, 1] < 0 and not any(given.values()):
        feet = {"left": feet["right"], "right": feet["left"]}
        knees = {"left": knees["right"], "right": knees["left"]}

    legs: dict[str, LegSpec] = {}
    chains: list[LegChain] = []
    leg_joints: dict[str, list[str]] = {}
    for side in SIDES:
        over = leg_over.get(side, {})
        foot = feet[side]
        joints = leg_joints_of(side, foot)
        fid = robot.frame_id(foot)
        T_foot_sole, size = _sole(robot, side, foot, pts, data.oMf[fid], R_heading, over)
        hip = over.get("hip_frame", joints[0])
        _check_frame(robot, hip)
        legs[side] = LegSpec(side, tuple(joints), hip, foot, T_foot_sole, size)
        leg_joints[side] = joints
        knee = knees[side]
        kiq = robot.joint_q_index(knee) if knee else None
        chains.append(LegChain(
            iq=np.array([robot.joint_q_index(j) for j in joints]),
            iv=np.array([robot.joint_v_index(j) for j in joints]),
            foot_frame=fid, T_foot_sole=T_foot_sole, knee_iq=kiq,
            knee_start=knee_bend(model, q0, kiq, fid, forward) if kiq is not None else 0.0,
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
    # the other joints as in the self-collision matrix's default state (0, or mid-range when 0
    # is outside the limits: iCub's elbows), so that the standing robot is free under its matrix
    q_default = default_configuration(robot)
    in_legs = {j for js in leg_joints.values() for j in js}
    for j in robot.joint_names:
        if j not in in_legs:
            q[robot.joint_q_index(j)] = q_default[robot.joint_q_index(j)]
    for j, v in standing_over.items():
        if j not in robot.joint_names:
            raise FrameNotFound(j, robot.joint_names, "joint (in the overrides' standing)")
        i = robot.joint_names.index(j)
        lo, hi = float(robot.lower[i]), float(robot.upper[i])
        if not lo - 1e-9 <= float(v) <= hi + 1e-9:
            raise InvalidArgument(f"standing.{j} = {float(v):g} in the overrides is outside the joint's "
                                  f"limits [{lo:g}, {hi:g}]; give a value within them")
        q[robot.joint_q_index(j)] = float(v)
    q[7:][np.abs(q[7:]) < 1e-12] = 0.0  # round-off of the solve, not a pose
    # place the root: soles' midpoint at the origin on z = 0, the robot facing +x
    pin.framesForwardKinematics(model, data, q)
    soles = {s: data.oMf[robot.frame_id(legs[s].foot_frame)] * legs[s].T_foot_sole for s in SIDES}
    mid = (soles["left"].translation + soles["right"].translation) / 2
    mid[2] = min(soles[s].translation[2] for s in SIDES)
    T_world_root = pin.SE3(R_heading.T, -R_heading.T @ mid) * pin.SE3(R_up, np.zeros(3))
    q[:7] = pin.SE3ToXYZQUAT(T_world_root)
    pin.framesForwardKinematics(model, data, q)
    pts_std = link_points_world(model, data, robot.collision_model, robot.geometry_link())
    vis_std = link_points_world(model, data, robot.visual_model, robot.geometry_link(robot.visual_model))
    height = max(float(p[:, 2].max()) for p in [*pts_std.values(), *vis_std.values()])
    soles = {s: data.oMf[robot.frame_id(legs[s].foot_frame)] * legs[s].T_foot_sole for s in SIDES}
    foot_sep = float(np.linalg.norm((soles["left"].translation - soles["right"].translation)[:2]))

    # arms and head, sides seen in the heading frame
    pin.framesForwardKinematics(model, data, q0)
    link_y, link_z = {}, {}
    for lk in tree.children:
        if model.existFrame(lk):
            p = data.oMf[model.getFrameId(lk)].translation
            link_y[lk], link_z[lk] = float((R_heading.T @ p)[1]), float(p[2])
    half = 0.25 * abs((R_heading.T @ (T_sole0["left"].translation - T_sole0["right"].translation))[1])
    arms, head, limb_chains = find_limbs(tree, leg_joints, pelvis, link_y, half, link_z)
    arm_over = dict(overrides.get("arms", {}))
    arms = {s: tuple(arm_over.get(s, arms[s])) for s in SIDES}
    head = tuple(overrides.get("head", head))
    for j in [*arms["left"], *arms["right"], *head]:
        if j not in robot.joint_names:
            raise FrameNotFound(j, robot.joint_names, kind="joint")

    yaw_range = None
    for side in SIDES:
        yaw_j = [j for j in legs[side].joints if abs(joint_axis_world(robot, data, j)[2]) > 0.9
                 and robot.description.joints[j].type in ("revolute", "continuous")]
        if not yaw_j:
            yaw_range = None
            break
        if side == "left":
            i = robot.joint_names.index(yaw_j[0])
            sign = np.sign(joint_axis_world(robot, data, yaw_j[0])[2])
            lo, hi = robot.lower[i] * sign, robot.upper[i] * sign
            yaw_range = (float(min(lo, hi)), float(max(lo, hi)))
    tilts = []
    for side, sign in zip(SIDES, (1.0, -1.0), strict=True):
        js = [j for j in legs[side].joints if robot.description.joints[j].type in ("revolute", "continuous")]
        iq = [robot.joint_q_index(j) for j in js]
        tilts.append(lateral_tilt_of([joint_axis_world(robot, data, j) for j in js], list(model.lowerPositionLimit[iq]),
                                     list(model.upperPositionLimit[iq]), list(q[iq]), R_heading[:, 0], sign))
    lean = (min(t[0] for t in tilts), min(t[1] for t in tilts))
    tilt: tuple[float, float] | None = lean
    if min(lean) < 1e-6 and not all(_rolls_with_the_pelvis(robot, legs[s], pelvis) for s in SIDES):
        tilt = None  # a leg the walk does not trade the pelvis for: the limits from its length only
    limits = step_limits_for(leg_length, foot_sep, min(legs[s].sole_size[1] for s in SIDES), yaw_range,
                             lateral_tilt=tilt)
    foot_sep = walking_separation(foot_sep, tilt)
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
