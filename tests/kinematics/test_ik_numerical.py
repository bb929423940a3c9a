"""Kajita's numerical IK: convergence to err < 1e-6, several targets, limits, unreachable targets."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from tests.kinematics.bipeds import random_q

from passo.errors import FrameNotFound, InvalidArgument
from passo.kinematics import (
    ComTarget,
    FrameTarget,
    IKOptions,
    com,
    frame_jacobian,
    frame_pose,
    solve_ik,
)


def _perturbed_leg(robot, side, rng, scale=0.3):
    model = robot.model
    q0 = pin.neutral(model)
    leg = robot.humanoid.legs[side]
    q = q0.copy()
    for j in leg.joints:
        i = model.joints[model.getJointId(j)].idx_q
        lo, hi = model.lowerPositionLimit[i], model.upperPositionLimit[i]
        mid = 0.5 * (lo + hi)
        q0[i] = mid
        q[i] = np.clip(mid + rng.uniform(-scale, scale), lo, hi)
    return q0, q, leg


@pytest.mark.parametrize("method", ["newton", "dls"])
def test_single_foot_target_converges(any_robot, method):
    rng = np.random.default_rng(0)
    for side in ("left", "right"):
        q0, q_true, leg = _perturbed_leg(any_robot, side, rng)
        T = frame_pose(any_robot, q_true, leg.foot_frame)
        res = solve_ik(
            any_robot,
            q0,
            FrameTarget(leg.foot_frame, T),
            joints=leg.joints,
            options=IKOptions(method=method),
        )
        assert res.success, res.message
        assert res.residual < 1e-6
        T_reached = frame_pose(any_robot, res.q, leg.foot_frame)
        assert np.linalg.norm(T_reached.translation - T.translation) < 1e-6
        assert np.linalg.norm(pin.log3(T_reached.rotation.T @ T.rotation)) < 1e-6


def test_kajita_step_factor_converges_slower_but_converges(mini):
    rng = np.random.default_rng(1)
    q0, q_true, leg = _perturbed_leg(mini, "left", rng)
    target = FrameTarget(leg.foot_frame, frame_pose(mini, q_true, leg.foot_frame))
    full = solve_ik(mini, q0, target, joints=leg.joints)
    half = solve_ik(mini, q0, target, joints=leg.joints, options=IKOptions(step=0.5))
    assert full.success and half.success
    assert half.iterations > full.iterations


def test_whole_body_feet_and_com(any_robot):
    """Both feet fixed, the CoM shifted: floating base and every leg joint move together."""
    model = any_robot.model
    rng = np.random.default_rng(2)
    _, q_legs, _ = _perturbed_leg(any_robot, "left", rng, scale=0.15)
    _, q_r, leg_r = _perturbed_leg(any_robot, "right", rng, scale=0.15)
    for j in leg_r.joints:
        i = model.joints[model.getJointId(j)].idx_q
        q_legs[i] = q_r[i]
    feet = [
        FrameTarget(leg.foot_frame, frame_pose(any_robot, q_legs, leg.foot_frame))
        for leg in any_robot.humanoid.legs.values()
    ]
    c_ref = com(any_robot, q_legs) + np.array([0.005, -0.003, -0.002])
    joints = [j for leg in any_robot.humanoid.legs.values() for j in leg.joints]
    res = solve_ik(
        any_robot,
        q_legs,
        [*feet, ComTarget(c_ref)],
        joints=joints,
        free_base=True,
        options=IKOptions(method="dls"),
    )
    assert res.success, res.message
    np.testing.assert_allclose(com(any_robot, res.q), c_ref, atol=1e-6)
    for t in feet:
        np.testing.assert_allclose(
            frame_pose(any_robot, res.q, t.frame).translation, t.pose.translation, atol=1e-6
        )


def test_unreachable_target_is_reported_not_clamped(any_robot):
    model = any_robot.model
    leg = any_robot.humanoid.legs["left"]
    q0 = pin.neutral(model)
    T = frame_pose(any_robot, q0, leg.foot_frame)
    far = pin.SE3(T.rotation, T.translation + np.array([0.0, 0.0, -1.0]))
    res = solve_ik(
        any_robot,
        q0,
        FrameTarget(leg.foot_frame, far),
        joints=leg.joints,
        options=IKOptions(max_iterations=40),
    )
    assert not res.success
    assert res.residual > 0.5
    assert "did not converge" in res.message


def test_joint_limits_are_respected(biped6):
    model = biped6.model
    leg = biped6.humanoid.legs["left"]
    q = random_q(model, np.random.default_rng(4))
    knee = model.joints[model.getJointId(leg.joints[3])].idx_q
    q_out = q.copy()
    q_out[knee] = -0.6  # beyond the knee's lower limit 0: a pose the leg may not take
    target = FrameTarget(leg.foot_frame, frame_pose(biped6, q_out, leg.foot_frame))
    res = solve_ik(biped6, q, target, joints=leg.joints, options=IKOptions(max_iterations=60))
    lo, hi = model.lowerPositionLimit, model.upperPositionLimit
    assert np.all(res.q[7:] >= lo[7:] - 1e-12) and np.all(res.q[7:] <= hi[7:] + 1e-12)
    if res.success:  # another branch inside the limits reaches it
        assert res.q[knee] >= 0.0
    free = solve_ik(biped6, q, target, joints=leg.joints, options=IKOptions(respect_limits=False))
    assert free.success


def test_position_only_target(mini):
    leg = mini.humanoid.legs["left"]
    q0 = mini.q_standing
    p = frame_pose(mini, q0, leg.foot_frame).translation + np.array([0.03, 0.01, 0.02])
    res = solve_ik(mini, q0, FrameTarget(leg.foot_frame, p), joints=leg.joints)
    assert res.success
    np.testing.assert_allclose(frame_pose(mini, res.q, leg.foot_frame).translation, p, atol=1e-6)


def test_bad_inputs(mini):
    q0 = mini.q_standing
    with pytest.raises(InvalidArgument, match="at least one target"):
        solve_ik(mini, q0, [])
    with pytest.raises(FrameNotFound):
        solve_ik(mini, q0, FrameTarget("nope", np.zeros(3)))
    with pytest.raises(FrameNotFound, match="joint"):
        solve_ik(mini, q0, FrameTarget("l_foot", np.zeros(3)), joints=["nope"])
    with pytest.raises(InvalidArgument, match="step"):
        IKOptions(step=0.0)
    with pytest.raises(InvalidArgument, match="method"):
        IKOptions(method="magic")
    with pytest.raises(InvalidArgument, match="position"):
        FrameTarget("l_foot", np.zeros(2))
    with pytest.raises(InvalidArgument, match="axes"):
        ComTarget(np.zeros(3), axes=(3,))


@pytest.mark.parametrize("method", ["newton", "dls"])
def test_singular_start_and_singular_target(mini, method):
    """From the stretched leg (a singular Jacobian) to a bent pose, and back to the stretch."""
    model = mini.model
    leg = mini.humanoid.legs["left"]
    straight = pin.neutral(model)
    idx = [model.joints[model.getJointId(j)].idx_v for j in leg.joints]
    assert np.linalg.svd(frame_jacobian(mini, straight, leg.foot_frame)[:, idx])[1][-1] < 1e-12
    bent = straight.copy()
    for j, v in zip(leg.joints, [0.1, 0.05, -0.3, 0.6, -0.3, -0.05]):
        bent[model.joints[model.getJointId(j)].idx_q] = v
    opts = IKOptions(method=method)
    for start, goal in ((straight, bent), (bent, straight)):
        target = FrameTarget(leg.foot_frame, frame_pose(mini, goal, leg.foot_frame))
        res = solve_ik(mini, start, target, joints=leg.joints, options=opts)
        assert res.success, res.message
