"""Joint rates for a desired end-effector twist relative to a moving base (thesis eq. 7.27–7.29)."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from tests.kinematics.bipeds import random_q

from passo.kinematics import base_twist_to_v, frame_velocity, joint_velocities_for_twist
from passo.kinematics.velocity import joint_velocity_indices


@settings(max_examples=10, deadline=None)
@given(seed=st.integers(0, 2**31 - 1))
def test_joint_rates_reproduce_the_twist_with_a_moving_base(any_robot, seed):
    model = any_robot.model
    rng = np.random.default_rng(seed)
    q = random_q(model, rng)
    base_twist = rng.normal(size=6)
    for leg in any_robot.humanoid.legs.values():
        n = len(leg.joints)
        if n == 6:
            twist = rng.normal(size=6)
        else:  # a 5-DoF leg reaches only twists it can make: take one it makes
            v = np.zeros(model.nv)
            v[joint_velocity_indices(model, leg.joints)] = rng.normal(size=n)
            v[:6] = base_twist_to_v(q, base_twist)
            twist = frame_velocity(any_robot, q, v, leg.foot_frame)
        qd = joint_velocities_for_twist(
            any_robot, q, leg.foot_frame, twist, leg.joints, base_twist=base_twist
        )
        v = np.zeros(model.nv)
        v[:6] = base_twist_to_v(q, base_twist)
        v[joint_velocity_indices(model, leg.joints)] = qd
        np.testing.assert_allclose(
            frame_velocity(any_robot, q, v, leg.foot_frame), twist, atol=1e-8
        )


def test_still_base_is_the_default(mini):
    q = mini.q_standing
    leg = mini.humanoid.legs["left"]
    twist = np.array([0.1, 0.0, 0.05, 0.0, 0.2, 0.0])
    qd = joint_velocities_for_twist(mini, q, leg.foot_frame, twist, leg.joints)
    v = np.zeros(mini.model.nv)
    v[joint_velocity_indices(mini.model, leg.joints)] = qd
    np.testing.assert_allclose(frame_velocity(mini, q, v, leg.foot_frame), twist, atol=1e-9)
