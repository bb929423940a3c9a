"""The per-tick fast paths of a run against their plain numpy versions (the oracles).

``ContactSensor.read`` sums over contacts in plain Python floats; the array version below is
what it replaced. ``TickSchedule`` computes every tick's reference index and set-points at
once; :meth:`Reference.index` one tick at a time is its oracle.
"""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from passo.robot import load_robot
from passo.simulation import SimulationParams, build_reference, build_sim_model
from passo.simulation.recording import TickSchedule, planned_up, tilt_of
from passo.simulation.scenarios import leaning
from passo.simulation.sensing import ContactSensor, quat_to_mat, tilt_angle


def read_oracle(sensor: ContactSensor, d: mujoco.MjData) -> tuple[np.ndarray, np.ndarray, tuple[int, ...]]:
    con = d.contact
    geom, adr = con.geom, con.efc_address
    rg = sensor._robot_geom[geom]
    idx = np.flatnonzero((rg[:, 0] != rg[:, 1]) & (adr >= 0))
    if d.ncon == 0 or len(idx) == 0:
        return np.full(2, np.nan), np.zeros(2), ()
    a, frame, ef = adr[idx], con.frame[idx], d.efc_force
    fz = np.abs(ef[a] * frame[:, 2] + ef[a + 1] * frame[:, 5] + ef[a + 2] * frame[:, 8])
    p, g, robot_first = con.pos[idx, :2], geom[idx], rg[idx, 0]
    body = sensor._geom_body[np.where(robot_first, g[:, 0], g[:, 1])]
    other = np.where(robot_first, g[:, 1], g[:, 0])
    bumped = tuple(int(b) for b in np.unique(body[other != sensor._floor]))
    foot = sensor._foot_of_body[body] + 1
    w = np.bincount(foot, weights=fz, minlength=3)
    mx = np.bincount(foot, weights=fz * p[:, 0], minlength=3)
    my = np.bincount(foot, weights=fz * p[:, 1], minlength=3)
    total = w.sum()
    cop = np.array([mx.sum(), my.sum()]) / total if total > 1e-9 else np.full(2, np.nan)
    return cop, w[1:], bumped


@pytest.fixture(scope="module")
def falling_run():
    """A leaning built-in robot (feet, then more of the body, on the floor) and its reference."""
    robot = load_robot("robovie-x")
    params = SimulationParams(keyframes=0)
    sim = build_sim_model(robot, None, params)
    ref = build_reference(sim, leaning(robot, 0.8, duration=1.5, ramp=0.5), feedforward="none")
    return sim, ref


def test_contact_read_matches_the_array_version(falling_run) -> None:
    sim, ref = falling_run
    m, d = sim.model, mujoco.MjData(sim.model)
    d.qpos[:] = ref.qpos[0]
    sensor = ContactSensor(sim)
    seen = 0
    for tick in range(0, len(ref.time), 5):
        d.ctrl[:] = ref.ctrl[tick]
        mujoco.mj_step(m, d, 5)
        got = sensor.read(d)
        cop, foot_fz, bumped = read_oracle(sensor, d)
        np.testing.assert_array_equal(got.cop, cop)
        np.testing.assert_array_equal(got.foot_fz, foot_fz)
        assert got.obstacle_bodies == bumped
        seen += d.ncon > 0
    assert seen > 10


def test_tick_schedule_matches_reference_index(falling_run) -> None:
    sim, ref = falling_run
    dt, k, settle = sim.model.opt.timestep, 5, 0.3
    n_steps = int(np.ceil((settle + ref.time[-1] - ref.time[0] + 0.2) / dt))
    sched = TickSchedule.build(ref, dt=dt, k=k, n_steps=n_steps, settle_time=settle)
    t0, t_end = float(ref.time[0]), float(ref.time[-1])

    def plan_time(step: float) -> float:
        return min(max(step * dt - settle, 0.0), t_end - t0) + t0

    for tick in range(len(sched.tau)):
        step = tick * k
        i, a = ref.index(plan_time(step))
        assert (sched.i[tick], sched.a[tick], sched.tau[tick]) == (i, a, plan_time(step))
        ci, ca = ref.index(plan_time(step + 0.5 * k))
        cj = min(ci + 1, len(ref.time) - 1)
        np.testing.assert_array_equal(sched.ctrl[tick], ref.ctrl[ci] + ca * (ref.ctrl[cj] - ref.ctrl[ci]))


def test_tilt_of_matches_tilt_angle(falling_run) -> None:
    _, ref = falling_run
    up = planned_up(ref)
    rng = np.random.default_rng(3)
    for n in rng.integers(0, len(ref.time), 20):
        q = rng.normal(size=4)
        R = quat_to_mat(q / np.linalg.norm(q))
        assert tilt_of(R[2].tolist(), up[n]) == pytest.approx(tilt_angle(R, quat_to_mat(ref.qpos[n, 3:7])), abs=1e-12)
