"""Propagators: RK4 against closed forms, MuJoCo's batched rollout against its own stepping."""

from __future__ import annotations

import mujoco
import numpy as np
import pinocchio as pin
import pytest

from passo.planning.control import (
    ODEPropagator,
    PhaseSpace,
    RealVectorControlSpace,
    double_integrator,
    rk4_step,
)
from passo.planning.control.car import car_dynamics, car_setup
from passo.planning.control.problem import ControlProblem
from passo.planning.control.problems import limb_setup
from passo.planning.spaces import RealVectorSpace


def test_rk4_is_exact_on_a_double_integrator() -> None:
    sp = PhaseSpace(RealVectorSpace([-10.0, -10.0], [10.0, 10.0]), 5.0)
    cs = RealVectorControlSpace([-2.0, -2.0], [2.0, 2.0], "acceleration")
    prop = ODEPropagator(sp, cs, double_integrator(2), 0.1, substeps=3)
    rng = np.random.default_rng(1)
    x0 = np.concatenate([rng.uniform(-1, 1, (5, 2)), rng.uniform(-1, 1, (5, 2))], axis=1)
    u = cs.sample_uniform(rng, 5)
    traj = prop.propagate(x0, u, 7)
    t = 0.1 * np.arange(1, 8)[None, :, None]
    q = x0[:, None, :2] + x0[:, None, 2:] * t + 0.5 * u[:, None, :] * t**2
    v = x0[:, None, 2:] + u[:, None, :] * t
    np.testing.assert_allclose(traj, np.concatenate([q, v], axis=2), atol=1e-12)


def test_rk4_matches_a_fine_reference_on_the_car() -> None:
    car = car_setup()
    x0 = np.array([[0.5, 0.5, 0.3, 0.8, -0.6]])
    u = np.array([[0.7, 2.0]])
    coarse = car.propagator.propagate(x0, u, 10)[0, -1]
    x = x0.copy()
    for _ in range(10000):  # 1 s at 0.1 ms: the reference solution
        x = rk4_step(car_dynamics, x, u, 1e-4)
    assert np.max(np.abs(coarse - x[0])) < 1e-4


def test_batched_rows_equal_one_row_at_a_time() -> None:
    car = car_setup()
    rng = np.random.default_rng(2)
    x0 = car.space.sample_uniform(rng, 6)
    u = car.control_space.sample_uniform(rng, 6)
    batch = car.propagator.propagate(x0, u, 4)
    for i in range(6):
        assert np.array_equal(batch[i, -1], car.propagator.propagate_one(x0[i], u[i], 4))


@pytest.fixture(scope="module")
def arm():  # type: ignore[no-untyped-def]
    from passo.planning.control.problems import ARM_GROUP, ARM_TORQUE

    return limb_setup("passo-mini", ARM_GROUP, ARM_TORQUE)


def test_mujoco_rollout_equals_mj_step_exactly(arm) -> None:  # type: ignore[no-untyped-def]
    prop = arm.propagator
    rng = np.random.default_rng(3)
    x0 = np.concatenate([rng.uniform(-1.0, 0.0, (5, 2)), rng.uniform(-2, 2, (5, 2))], axis=1)
    u = arm.control_space.sample_uniform(rng, 5)
    traj = prop.propagate(x0, u, 6)
    for i in range(5):
        assert np.array_equal(traj[i], prop.step_mujoco(x0[i], u[i], 6))
    # and the rollout's every MuJoCo step is mj_step's
    m = prop.model
    d = mujoco.MjData(m)
    d.qpos[prop.limb.qpos_adr], d.qvel[prop.limb.dof_adr] = x0[0, :2], x0[0, 2:]
    d.ctrl[:] = u[0]
    for k in range(prop.substeps * 6):
        mujoco.mj_step(m, d)
        assert np.array_equal(prop.fine[0, k], np.concatenate([d.qpos[prop.limb.qpos_adr],
                                                               d.qvel[prop.limb.dof_adr]]))


def test_limb_model_holds_the_stance(arm) -> None:  # type: ignore[no-untyped-def]
    """The welded robot is where pinocchio puts the standing robot, and MuJoCo's gravity
    torque at a pose is pinocchio's on the same group joints."""
    robot = arm.robot
    m = arm.model.model
    d = mujoco.MjData(m)
    q = arm.limb.q_fixed.copy()
    q_group = np.array([-1.2, -0.4])
    q[[robot.joint_q_index(j) for j in arm.joint_names]] = q_group
    d.qpos[arm.model.qpos_adr] = q_group
    mujoco.mj_forward(m, d)
    pd = robot.new_data()
    pin.framesForwardKinematics(robot.model, pd, q)
    for name in ("l_forearm", "l_shoulder"):  # the moving bodies (welded ones are fused)
        b = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, name)
        assert b > 0
        np.testing.assert_allclose(d.xpos[b], pd.oMf[robot.frame_id(name)].translation, atol=1e-9)
    g = pin.computeGeneralizedGravity(robot.model, pd, q)
    dof = [robot.model.joints[robot.model.getJointId(j)].idx_v for j in arm.joint_names]
    np.testing.assert_allclose(d.qfrc_bias[arm.model.dof_adr], g[dof], atol=1e-6)


def test_acceleration_control_follows_its_command(arm) -> None:  # type: ignore[no-untyped-def]
    from passo.planning.control.mujoco_propagator import MuJoCoPropagator

    cs = RealVectorControlSpace([-30.0, -30.0], [30.0, 30.0], "acceleration")
    prop = MuJoCoPropagator(arm.model, arm.space, cs, 0.02)
    x0 = np.array([[-0.3, -0.2, 0.0, 0.0]])
    u = np.array([[0.4, -0.5]])
    traj = prop.propagate(x0, u, 5)[0]
    np.testing.assert_allclose(traj[-1, 2:], u[0] * 0.1, atol=2e-3)
    big = prop.propagate(x0, np.array([[30.0, 30.0]]), 5)[0]
    assert np.isnan(big[-1]).all()  # 30 rad/s² asks more torque than the 0.07 N m motor has


def test_propagate_while_valid_cuts_at_the_velocity_limit() -> None:
    car = car_setup()
    p = ControlProblem(car.propagator, None, [2.0, 3.0, 0.0, 0.0, 0.0],
                       __import__("passo.planning.control.goal", fromlist=["GoalRegion"])
                       .GoalRegion(car.space, [3.0, 3.0, 0.0], 0.1), max_steps=30)
    traj, valid = p.propagate_while_valid(p.start[None], np.array([[1.0, 0.0]]), np.array([30]))
    # v = a t reaches the 1 m/s limit after 1 s = 10 steps
    assert valid[0] == 10 and traj[0, 9, 3] <= 1.0 + 1e-9 < traj[0, 10, 3]


@pytest.mark.parametrize("robot_name", ["passo-mini", "robovie-x"])
def test_welded_model_of_each_builtin_robot_matches_pinocchio(robot_name: str) -> None:
    """Every built-in robot's right arm in MuJoCo, the rest welded at the standing pose:
    the arm's bodies where pinocchio puts them and MuJoCo's rollout equal to mj_step."""
    from passo.planning.control.mujoco_limb import build_limb_model
    from passo.planning.control.mujoco_propagator import MuJoCoPropagator
    from passo.planning.limb_setup import group_joints, group_space
    from passo.robot import load_robot

    robot = load_robot(robot_name)
    joints = group_joints(robot, "right_arm")
    q = robot.q_from((0.3, -0.2, 0.4))
    lm = build_limb_model(robot, joints, q, 0.5)
    m = lm.model
    assert m.nq == m.nv == m.nu == len(joints)
    d = mujoco.MjData(m)
    d.qpos[lm.qpos_adr] = q[[robot.joint_q_index(j) for j in joints]]
    mujoco.mj_forward(m, d)
    pd = robot.new_data()
    pin.framesForwardKinematics(robot.model, pd, q)
    for b in range(1, m.nbody):
        name = mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_BODY, b)
        np.testing.assert_allclose(d.xpos[b], pd.oMf[robot.frame_id(name)].translation, atol=1e-9)
    sp = PhaseSpace(group_space(robot, joints), 6.0)
    cs = RealVectorControlSpace([-0.5] * len(joints), [0.5] * len(joints))
    prop = MuJoCoPropagator(lm, sp, cs, 0.02)
    x0 = np.concatenate([sp.q(d.qpos[lm.qpos_adr][None]), np.zeros((1, len(joints)))], axis=1)
    u = cs.sample_uniform(np.random.default_rng(0), 1)
    assert np.array_equal(prop.propagate(x0, u, 3)[0], prop.step_mujoco(x0[0], u[0], 3))
