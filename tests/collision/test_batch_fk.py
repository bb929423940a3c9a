"""Vectorized forward kinematics equals pinocchio's, joint by joint."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from passo.collision.batch_fk import BatchKinematics


def _random_q(model, n, rng):
    lo = np.where(np.isfinite(model.lowerPositionLimit), model.lowerPositionLimit, -1.0)
    hi = np.where(np.isfinite(model.upperPositionLimit), model.upperPositionLimit, 1.0)
    lo, hi = np.maximum(lo, -3.0), np.minimum(hi, 3.0)
    return np.array([pin.randomConfiguration(model, lo, hi) for _ in range(n)])


@pytest.mark.parametrize("name", ["toy_robot", "robovie", "mini"])
@pytest.mark.parametrize("dtype,tol", [(np.float64, 1e-12), (np.float32, 2e-6)])
def test_matches_pinocchio(name, dtype, tol, request):
    robot = request.getfixturevalue(name)
    model = robot.model
    Q = _random_q(model, 40, np.random.default_rng(3))
    fk = BatchKinematics(model, dtype)
    assert fk.vectorized
    R, p = fk.joint_placements(Q)
    data = model.createData()
    for n, q in enumerate(Q):
        pin.forwardKinematics(model, data, q)
        for i in range(1, model.njoints):
            assert np.abs(R[i, :, :, n] - data.oMi[i].rotation).max() < tol * 10
            assert np.abs(p[i, :, n] - data.oMi[i].translation).max() < tol * 10


def test_points_follow_their_joints(toy_robot):
    model = toy_robot.model
    Q = _random_q(model, 5, np.random.default_rng(0))
    fk = BatchKinematics(model)
    joints = np.array([1, 5, 13])
    pts = np.array([[0.1, 0, 0], [0, 0.2, 0], [0.01, 0.02, 0.03]])
    X = fk.points(Q, joints, pts)
    data = model.createData()
    for n, q in enumerate(Q):
        pin.forwardKinematics(model, data, q)
        for s, j in enumerate(joints):
            assert np.allclose(X[n, s], data.oMi[int(j)].act(pts[s]))


def test_unsupported_joints_fall_back_to_pinocchio():
    model = pin.Model()
    jm = pin.JointModelComposite(pin.JointModelRX())
    jm.addJoint(pin.JointModelRY())
    j = model.addJoint(0, jm, pin.SE3.Identity(), "composite")
    model.addJoint(j, pin.JointModelRZ(), pin.SE3(np.eye(3), np.array([0.1, 0, 0])), "rz")
    fk = BatchKinematics(model)
    assert not fk.vectorized
    Q = np.random.default_rng(0).uniform(-1, 1, (4, model.nq))
    R, p = fk.joint_placements(Q)
    data = model.createData()
    pin.forwardKinematics(model, data, Q[2])
    assert np.allclose(R[2, :, :, 2], data.oMi[2].rotation)
    assert np.allclose(p[2, :, 2], data.oMi[2].translation)


def _every_joint_kind() -> pin.Model:
    """Unaligned (one about a negative axis), prismatic, planar and spherical joints in a chain."""
    model = pin.Model()
    rot = pin.SE3(pin.utils.rpyToMatrix(0.3, -0.2, 0.5), np.array([0.1, 0.0, 0.2]))
    j1 = model.addJoint(0, pin.JointModelRevoluteUnaligned(0.0, -1.0, 0.0), rot, "neg_y")
    j2 = model.addJoint(j1, pin.JointModelRevoluteUnaligned(0.6, 0.0, 0.8), rot, "tilted")
    j3 = model.addJoint(j2, pin.JointModelPrismaticUnaligned(0.0, 0.6, 0.8), rot, "slide")
    j4 = model.addJoint(j3, pin.JointModelPlanar(), rot, "planar")
    model.addJoint(j4, pin.JointModelSpherical(), rot, "ball")
    return model


def test_unaligned_negative_and_prismatic_joints():
    model = _every_joint_kind()
    fk = BatchKinematics(model)
    assert fk.vectorized
    Q = np.array([pin.randomConfiguration(model, -np.ones(model.nq), np.ones(model.nq))
                  for _ in range(10)])
    R, p = fk.joint_placements(Q)
    data = model.createData()
    for n, q in enumerate(Q):
        pin.forwardKinematics(model, data, q)
        for i in range(1, model.njoints):
            assert np.allclose(R[i, :, :, n], data.oMi[i].rotation, atol=1e-10)
            assert np.allclose(p[i, :, n], data.oMi[i].translation, atol=1e-10)


@pytest.mark.parametrize("name", ["toy_robot", "robovie", "mini"])
def test_compiled_kinematics_match_pinocchio(name, request):
    """The compiled kernel's block forward kinematics (free-flyer, revolute, continuous
    joints) equals pinocchio's."""
    from passo.collision._sphere_kernels import forward_kinematics_py
    from passo.collision.compiled_sphere_check import kinematic_plan

    model = request.getfixturevalue(name).model
    plan = kinematic_plan(model)
    assert plan is not None
    data = model.createData()
    for q in _random_q(model, 30, np.random.default_rng(5)):
        M = forward_kinematics_py(q, plan)
        pin.forwardKinematics(model, data, q)
        for i in range(1, model.njoints):
            assert np.abs(M[i, :9].reshape(3, 3) - data.oMi[i].rotation).max() < 1e-12
            assert np.abs(M[i, 9:] - data.oMi[i].translation).max() < 1e-12


def test_compiled_kinematics_match_pinocchio_on_every_joint_kind():
    """Unaligned, negative-axis, prismatic, planar and spherical joints through the compiled
    kernel's forward kinematics, against pinocchio (a planar joint turns about z)."""
    from passo.collision._sphere_kernels import forward_kinematics_py
    from passo.collision.compiled_sphere_check import kinematic_plan

    model = _every_joint_kind()
    plan = kinematic_plan(model)
    assert plan is not None
    data = model.createData()
    for _ in range(20):
        q = pin.randomConfiguration(model, -np.ones(model.nq), np.ones(model.nq))
        M = forward_kinematics_py(q, plan)
        pin.forwardKinematics(model, data, q)
        for i in range(1, model.njoints):
            assert np.abs(M[i, :9].reshape(3, 3) - data.oMi[i].rotation).max() < 1e-12, model.names[i]
            assert np.abs(M[i, 9:] - data.oMi[i].translation).max() < 1e-12, model.names[i]
