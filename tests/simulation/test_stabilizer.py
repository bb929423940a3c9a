"""The ankle stabilizer's geometry: the foot turns as asked, and the DCM/CoM targets."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from passo.robot import load_robot
from passo.simulation import SimulationParams, build_sim_model
from passo.simulation.sensing import ContactState
from passo.simulation.stabilizer import AnkleStabilizer


@pytest.fixture(scope="module")
def mini_sim():
    robot = load_robot("passo-mini")
    sim = build_sim_model(robot, None, SimulationParams())
    d = mujoco.MjData(sim.model)
    q = robot.q_standing
    d.qpos[:] = sim.qpos_from(q[:7], q[7:])
    mujoco.mj_forward(sim.model, d)
    return sim, d


@pytest.mark.parametrize("whole_leg", [False, True])
def test_foot_turns_by_the_integrated_angle(mini_sim, whole_leg: bool) -> None:
    sim, d = mini_sim
    stab = AnkleStabilizer(sim, "zmp", gain=2.0, dcm_gain=1.0, max_rad=0.2, leak_time=1e9, whole_leg=whole_leg)
    weight = sim.mass * 9.81
    contact = ContactState(cop=np.array([0.0, 0.0]), fz=weight, foot_fz=np.array([weight / 2, weight / 2]),
                           foot_cop=np.zeros((2, 2)))
    p_des = np.array([0.01, -0.005])  # pressure wanted 1 cm ahead, 5 mm to the right
    dq = stab.update(d, contact, p_des, 0.1, weight)
    theta = 0.1 * 2.0 * np.array([0.005, 0.01])  # dt * K * [-e_y, e_x]
    assert np.allclose(stab.theta, theta)
    m = sim.model
    jp, jr = np.zeros((3, m.nv)), np.zeros((3, m.nv))
    v = np.zeros(m.nv)
    v[sim.dof_adr] = dq
    for side in ("left", "right"):
        mujoco.mj_jacSite(m, d, jp, jr, sim.sole_sites[side])
        assert np.allclose((jr @ v)[:2], theta, atol=1e-6)  # toes down, outer edge as asked
        if whole_leg:
            assert np.allclose(jp @ v, 0.0, atol=1e-6) and abs((jr @ v)[2]) < 1e-6  # about the sole centre


def test_unloaded_feet_relax_and_targets_follow_the_com(mini_sim) -> None:
    sim, d = mini_sim
    stab = AnkleStabilizer(sim, "dcm", gain=2.0, dcm_gain=1.0, max_rad=0.2, leak_time=0.5)
    stab.theta[:] = 0.1
    weight = sim.mass * 9.81
    contact = ContactState(cop=np.zeros(2), fz=weight, foot_fz=np.array([weight, 0.0]), foot_cop=np.zeros((2, 2)))
    stab.update(d, contact, np.zeros(2), 0.05, weight)
    assert np.all(stab.theta[1] < 0.1) and np.all(stab.theta[1] == pytest.approx(0.1 * (1 - 0.1)))
    c_ref = np.array([0.0, 0.0, 0.2])
    omega = np.sqrt(9.81 / 0.2)
    p = stab.target_zmp(np.zeros(2), c_ref + np.array([0.01, 0, 0]), np.array([0.02, 0, 0]), c_ref, np.zeros(3))
    assert p[0] == pytest.approx((1 + 1 / omega) * (0.01 + 0.02 / omega)) and p[1] == 0
    stab.mode = "zmp"
    p = stab.target_zmp(np.zeros(2), c_ref + np.array([0.01, 0, 0]), np.array([0.02, 0, 0]), c_ref, np.zeros(3))
    assert p[0] == pytest.approx((1 + 1 / omega) * 0.01)


def test_the_dcm_target_is_over_the_floor_the_robot_walks_on() -> None:
    """On a building's slab (floor at z = 0.2) the LIP's height is the CoM's height over that
    floor: the same CoM offset above its floor gives the same DCM target as on z = 0."""
    from types import SimpleNamespace

    robot = load_robot("passo-mini")
    targets = []
    for floor in (0.0, 0.2):
        world = SimpleNamespace(resolution=0.05, mesh=None, floor_z=floor, occupied_boxes=lambda: np.zeros((0, 6)))
        sim = build_sim_model(robot, world, SimulationParams(obstacles="none"))
        assert sim.world_info["floor_z"] == floor
        stab = AnkleStabilizer(sim, "dcm", gain=2.0, dcm_gain=1.0, max_rad=0.15)
        assert stab.floor_z == floor
        up = np.array([0.0, 0.0, floor])
        com, com_ref = np.array([0.01, 0.0, 0.2]) + up, np.array([0.0, 0.0, 0.2]) + up
        v, v_ref = np.array([0.05, 0.0, 0.0]), np.zeros(3)
        targets.append(stab.target_zmp(np.zeros(2), com, v, com_ref, v_ref))
    assert np.allclose(targets[0], targets[1]) and np.linalg.norm(targets[0]) > 1e-3
