"""Loading the built-in robots: joints, limits, standing configuration."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from passo.robot import Robot


def test_robovie_has_the_thesis_joints(robovie: Robot) -> None:
    assert len(robovie.joint_names) == 17
    assert robovie.model.nq == 7 + 17
    assert abs(robovie.humanoid.mass - 1.3) < 0.05
    assert 0.32 < robovie.humanoid.height < 0.36
    assert not robovie.humanoid.step_limits.has_yaw
    assert all(len(leg.joints) == 5 for leg in robovie.humanoid.legs.values())


def test_mini_has_six_dof_legs_and_turns(mini: Robot) -> None:
    assert all(len(leg.joints) == 6 for leg in mini.humanoid.legs.values())
    assert mini.humanoid.step_limits.has_yaw
    assert mini.humanoid.step_limits.max_turn_out > 0


def test_limits_on_every_joint(builtin_robot: Robot) -> None:
    r = builtin_robot
    n = len(r.joint_names)
    for arr in (r.lower, r.upper, r.velocity_limit, r.effort_limit):
        assert arr.shape == (n,) and np.all(np.isfinite(arr))
    assert np.all(r.lower < r.upper)
    assert np.all(r.velocity_limit > 0) and np.all(r.effort_limit > 0)


def test_standing_feet_flat_on_floor_com_over_feet(builtin_robot: Robot) -> None:
    r = builtin_robot
    h = r.humanoid
    data = r.new_data()
    q = r.q_standing
    pin.framesForwardKinematics(r.model, data, q)
    centres = []
    for leg in h.legs.values():
        T = data.oMf[r.frame_id(leg.foot_frame)] * leg.T_foot_sole
        assert abs(T.translation[2]) < 1e-6  # on the floor
        assert np.allclose(T.rotation, np.eye(3), atol=1e-5)  # flat
        centres.append(T.translation)
    mid = np.mean(centres, axis=0)
    assert np.allclose(mid[:2], 0.0, atol=1e-6)
    com = pin.centerOfMass(r.model, data, q)
    assert abs(com[0] - mid[0]) < 2e-3 and abs(com[1]) < 1e-6
    knees_bent = [abs(v) > 0.2 for v in h.standing.values()]
    assert any(knees_bent)
    assert np.all(r.joints_vector(q) >= r.lower - 1e-12) and np.all(r.joints_vector(q) <= r.upper + 1e-12)


def test_left_is_plus_y(builtin_robot: Robot) -> None:
    r = builtin_robot
    data = r.new_data()
    pin.framesForwardKinematics(r.model, data, r.q_standing)
    yl = data.oMf[r.frame_id(r.humanoid.legs["left"].foot_frame)].translation[1]
    yr = data.oMf[r.frame_id(r.humanoid.legs["right"].foot_frame)].translation[1]
    assert yl > 0 > yr


def test_q_from_places_the_stance(robovie: Robot) -> None:
    q = robovie.q_from((1.0, 2.0, np.pi / 2))
    data = robovie.new_data()
    pin.framesForwardKinematics(robovie.model, data, q)
    soles = [data.oMf[robovie.frame_id(leg.foot_frame)] * leg.T_foot_sole for leg in robovie.humanoid.legs.values()]
    mid = np.mean([s.translation for s in soles], axis=0)
    assert np.allclose(mid, [1.0, 2.0, 0.0], atol=1e-9)
    # left foot is at +y of the robot: after turning by 90 deg it is at -x
    assert soles[0].translation[0] < soles[1].translation[0]


def test_repr_and_feet(robovie: Robot) -> None:
    assert repr(robovie).startswith("Robot('robovie-x', 17 joints, nq=24")
    feet = robovie.humanoid.feet()
    assert feet["left"]["frame"] == "l_foot" and len(feet["right"]["sole"]) == 4


@settings(max_examples=40, deadline=None)
@given(st.floats(-5, 5), st.floats(-5, 5), st.floats(-np.pi, np.pi))
def test_q_from_any_stance(mini: Robot, x: float, y: float, yaw: float) -> None:
    """The soles' midpoint lands on (x, y, 0), the soles turned by yaw, left foot to the left."""
    q = mini.q_from((x, y, yaw))
    data = mini.new_data()
    pin.framesForwardKinematics(mini.model, data, q)
    legs = mini.humanoid.legs
    soles = {s: data.oMf[mini.frame_id(leg.foot_frame)] * leg.T_foot_sole for s, leg in legs.items()}
    mid = (soles["left"].translation + soles["right"].translation) / 2
    assert mid == pytest.approx([x, y, 0.0], abs=1e-9)
    R = pin.utils.rpyToMatrix(0.0, 0.0, yaw)
    for T in soles.values():
        assert T.rotation == pytest.approx(R, abs=1e-9)
    left_in_robot = R.T @ (soles["left"].translation - mid)
    assert left_in_robot[1] == pytest.approx(mini.humanoid.foot_separation / 2, abs=1e-9)
