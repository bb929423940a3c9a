"""Analytic leg IK: structure recognition, FK → IK → FK round trips, agreement with the
numerical IK, unreachable targets, and the numerical fallback."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from tests.kinematics.bipeds import biped

from passo.errors import InvalidArgument, UnknownName
from passo.kinematics import FrameTarget, IKOptions, LegIK, frame_pose, solve_ik

KINDS = {
    "robovie-x": "analytic5",
    "passo-mini": "analytic6",
    "biped7": "analytic6",
    "biped8": "analytic5",
}


def _random_leg_q(ik: LegIK, rng: np.random.Generator, n: int) -> np.ndarray:
    g = ik.geometry
    return rng.uniform(g.lower, g.upper, size=(n, len(g.joints)))


def _pose_errors(ik: LegIK, q: np.ndarray, T: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    T2 = ik.fk(q)
    return (
        np.linalg.norm(T2[:, :3, 3] - T[:, :3, 3], axis=1),
        np.linalg.norm(T2[:, :3, :3] - T[:, :3, :3], axis=(1, 2)),
    )


def test_structure_is_recognized_from_geometry(any_robot):
    for side in ("left", "right"):
        ik = LegIK.for_leg(any_robot, side)
        assert ik.kind == KINDS[any_robot.name], ik.reason
        assert ik.reason == ""


def test_fk_matches_pinocchio(any_robot):
    model = any_robot.model
    rng = np.random.default_rng(0)
    for side in ("left", "right"):
        ik = LegIK.for_leg(any_robot, side)
        q_leg = _random_leg_q(ik, rng, 5)
        T = ik.fk(q_leg)
        for k in range(5):
            q = pin.neutral(model)
            q[ik.geometry.q_index] = q_leg[k]
            T_ref = frame_pose(any_robot, q, any_robot.humanoid.pelvis).actInv(
                frame_pose(any_robot, q, ik.foot_frame)
            )
            np.testing.assert_allclose(T[k], T_ref.homogeneous, atol=1e-12)


def test_round_trip_999_per_mille(any_robot):
    """FK → IK → FK on random reachable foot poses: ≥ 99.9 % within 1e-9 m."""
    rng = np.random.default_rng(1)
    for side in ("left", "right"):
        ik = LegIK.for_leg(any_robot, side)
        q_true = _random_leg_q(ik, rng, 20000)
        T = ik.fk(q_true)
        q, ok = ik.solve(T)
        ep, er = _pose_errors(ik, q, T)
        good = ok & (ep < 1e-9) & (er < 1e-8)
        assert good.mean() >= 0.999, (any_robot.name, side, good.mean())
        assert np.all(q[ok] >= ik.geometry.lower - 1e-12) and np.all(
            q[ok] <= ik.geometry.upper + 1e-12
        )


@settings(max_examples=6, deadline=None)
@given(seed=st.integers(0, 10_000), dof=st.sampled_from([5, 6]))
def test_round_trip_on_random_geometries(biped_dir, seed, dof):
    robot = biped(biped_dir, seed, dof=dof)
    ik = LegIK.for_leg(robot, "left")
    assert ik.kind == f"analytic{dof}"
    rng = np.random.default_rng(seed)
    q_true = _random_leg_q(ik, rng, 2000)
    T = ik.fk(q_true)
    q, ok = ik.solve(T)
    ep, _ = _pose_errors(ik, q, T)
    assert (ok & (ep < 1e-9)).mean() >= 0.999


@settings(max_examples=6, deadline=None)
@given(
    seed=st.integers(0, 10_000),
    hip=st.permutations([0, 1, 2]),
    ankle=st.permutations([0, 1]),
)
def test_any_order_of_hip_and_ankle_axes(biped_dir, seed, hip, ankle):
    """Pitch–roll–yaw hips, roll–pitch ankles…: still Kajita's structure, still closed form."""
    robot = biped(biped_dir, seed, hip_order=tuple(hip), ankle_order=tuple(ankle))
    ik = LegIK.for_leg(robot, "right")
    assert ik.kind == "analytic6", ik.reason
    rng = np.random.default_rng(seed)
    T = ik.fk(_random_leg_q(ik, rng, 2000))
    q, ok = ik.solve(T)
    ep, er = _pose_errors(ik, q, T)
    assert (ok & (ep < 1e-9) & (er < 1e-8)).mean() >= 0.999


def test_analytic_and_numerical_agree(any_robot):
    """Near the reference posture both solvers find the same joint angles."""
    model = any_robot.model
    rng = np.random.default_rng(2)
    for side in ("left", "right"):
        ik = LegIK.for_leg(any_robot, side)
        g = ik.geometry
        mid = 0.5 * (g.lower + g.upper)
        q_true = mid + rng.uniform(-0.2, 0.2, size=(10, len(g.joints)))
        q_an, ok = ik.solve(ik.fk(q_true))
        assert ok.all()
        q0 = pin.neutral(model)
        for k in range(10):
            q = q0.copy()
            q[g.q_index] = q_true[k]
            start = q0.copy()
            start[g.q_index] = mid
            res = solve_ik(
                any_robot,
                start,
                FrameTarget(ik.foot_frame, frame_pose(any_robot, q, ik.foot_frame)),
                joints=ik.joints,
                options=IKOptions(tol=1e-11),
            )
            assert res.success
            np.testing.assert_allclose(res.q[g.q_index], q_an[k], atol=1e-7)
            np.testing.assert_allclose(q_an[k], q_true[k], atol=1e-8)


def test_unreachable_targets_are_reported(any_robot):
    rng = np.random.default_rng(3)
    ik = LegIK.for_leg(any_robot, "left")
    T = ik.fk(_random_leg_q(ik, rng, 200))
    far = T.copy()
    far[:, :3, 3] *= 3.0  # three times as far from the pelvis: beyond the stretched leg
    q, ok = ik.solve(far)
    assert not ok.any()
    assert q.shape == (200, len(ik.joints))
    # a foot raised into the pelvis needs the knee beyond its limits
    up = T.copy()
    up[:, :3, 3] = ik.geometry.H + np.array([0.0, 0.0, -0.01])
    assert not ik.solve(up)[1].any()


def test_five_dof_foot_yaw_follows_the_pelvis(robovie):
    """A yawed target: the ankle centre and the sole normal are matched, the yaw is not."""
    ik = LegIK.for_leg(robovie, "left")
    q_true = np.array([[0.05, -0.3, 0.6, -0.3, -0.05]])
    T = ik.fk(q_true)[0]
    yaw = pin.rpy.rpyToMatrix(0.0, 0.0, 0.2)
    T_yawed = T.copy()
    T_yawed[:3, :3] = yaw @ T[:3, :3]
    sol = ik.solve_detailed(T_yawed)
    assert sol.ok[0] and sol.kind == "analytic5"
    reached = ik.fk(sol.q)[0]
    n_f = ik.geometry.sole_normal
    np.testing.assert_allclose(reached[:3, :3] @ n_f, T_yawed[:3, :3] @ n_f, atol=1e-9)
    assert np.linalg.norm(reached[:3, :3] - T_yawed[:3, :3]) > 0.1


def test_numerical_fallback_is_said(biped_offset):
    ik = LegIK.for_leg(biped_offset, "left")
    assert ik.kind == "numerical"
    assert "hip" in ik.reason
    g = ik.geometry
    rng = np.random.default_rng(4)
    mid = 0.5 * (g.lower + g.upper)
    q_true = mid + rng.uniform(-0.2, 0.2, size=(4, 6))
    T = ik.fk(q_true)
    sol = ik.solve_detailed(T)
    assert sol.kind == "numerical"
    assert sol.ok.all()
    assert np.all(sol.position_error < 1e-8)
    far = T.copy()
    far[:, :3, 3] *= 3.0
    assert not ik.solve(far)[1].any()


def test_bad_inputs(mini, biped6):
    with pytest.raises(UnknownName, match="leg"):
        LegIK.for_leg(mini, "middle")
    ik = LegIK.for_leg(mini, "left")
    with pytest.raises(InvalidArgument, match="shape"):
        ik.solve(np.zeros((3, 3)))
    with pytest.raises(InvalidArgument, match="NaN"):
        ik.solve(np.full((4, 4), np.nan))
    with pytest.raises(InvalidArgument, match="chain"):
        leg = biped6.humanoid.legs["left"]
        LegIK.from_chain(biped6.model, leg.joints[::-1], "basin", leg.foot_frame)
    with pytest.raises(InvalidArgument, match="Robot"):
        LegIK.for_leg(biped6.model, "left")


def test_compiled_numerical_ik_along_a_trajectory_matches_pinocchio(biped_offset):
    """Warm-started along a smooth trajectory, every tick is solved to 1e-8 inside the limits,
    and pinocchio's own FK of the whole model puts the foot at the target."""
    ik = LegIK.for_leg(biped_offset, "right")
    assert ik.kind == "numerical"
    g = ik.geometry
    mid = 0.5 * (g.lower + g.upper)
    t = np.linspace(0.0, 2.0 * np.pi, 400)
    q_true = mid + 0.25 * np.sin(t)[:, None] * np.linspace(0.4, 1.0, len(g.joints))
    T = ik.fk(q_true)
    q, ok = ik.solve(T)
    assert ok.all()
    assert np.all((q >= g.lower - 1e-12) & (q <= g.upper + 1e-12))
    model = biped_offset.model
    data = model.createData()
    root = biped_offset.humanoid.pelvis
    for k in range(0, 400, 37):
        qf = pin.neutral(model)
        qf[g.q_index] = q[k]
        pin.framesForwardKinematics(model, data, qf)
        T_rf = data.oMf[model.getFrameId(root)].actInv(data.oMf[model.getFrameId(ik.foot_frame)])
        np.testing.assert_allclose(T_rf.homogeneous, T[k], atol=1e-7)


def test_refine_keeps_the_limits_and_trades_orientation_for_position(biped_offset):
    """Tilted targets, some reachable only outside the limits: the refined legs stay inside
    them; with the orientation weighted down the position is reached (what a swinging foot
    needs), never worse than with the orientation weighted fully."""
    ik = LegIK.for_leg(biped_offset, "left")
    g = ik.geometry
    rng = np.random.default_rng(11)
    mid = 0.5 * (g.lower + g.upper)
    q_in = mid + rng.uniform(-0.2, 0.2, size=(20, len(g.joints)))
    T = ik.fk(q_in)
    # tilt every target's foot by 1 rad about its y axis: the ankle cannot follow
    R = pin.rpy.rpyToMatrix(0.0, 1.0, 0.0)
    T[:, :3, :3] = T[:, :3, :3] @ R
    q_light = ik.refine(q_in, T, rotation_weight=1e-6)
    q_full = ik.refine(q_in, T, rotation_weight=1.0)
    for qq in (q_light, q_full):
        assert np.all((qq >= g.lower - 1e-12) & (qq <= g.upper + 1e-12))
    err_light = np.linalg.norm(ik.fk(q_light)[:, :3, 3] - T[:, :3, 3], axis=1)
    err_full = np.linalg.norm(ik.fk(q_full)[:, :3, 3] - T[:, :3, 3], axis=1)
    assert np.all(err_light < 1e-4) and np.all(err_light <= err_full + 1e-5)
    assert np.max(err_full) > 1e-2  # some tilts are out of the ankle's range
