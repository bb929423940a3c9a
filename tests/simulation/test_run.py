"""Runs: the built-in robots stand, an unbalanced trajectory falls, and what is measured."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from passo.robot import BUILTIN_ROBOTS, load_robot
from passo.simulation import SimulationParams, simulate_trajectory
from passo.simulation.run import foot_slip
from passo.simulation.scenarios import ankle_pitch_joint, leaning, standing
from passo.simulation.sensing import ContactSensor


@pytest.fixture(scope="session", params=sorted(BUILTIN_ROBOTS))
def builtin_robot(request):
    return load_robot(request.param)


def test_builtin_robot_stands_five_seconds(builtin_robot) -> None:
    params = SimulationParams(keyframes=0, hold_time=0.0, settle_time=0.0)
    res, sim = simulate_trajectory(builtin_robot, standing(builtin_robot, 5.0), params)
    assert not res.fell
    assert res.extra["obstacle_contact"] is None  # the floor is not an obstacle
    assert res.sim_time_s >= 5.0
    assert res.max_tilt_rad < 0.02
    assert res.goal_error_m < 0.005
    assert max(res.foot_slip_m.values()) < 0.002
    # static equilibrium: the centre of pressure is under the centre of mass, the feet carry the weight
    s = res.samples
    assert np.allclose(s["cop"][-1], s["com"][-1, :2], atol=2e-3)
    assert s["foot_fz"][-1].sum() == pytest.approx(sim.mass * 9.81, rel=0.02)


def test_leaning_far_past_the_feet_is_a_fall(builtin_robot) -> None:
    """Pitch both ankles 0.8 rad within 1 s: the CoM leaves the support polygon."""
    traj = leaning(builtin_robot, 0.8, duration=2.0, ramp=1.0)
    for side in ("left", "right"):
        assert ankle_pitch_joint(builtin_robot, side) in builtin_robot.humanoid.legs[side].joints
    for stab in ("off", "dcm"):
        res, _ = simulate_trajectory(builtin_robot, traj, SimulationParams(keyframes=0, stabilizer=stab))
        assert res.fell, stab
        assert 0.0 < res.fall_time_s < 2.0
        assert res.max_tilt_rad > 0.7 or res.samples["h_ratio"].min() < 0.6
        assert res.stabilizer == stab


def test_stabilizer_reduces_tilt_of_a_slightly_wrong_plan(builtin_robot) -> None:
    traj = leaning(builtin_robot, 0.05, duration=2.0, ramp=0.5)
    tilt = {}
    for stab in ("off", "zmp", "dcm"):
        params = SimulationParams(keyframes=0, stabilizer=stab, stabilizer_gain=8.0, dcm_gain=2.0)
        res, _ = simulate_trajectory(builtin_robot, traj, params)
        assert not res.fell
        tilt[stab] = res.max_tilt_rad
    assert tilt["zmp"] < tilt["off"] and tilt["dcm"] < 0.95 * tilt["off"]


def test_vectorized_contact_forces_match_mujoco(builtin_robot) -> None:
    """The sensor's CoP and loads against a per-contact ``mj_contactForce`` loop."""
    from passo.simulation import build_sim_model

    sim = build_sim_model(builtin_robot, None, SimulationParams())
    m, d = sim.model, mujoco.MjData(sim.model)
    q = builtin_robot.q_standing
    d.qpos[:] = sim.qpos_from(q[:7], q[7:])
    d.qpos[0] += 0.0
    d.qvel[3] = 0.3  # roll a little: uneven loads
    for _ in range(40):
        mujoco.mj_step(m, d)
    state = ContactSensor(sim).read(d)
    f6, fz, px = np.zeros(6), [], []
    for i in range(d.ncon):
        mujoco.mj_contactForce(m, d, i, f6)
        fz.append((d.contact[i].frame.reshape(3, 3).T @ f6[:3])[2])
        px.append(d.contact[i].pos[:2].copy())
    fz = np.abs(np.array(fz))
    assert state.fz == pytest.approx(fz.sum(), rel=1e-9)
    assert np.allclose(state.cop, fz @ np.array(px) / fz.sum(), atol=1e-12)
    assert state.foot_fz.sum() == pytest.approx(fz.sum(), rel=1e-9)


def test_foot_slip_is_drift_while_loaded() -> None:
    xy = np.zeros((6, 2, 2))
    xy[:, 0, 0] = [0.0, 0.001, 0.003, 0.5, 0.5, 0.502]   # left: slides 3 mm, swings, slides 2 mm
    loaded = np.array([[1, 1], [1, 1], [1, 1], [0, 1], [1, 1], [1, 1]], dtype=bool)
    slip = foot_slip(xy, loaded)
    assert slip[0] == pytest.approx(0.003) and slip[1] == 0.0


def test_obstacle_boxes_carry_the_robot(builtin_robot) -> None:
    """Standing on a 6 cm box: the soles stay on its top, so obstacles really collide."""
    from types import SimpleNamespace

    box = np.array([[0.0, 0.0, 0.03, 0.4, 0.4, 0.06]])
    world = SimpleNamespace(resolution=0.02, mesh=None, occupied_boxes=lambda: box)
    traj = standing(builtin_robot, 1.0)
    traj.base[:, 2] += 0.06
    res, _ = simulate_trajectory(builtin_robot, traj, SimulationParams(keyframes=0), world=world)
    assert not res.fell
    assert np.allclose(res.samples["sole"][-1, :, 2], 0.06, atol=2e-3)
    feet = {builtin_robot.humanoid.legs[s].foot_frame for s in ("left", "right")}
    touched = res.extra["obstacle_contact"]
    assert touched["first_time_s"] == 0.0 and feet <= set(touched["links"])
    on_floor, _ = simulate_trajectory(builtin_robot, traj, SimulationParams(keyframes=0, obstacles="none"), world=world)
    assert on_floor.samples["sole"][-1, :, 2].max() < 0.01  # without the box it drops to the floor


def test_builtin_world_obstacles_near_the_route(builtin_robot) -> None:
    from passo.world import builtin_world_route, load_world

    world = load_world("room")
    start, _ = builtin_world_route("room")
    q = builtin_robot.q_from(start, {})
    traj = standing(builtin_robot, 0.5)
    traj.base[:] = q[:7]
    for mode in ("boxes", "mesh"):
        res, sim = simulate_trajectory(builtin_robot, traj, SimulationParams(keyframes=0, obstacles=mode), world=world)
        assert sim.world_info["obstacles"] == mode and sim.world_info["count"] > 0
        assert not res.fell and res.goal_error_m < 0.005
