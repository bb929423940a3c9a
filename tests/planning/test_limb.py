"""Humanoid limb motions: an arm reaching around a box, every planner, exact re-check."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from passo.collision import RobotCollisionChecker, WorldGeometry
from passo.errors import GoalInCollision, OutOfBounds, StartInCollision, UnknownName
from passo.planning import MotionValidator, PlannerStatus, planner_names
from passo.planning.limb import LimbOptions, LimbSetup, group_joints, plan_limb_motion

START = np.array([0.0, 0.25, -0.2])
GOAL = np.array([-2.2, 0.25, -0.6])


@pytest.fixture(scope="session")
def robot():
    from passo.robot import load_robot

    return load_robot("passo-mini")


@pytest.fixture(scope="session")
def acm(robot):
    return robot.self_collision_matrix(samples=2000)


@pytest.fixture(scope="session")
def box_world(robot) -> WorldGeometry:
    """A box where the arm's straight-line motion from START to GOAL would pass."""
    joints = group_joints(robot, "left_arm")
    mid = 0.5 * (START + GOAL)
    d = robot.new_data()
    pin.framesForwardKinematics(robot.model, d, robot.q_from((0, 0, 0), dict(zip(joints, mid))))
    p = d.oMf[robot.frame_id("l_forearm")].translation
    return WorldGeometry.from_boxes(np.array([[p[0] + 0.03, p[1], p[2], 0.06, 0.16, 0.03]]), 0.01)


@pytest.fixture(scope="session")
def setup(robot, box_world, acm) -> LimbSetup:
    return LimbSetup(robot, box_world, "left_arm", acm=acm)


def test_straight_line_is_blocked(setup: LimbSetup) -> None:
    v = MotionValidator(setup.space, setup.valid_exact_no_margin)
    assert v.states_valid(np.stack([START, GOAL])).all()
    assert not v.motion_valid(START, GOAL)


@pytest.mark.parametrize("name", planner_names())
def test_arm_reaches_around_the_box(name: str, setup: LimbSetup, robot, box_world, acm) -> None:
    plan = plan_limb_motion(setup, START, GOAL, LimbOptions(planner=name, time_limit=10.0), rng=1)
    assert plan.status is PlannerStatus.EXACT, plan.result.status
    assert plan.exact_valid and plan.path is not None
    # an independent exact check: a fresh checker, no margin, 10× finer motions
    fresh = RobotCollisionChecker(robot, box_world, acm, floor_z=0.0)
    q_of = setup.to_q

    def exact(states: np.ndarray) -> np.ndarray:
        return np.array([fresh.is_free(q) for q in q_of(states)])

    v = MotionValidator(setup.space, exact, resolution=0.001, first_chunk=None)
    assert v.path_valid(plan.path)
    assert np.allclose(plan.path[0], START) and np.allclose(plan.path[-1], GOAL)
    tr = plan.trajectory
    assert tr is not None
    assert np.allclose(tr.reorder(robot.joint_names)[-1][[robot.joint_names.index(j) for j in setup.joint_names]], GOAL)
    assert set(tr.joint_names) == set(robot.joint_names)
    vel = np.abs(np.diff(tr.positions[:, :3], axis=0) / np.diff(tr.time)[:, None])
    assert np.all(vel <= setup.velocity_limit * 1.001 + 1e-9)


def test_path_json_holds_everything_to_recheck(setup: LimbSetup, robot) -> None:
    plan = plan_limb_motion(setup, START, GOAL, LimbOptions(time_limit=5.0), rng=2)
    d = plan.to_dict()
    assert set(d) == {"status", "planner", "group", "joint_names", "path", "base_pose",
                      "fixed_joints", "time_s", "length"}
    assert d["status"] == "exact" and d["joint_names"] == setup.joint_names
    q = robot.q_from(d["base_pose"], {**d["fixed_joints"], **dict(zip(d["joint_names"], d["path"][0]))})
    assert np.allclose(q, setup.to_q(np.array(d["path"][0]))[0])


def test_bad_inputs(robot, box_world, acm, setup: LimbSetup) -> None:
    with pytest.raises(UnknownName, match="left_arm"):
        LimbSetup(robot, box_world, "tentacle", acm=acm)
    with pytest.raises(OutOfBounds, match="l_shoulder_roll"):
        setup.problem([0.0, 3.5, 0.0], GOAL)
    # the arm inside the box
    joints = setup.joint_names
    mid = 0.5 * (START + GOAL)
    assert not setup.valid_exact_no_margin(mid[None])[0]
    with pytest.raises(StartInCollision, match="world"):
        setup.problem(mid, GOAL)
    with pytest.raises(GoalInCollision):
        setup.problem(START, mid)
    with pytest.raises(Exception, match="3 joint values"):
        setup.problem([0.0, 0.0], GOAL)
    assert len(joints) == 3
