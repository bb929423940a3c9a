"""FK, world-aligned Jacobians (vs finite differences) and link twists."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from tests.kinematics.bipeds import random_q

from passo.errors import FrameNotFound, InvalidArgument
from passo.kinematics import (
    base_twist_to_v,
    frame_jacobian,
    frame_pose,
    frame_poses,
    frame_velocity,
    link_twists,
)


def _fd_jacobian(model: pin.Model, q: np.ndarray, frame: str, eps: float = 1e-6) -> np.ndarray:
    """Central finite differences of the frame pose along every velocity coordinate."""
    J = np.zeros((6, model.nv))
    for i in range(model.nv):
        dv = np.zeros(model.nv)
        dv[i] = eps
        Tp = frame_pose(model, pin.integrate(model, q, dv), frame)
        Tm = frame_pose(model, pin.integrate(model, q, -dv), frame)
        J[:3, i] = (Tp.translation - Tm.translation) / (2 * eps)
        J[3:, i] = pin.log3(Tp.rotation @ Tm.rotation.T) / (2 * eps)
    return J


@settings(max_examples=8, deadline=None)
@given(seed=st.integers(0, 2**31 - 1))
def test_jacobian_matches_finite_differences(any_robot, seed):
    model = any_robot.model
    rng = np.random.default_rng(seed)
    q = random_q(model, rng)
    for leg in any_robot.humanoid.legs.values():
        J = frame_jacobian(any_robot, q, leg.foot_frame)
        assert J.shape == (6, model.nv)
        np.testing.assert_allclose(J, _fd_jacobian(model, q, leg.foot_frame), atol=1e-6)


def test_frame_pose_matches_the_link_chain(biped6):
    """The foot pose is the product of the joint placements along the chain (independent FK)."""
    model = biped6.model
    q = random_q(model, np.random.default_rng(3))
    leg = biped6.humanoid.legs["left"]
    fid = model.getFrameId(leg.foot_frame)
    jid = model.frames[fid].parentJoint
    T = pin.SE3.Identity()
    data = model.createData()
    for j in model.supports[jid].tolist()[1:]:
        jd = model.joints[j].createData()
        model.joints[j].calc(jd, q)
        T = T * model.jointPlacements[j] * jd.M
    T = T * model.frames[fid].placement
    np.testing.assert_allclose(
        frame_pose(biped6, q, leg.foot_frame).homogeneous, T.homogeneous, atol=1e-12
    )
    poses = frame_poses(biped6, q, data=data)
    np.testing.assert_allclose(poses[leg.foot_frame].homogeneous, T.homogeneous, atol=1e-12)


def test_twist_is_jacobian_times_v(any_robot):
    model = any_robot.model
    rng = np.random.default_rng(5)
    q = random_q(model, rng)
    v = rng.normal(size=model.nv)
    twists = link_twists(any_robot, q, v)
    for leg in any_robot.humanoid.legs.values():
        tw = frame_velocity(any_robot, q, v, leg.foot_frame)
        np.testing.assert_allclose(tw, frame_jacobian(any_robot, q, leg.foot_frame) @ v, atol=1e-10)
        body = model.frames[model.getFrameId(leg.foot_frame)]
        if body.type == pin.FrameType.BODY:
            np.testing.assert_allclose(twists[leg.foot_frame], tw, atol=1e-10)


def test_base_twist_to_v_moves_the_base_as_asked(mini):
    rng = np.random.default_rng(1)
    q = random_q(mini.model, rng)
    tw = rng.normal(size=6)
    v = np.zeros(mini.model.nv)
    v[:6] = base_twist_to_v(q, tw)
    root = mini.model.frames[2].name  # the root link's body frame (after universe and root_joint)
    np.testing.assert_allclose(frame_velocity(mini, q, v, root), tw, atol=1e-12)


def test_bad_inputs_are_reported(mini):
    q = mini.q_standing
    with pytest.raises(FrameNotFound, match="not found"):
        frame_pose(mini, q, "no_such_frame")
    with pytest.raises(InvalidArgument, match="nq"):
        frame_jacobian(mini, q[:-1], "l_foot")
    with pytest.raises(InvalidArgument, match="NaN"):
        frame_pose(mini, np.full(mini.model.nq, np.nan), "l_foot")
    with pytest.raises(InvalidArgument, match="Robot"):
        frame_pose("mini", q, "l_foot")
