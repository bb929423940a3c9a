"""Servo set-points: rates from the plan, feed-forward torques from inverse dynamics."""

from __future__ import annotations

from types import SimpleNamespace

import mujoco
import numpy as np
import pytest
from tests.simulation.conftest import crouch, hold

from passo.simulation import SimulationParams, build_reference, build_sim_model, simulate
from passo.simulation.reference import foot_weights, support_from_phases


@pytest.fixture(scope="module")
def sim(testbot: SimpleNamespace):
    return build_sim_model(testbot, None, SimulationParams())


def test_torque_feedforward_balances_gravity_of_a_static_stance(testbot, sim) -> None:
    """Static stance: J_c^T w + [0; tau] must equal the gravity forces (independent check)."""
    joints, z = crouch(testbot, 0.6)
    ref = build_reference(sim, hold(testbot, joints, z, 0.2), feedforward="torque")
    m = sim.model
    d = mujoco.MjData(m)
    d.qpos[:] = ref.qpos[0]
    mujoco.mj_forward(m, d)
    gravity = d.qfrc_bias.copy()  # zero velocity: only gravity
    # the residual after the joint torques must be a pure wrench on the soles: solve for it
    resid = gravity.copy()
    resid[sim.dof_adr] -= ref.tau_ff[0]
    jacs = []
    for site in sim.sole_sites.values():
        jp, jr = np.zeros((3, m.nv)), np.zeros((3, m.nv))
        mujoco.mj_jacSite(m, d, jp, jr, site)
        jacs.append(np.vstack([jp, jr]))
    J = np.vstack(jacs)
    w, *_ = np.linalg.lstsq(J.T, resid, rcond=None)
    assert np.allclose(J.T @ w, resid, atol=1e-9)
    assert w[2] + w[8] == pytest.approx(sim.mass * 9.81, rel=1e-6)  # the feet carry the weight
    assert np.abs(ref.tau_ff[0]).max() > 0.01  # and the knees do work


def test_velocity_reference_is_the_plans_rate(testbot, sim) -> None:
    joints, z = crouch(testbot, 0.4)
    traj = hold(testbot, joints, z, 1.0)
    k = testbot.joint_names.index("l_knee")
    traj.positions[:, k] = 0.4 + 0.1 * np.sin(2 * np.pi * traj.time)
    ref = build_reference(sim, traj, feedforward="velocity")
    expect = 0.2 * np.pi * np.cos(2 * np.pi * traj.time[1:-1])
    assert np.allclose(ref.qvel[1:-1, sim.dof_adr[k]], expect, atol=3e-3)
    assert np.allclose(ref.tau_ff, 0.0)
    none = build_reference(sim, traj, feedforward="none")
    assert np.allclose(none.ctrl, none.qpos[:, sim.qpos_adr])


def test_feedforward_lets_weak_servos_hold_a_crouch(testbot) -> None:
    """Low pgain sags under gravity without feed-forward; inverse dynamics holds it up."""
    joints, z = crouch(testbot, 0.8)
    traj = hold(testbot, joints, z, 1.0)
    sag = {}
    for mode in ("none", "torque"):
        params = SimulationParams(kp=0.6, kd=0.02, feedforward=mode, keyframes=0, hold_time=0.0)
        s = build_sim_model(testbot, None, params)
        res = simulate(s, build_reference(s, traj, feedforward=mode), params)
        sag[mode] = z - res.samples["base"][-1, 2]
    assert sag["torque"] < 0.3 * sag["none"]
    assert sag["torque"] < 0.005


def test_foot_weights_follow_the_zmp_and_the_support() -> None:
    soles = np.array([[[0.0, 0.05], [0.0, -0.05]]] * 3)
    zmp = np.array([[0.0, 0.05], [0.0, 0.0], [0.0, 0.05]])
    support = np.array([[True, True], [True, True], [False, True]])
    w = foot_weights(zmp, soles, support)
    assert w[0, 0] > 0.95 and w[1, 0] == pytest.approx(w[1, 1])
    assert w[2, 0] == 0 and w[2, 1] > 0


def test_support_from_phases_and_from_still_soles() -> None:
    t = np.linspace(0, 1, 11)
    phases = [{"t0": 0.0, "t1": 0.3, "support": ["left", "right"]}, {"t0": 0.3, "t1": 1.0, "support": ["left"]}]
    s = support_from_phases(t, phases, np.zeros((11, 2)))
    assert s[0].all() and s[-1].tolist() == [True, False]
    speed = np.zeros((11, 2))
    speed[5:, 1] = 0.3
    s2 = support_from_phases(t, None, speed)
    assert s2[0].all() and s2[-1].tolist() == [True, False]
