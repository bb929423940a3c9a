"""Multibody and point-mass ZMP: static case, known accelerations, agreement, batching."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from tests.kinematics.bipeds import random_q

from passo.balance import GRAVITY, zmp_multibody, zmp_multibody_trajectory, zmp_point_mass
from passo.errors import InvalidArgument
from passo.kinematics import base_twist_to_v, com


@settings(max_examples=10, deadline=None)
@given(seed=st.integers(0, 2**31 - 1), z_floor=st.floats(-0.5, 0.5))
def test_static_zmp_is_the_com_projection(any_robot, seed, z_floor):
    model = any_robot.model
    q = random_q(model, np.random.default_rng(seed))
    zero = np.zeros(model.nv)
    np.testing.assert_allclose(
        zmp_multibody(any_robot, q, zero, zero, z_floor=z_floor), com(any_robot, q)[:2], atol=1e-12
    )


def test_point_mass_with_known_acceleration():
    c = np.array([0.1, 0.2, 0.5])
    acc = np.array([1.0, -2.0, 0.0])
    expected = [0.1 - 0.5 * 1.0 / GRAVITY, 0.2 + 0.5 * 2.0 / GRAVITY]
    np.testing.assert_allclose(zmp_point_mass(c, acc), expected, atol=1e-15)
    # a vertical acceleration scales the horizontal term; a raised floor shortens the lever
    np.testing.assert_allclose(
        zmp_point_mass(c, [1.0, 0.0, 2.0], z_floor=0.1), [0.1 - 0.4 / (GRAVITY + 2.0), 0.2]
    )
    batch = zmp_point_mass(np.tile(c, (5, 1)), np.tile(acc, (5, 1)))
    assert batch.shape == (5, 2)
    assert np.isnan(zmp_point_mass(c, [0.0, 0.0, -GRAVITY - 1.0])).all()  # free fall


@settings(max_examples=10, deadline=None)
@given(seed=st.integers(0, 2**31 - 1))
def test_multibody_equals_point_mass_when_only_the_com_translates(any_robot, seed):
    model = any_robot.model
    rng = np.random.default_rng(seed)
    q = random_q(model, rng)
    vel, acc = rng.normal(size=3), rng.normal(size=3) * 3.0
    v, a = np.zeros(model.nv), np.zeros(model.nv)
    v[:6] = base_twist_to_v(q, np.r_[vel, 0.0, 0.0, 0.0])
    a[:6] = base_twist_to_v(q, np.r_[acc, 0.0, 0.0, 0.0])
    expected = zmp_point_mass(com(any_robot, q), acc)
    np.testing.assert_allclose(zmp_multibody(any_robot, q, v, a), expected, atol=1e-10)


@settings(max_examples=10, deadline=None)
@given(seed=st.integers(0, 2**31 - 1))
def test_multibody_zmp_matches_the_base_wrench_from_rnea(any_robot, seed):
    """Independent check: the contact wrench is the root joint's RNEA wrench (Newton–Euler)."""
    model = any_robot.model
    rng = np.random.default_rng(seed)
    q, v, a = random_q(model, rng), rng.normal(size=model.nv), rng.normal(size=model.nv)
    tau = pin.rnea(model, model.createData(), q, v, a)
    R = pin.Quaternion(q[3:7]).toRotationMatrix()
    f, n_base = R @ tau[:3], R @ tau[3:6]
    n_origin = n_base + np.cross(q[:3], f)
    if f[2] <= 0:
        return
    expected = [-n_origin[1] / f[2], n_origin[0] / f[2]]  # zero horizontal moment on z = 0
    np.testing.assert_allclose(zmp_multibody(any_robot, q, v, a), expected, atol=1e-9)


def test_trajectory_equals_per_tick(mini):
    model = mini.model
    rng = np.random.default_rng(3)
    Q = np.stack([random_q(model, rng) for _ in range(20)])
    V, A = rng.normal(size=(20, model.nv)), rng.normal(size=(20, model.nv))
    Z = zmp_multibody_trajectory(mini, Q, V, A)
    assert Z.shape == (20, 2)
    for i in range(20):
        np.testing.assert_allclose(Z[i], zmp_multibody(mini, Q[i], V[i], A[i]), atol=1e-12)


def test_bad_inputs(mini):
    model = mini.model
    q = mini.q_standing
    with pytest.raises(InvalidArgument, match="nv"):
        zmp_multibody(mini, q, np.zeros(3), np.zeros(model.nv))
    with pytest.raises(InvalidArgument, match="V must be"):
        zmp_multibody_trajectory(mini, q[None], np.zeros((2, model.nv)), np.zeros((1, model.nv)))
    with pytest.raises(InvalidArgument, match="Q must be"):
        zmp_multibody_trajectory(mini, q, np.zeros(model.nv), np.zeros(model.nv))
    with pytest.raises(InvalidArgument, match="com"):
        zmp_point_mass(np.zeros(2), np.zeros(2))
