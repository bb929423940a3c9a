"""Whole-body walks on both built-in robots with both generators: balance, feet, continuity."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from passo.errors import WalkingError
from passo.walking import WalkingParams, WholeBodyIK, check_limits, check_zmp, generate

from .conftest import walk_footsteps

CASES = [(r, g) for r in ("robovie-x", "passo-mini") for g in ("lipm", "preview")]


@pytest.mark.parametrize("case", CASES, ids=[f"{r}-{g}" for r, g in CASES])
def test_multibody_zmp_inside_support_polygon_with_5mm_at_every_tick(walks, case) -> None:
    robot, plan, res = walks[case]
    zc = check_zmp(robot, plan, res.q, required=0.005)
    assert zc.fraction_outside == 0.0
    assert zc.min_margin >= 0.005, f"min margin {zc.min_margin * 1000:.1f} mm"


@pytest.mark.parametrize("case", CASES, ids=[f"{r}-{g}" for r, g in CASES])
def test_feet_reach_their_planned_poses_within_1mm(walks, case) -> None:
    robot, plan, res = walks[case]
    model, data = robot.model, robot.model.createData()
    for i in range(0, len(plan), 7):
        pin.framesForwardKinematics(model, data, res.q[i])
        for side, leg in robot.humanoid.legs.items():
            T = data.oMf[model.getFrameId(leg.foot_frame)] * leg.T_foot_sole
            x, y, z, yaw = plan.feet[side][i]
            assert np.linalg.norm(T.translation - [x, y, z]) < 1e-3
            assert T.rotation[:, 2] @ [0.0, 0.0, 1.0] > np.cos(1e-3)  # sole flat
            assert abs(np.arctan2(T.rotation[1, 0], T.rotation[0, 0]) - np.arctan2(np.sin(yaw), np.cos(yaw))) < 1e-3


@pytest.mark.parametrize("case", CASES, ids=[f"{r}-{g}" for r, g in CASES])
def test_full_model_com_follows_the_plan(walks, case) -> None:
    robot, plan, res = walks[case]
    data = robot.model.createData()
    for i in range(0, len(plan), 11):
        c = pin.centerOfMass(robot.model, data, res.q[i])
        assert np.linalg.norm(c - plan.com[i]) < 1e-4


@pytest.mark.parametrize("case", CASES, ids=[f"{r}-{g}" for r, g in CASES])
def test_joints_continuous_and_within_limits(walks, case) -> None:
    robot, plan, res = walks[case]
    traj = res.trajectory
    lc = check_limits(robot, traj.positions, traj.joint_names, plan.dt)
    assert lc.position_ok
    assert lc.velocity_ratio <= 1.0, f"{lc.worst_joint} at {lc.velocity_ratio:.2f} × its velocity limit"
    assert traj.joint_names == list(robot.joint_names)
    assert np.all(np.diff(traj.time) > 0)
    # arms and head hold their nominal angles: standing, the arms rolled clear of the legs
    q_nom = WholeBodyIK.nominal_configuration(robot)
    held = [j for j in (*sum(robot.humanoid.arms.values(), ()), *robot.humanoid.head)]
    for j in held:
        assert np.allclose(traj.column(j), q_nom[robot.joint_q_index(j)], atol=1e-12)


def test_step_the_leg_cannot_reach_is_named(robots) -> None:
    robot = robots["passo-mini"]
    spec = robot.humanoid
    steps = walk_footsteps(3, 0.8 * spec.step_limits.max_forward, spec.foot_separation)
    steps[3] = dict(steps[3], x=steps[3]["x"] + 0.3)  # far beyond the leg
    wb = WholeBodyIK(robot)
    plan = generate(steps, spec, WalkingParams(), com_height=wb.default_com_height())
    with pytest.raises(WalkingError, match=r"step 3 \(left foot to x=0\.4"):
        wb.solve(plan)


def test_thesis_walk_without_double_support_keeps_the_multibody_zmp_inside(robots) -> None:
    robot = robots["passo-mini"]
    spec = robot.humanoid
    params = WalkingParams(generator="lipm", double_support=0.0, single_support=0.6)
    wb = WholeBodyIK(robot, params)
    steps = walk_footsteps(4, 0.8 * spec.step_limits.max_forward, spec.foot_separation, 0.1)
    plan = generate(steps, spec, params, com_height=wb.default_com_height())
    zc = check_zmp(robot, plan, wb.solve(plan).q)
    assert zc.fraction_outside == 0.0 and zc.min_margin >= 0.005


def test_steps_up_keep_balance_and_continuity(robots) -> None:
    robot = robots["passo-mini"]
    spec = robot.humanoid
    steps = walk_footsteps(6, 0.06, spec.foot_separation)
    for f in steps:  # a stair of 2 cm treads every 12 cm
        f["z"] = 0.02 * round(f["x"] / 0.12)
    params = WalkingParams(single_support=0.7)
    wb = WholeBodyIK(robot, params)
    plan = generate(steps, spec, params, com_height=wb.default_com_height())
    assert np.all(np.abs(np.diff(plan.com[:, 2])) < 1e-3)  # the CoM rises smoothly
    body = wb.solve(plan)
    zc = check_zmp(robot, plan, body.q)
    assert zc.fraction_outside == 0.0 and zc.min_margin >= 0.005
    assert check_limits(robot, body.trajectory.positions, body.trajectory.joint_names, plan.dt).position_ok
    assert plan.feet["left"][-1][2] == pytest.approx(steps[-1]["z"] if steps[-1]["side"] == "left" else steps[-2]["z"])


@pytest.mark.parametrize("name", ["robovie-x", "passo-mini"])
def test_nominal_arms_are_clear_of_the_legs(robots, name) -> None:
    """Independent check: the exact distances of the full self-collision checker, arm links × leg links."""
    from passo.collision import RobotCollisionChecker
    from passo.walking.whole_body import ARM_CLEARANCE

    robot = robots[name]
    model = robot.model
    q = WholeBodyIK.nominal_configuration(robot)
    def links(joint: str) -> set[str]:
        sub = set(model.subtrees[model.getJointId(joint)])
        return {f.name for f in model.frames if f.parentJoint in sub}
    h = robot.humanoid
    arm = set().union(*(links(js[0]) for js in h.arms.values() if js))
    leg = set().union(*(links(lg.joints[0]) for lg in h.legs.values()))
    pairs = [p for p in RobotCollisionChecker(robot, acm=[]).distance(q).pairs
             if (p.link_a in arm and p.link_b in leg) or (p.link_a in leg and p.link_b in arm)]
    if pairs:
        assert min(p.distance for p in pairs) >= ARM_CLEARANCE - 1e-6
    # only the arms moved, and the legs, root and head are as standing
    others = [robot.joint_q_index(j) for j in robot.joint_names if j not in sum(h.arms.values(), ())]
    assert np.array_equal(q[others], robot.q_standing[others]) and np.array_equal(q[:7], robot.q_standing[:7])


def test_height_preference_lowers_a_stretched_leg_and_raises_a_bent_one(robots) -> None:
    """A leg asked to reach too far gets closer with the pelvis lower; a leg asked to crouch
    past its knee's limit gets closer with the pelvis higher."""
    robot = robots["passo-mini"]
    spec = robot.humanoid
    wb = WholeBodyIK(robot, WalkingParams())
    steps = walk_footsteps(3, 0.8 * spec.step_limits.max_forward, spec.foot_separation)
    stand_h = wb.default_com_height() + wb.params.com_drop * spec.leg_length
    for z_c, want in ((stand_h + 0.2 * spec.leg_length, -1.0), (0.25 * spec.leg_length, 1.0)):
        plan = generate(steps, spec, WalkingParams(), com_height=z_c)
        try:
            wb.solve(plan)
        except WalkingError:  # unreachable, as meant: _last_p holds the pelvis of that solve
            pass
        tick = len(plan) // 2
        for side in ("left", "right"):
            assert wb.height_preference(plan, tick, side) == want, (z_c, side)


def test_negative_step_lower_raises_the_com_during_that_step(robots) -> None:
    spec = robots["passo-mini"].humanoid
    steps = walk_footsteps(4, 0.5 * spec.step_limits.max_forward, spec.foot_separation)
    base = generate(steps, spec, WalkingParams(), com_height=0.2)
    raised = generate(steps, spec, WalkingParams(), com_height=0.2, step_lower={3: -0.01})
    single = next(ph for ph in raised.phase_list if ph.kind == "single" and ph.step == 3)
    mid = int(np.searchsorted(raised.time, 0.5 * (single.t0 + single.t1)))
    assert raised.com[mid, 2] - base.com[mid, 2] == pytest.approx(0.01, abs=1e-3)
    assert np.all(raised.com[:, 2] >= base.com[:, 2] - 1e-9)
    assert raised.com[0, 2] == pytest.approx(base.com[0, 2]) and raised.com[-1, 2] == pytest.approx(base.com[-1, 2])
