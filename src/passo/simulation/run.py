"""Play a planned trajectory on the simulated robot and measure what happens.

The run starts from the trajectory's first tick (base and joints), holds it for
``settle_time``, plays the ticks (set-points linearly interpolated, updated every
``control_dt`` as a servo bus would, with MuJoCo stepping in between),
holds the last tick for ``hold_time``, and records every ``sample_dt``: the base pose, its
tilt against the plan, the centre of pressure against the planned ZMP, the soles and their
loads. A fall is the base dropping below ``fall_height_fraction`` of its planned height above
the planned soles, or tilting past ``fall_tilt_rad``; the run stops shortly after one.
"""

from __future__ import annotations

import time as wallclock
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import mujoco
import numpy as np

from passo.simulation.model import SimModel
from passo.simulation.params import SimulationParams
from passo.simulation.recording import Recorder, TickSchedule, planned_up, tilt_of
from passo.simulation.reference import Reference
from passo.simulation.sensing import ContactSensor, yaw_of
from passo.simulation.stabilizer import AnkleStabilizer
from passo.walk_status import simulation_status

AFTER_FALL_S = 0.4


@dataclass
class SimResult:
    """The measured outcome of a simulated walk (``sim.json`` holds its summary).

    Attributes:
        fell: whether the robot fell; ``fall_time_s`` when (trajectory time), else ``None``.
        final_base: ``[x, y, z, yaw]`` of the base at the end [m, rad].
        goal_error_m: horizontal distance of the final stance (feet midpoint) from the planned one.
        max_tilt_rad: largest base tilt against the plan.
        realtime_factor: simulated time / wall-clock time of the physics loop.
        cop_zmp_rms_m, cop_zmp_max_m: centre of pressure vs planned ZMP while in contact.
        foot_slip_m: per side, the largest horizontal drift of a loaded sole [m].
        stabilizer: the stabilizer mode used.
        samples: recorded time series (``time`` [s of the trajectory], ``base`` (N, 7) xyz+wxyz,
            ``tilt``, ``cop`` (N, 2), ``zmp_ref`` (N, 2), ``sole`` (N, 2, 3), ``foot_fz`` (N, 2),
            ``com`` (N, 3), ``base_ref`` (N, 3), ``joints`` (N, n) in ``robot.joint_names`` order).
        keyframes: ``[(time, qpos)]`` for rendering.
        extra: more for ``sim.json``; ``obstacle_contact`` is ``None`` or ``{"first_time_s",
            "first_links", "links"}``: the robot's links that touched anything but the floor.
    """

    fell: bool
    fall_time_s: float | None
    final_base: list[float]
    goal_error_m: float
    max_tilt_rad: float
    realtime_factor: float
    cop_zmp_rms_m: float
    cop_zmp_max_m: float
    foot_slip_m: dict[str, float]
    final_stance: list[float]
    planned_final_stance: list[float]
    stabilizer: str
    sim_time_s: float
    wall_time_s: float
    samples: dict[str, np.ndarray] = field(default_factory=dict, repr=False)
    keyframes: list[tuple[float, np.ndarray]] = field(default_factory=list, repr=False)
    extra: dict[str, Any] = field(default_factory=dict)

    def to_json(self) -> dict[str, Any]:
        """``sim.json``: DESIGN.md's keys first, then passo's extra measurements."""
        def num(x: float | None) -> float | None:
            return None if x is None or not np.isfinite(x) else float(x)

        out: dict[str, Any] = {
            "fell": bool(self.fell),
            "final_base": [float(v) for v in self.final_base],
            "goal_error_m": float(self.goal_error_m),
            "max_tilt_rad": float(self.max_tilt_rad),
            "realtime_factor": float(self.realtime_factor),
            "fall_time_s": num(self.fall_time_s),
            "stabilizer": self.stabilizer,
            "cop_zmp_error_rms_m": num(self.cop_zmp_rms_m),
            "cop_zmp_error_max_m": num(self.cop_zmp_max_m),
            "foot_slip_m": {k: float(v) for k, v in self.foot_slip_m.items()},
            "final_stance": [float(v) for v in self.final_stance],
            "planned_final_stance": [float(v) for v in self.planned_final_stance],
            "sim_time_s": float(self.sim_time_s),
            "wall_time_s": float(self.wall_time_s),
        }
        out.update(self.extra)
        out["status"] = simulation_status(out)
        return out

    @property
    def status(self) -> str:
        """``"ok"`` (stayed up, ended within ``goal_tolerance_m`` of the plan), ``"fell"`` or
        ``"off_plan"`` (:func:`passo.walk_status.simulation_status`)."""
        return simulation_status({"fell": self.fell, "goal_error_m": self.goal_error_m,
                                  "goal_tolerance_m": self.extra.get("goal_tolerance_m", 0.05)})


def foot_slip(sole_xy: np.ndarray, loaded: np.ndarray) -> np.ndarray:
    """Per foot, the largest horizontal drift [m] of the sole from where its load began.

    Args:
        sole_xy: ``(N, 2, 2)`` sole centres over time.
        loaded: ``(N, 2)`` whether each foot carries load.
    """
    out = np.zeros(2)
    for k in range(2):
        on = loaded[:, k].astype(np.int8)
        starts = np.flatnonzero(np.diff(np.r_[0, on]) == 1)
        ends = np.flatnonzero(np.diff(np.r_[on, 0]) == -1)
        for s, e in zip(starts, ends, strict=True):
            drift = np.linalg.norm(sole_xy[s:e + 1, k] - sole_xy[s, k], axis=1)
            out[k] = max(out[k], float(drift.max()))
    return out


def simulate(sim: SimModel, ref: Reference, params: SimulationParams, *,
             zmp_ref: np.ndarray | None = None, com_ref: np.ndarray | None = None,
             planned_final_stance: np.ndarray | None = None,
             disturb: Callable[[SimModel, mujoco.MjData, float], None] | None = None) -> SimResult:
    """Run the reference on the model and measure it (see the module docstring).

    Args:
        sim: the compiled model.
        ref: the set-points (:func:`passo.simulation.reference.build_reference`).
        params: the options.
        zmp_ref: ``(N, 2)`` planned ZMP at the reference ticks, or ``None`` (planned CoM used).
        com_ref: ``(N, 3)`` planned CoM (defaults to the reference's own).
        planned_final_stance: ``(2,)`` planned midpoint of the final feet (defaults to the
            reference's last soles).
        disturb: called at every control tick with the model, the data and the plan time
            [s], after the set-points are written (a push: :mod:`passo.sweep.push`).
    """
    m = sim.model
    d = mujoco.MjData(m)
    dt = m.opt.timestep
    zmp_ref = ref.com[:, :2] if zmp_ref is None else np.asarray(zmp_ref, dtype=float)
    com_ref = ref.com if com_ref is None else np.asarray(com_ref, dtype=float)
    com_vel_ref = np.gradient(com_ref, ref.time, axis=0) if len(ref.time) > 1 else np.zeros_like(com_ref)
    if planned_final_stance is None:
        planned_final_stance = ref.sole[-1, :, :2].mean(axis=0)
    t0, t_end = float(ref.time[0]), float(ref.time[-1])
    total = params.settle_time + (t_end - t0) + params.hold_time
    n_steps = int(np.ceil(total / dt))
    k = max(1, round(params.control_dt / dt))  # physics steps per servo set-point update
    sample_every = max(1, round(params.sample_dt / dt / k)) * k
    stab_every = max(1, round(params.stabilizer_dt / dt / k)) * k
    mode = params.stabilizer_for(sim.weight_torque_nm)
    stab = None if mode == "off" else AnkleStabilizer(
        sim, mode, gain=params.stabilizer_gain, dcm_gain=params.dcm_gain,
        max_rad=params.stabilizer_max_rad)
    sensor = ContactSensor(sim)
    weight = sim.mass * 9.81
    d.qpos[:] = ref.qpos[0]
    d.ctrl[:] = ref.ctrl[0]
    mujoco.mj_forward(m, d)
    def on_ticks(steps: np.ndarray) -> set[int]:
        return set((np.round(steps / k) * k).astype(int).tolist())

    key_times = on_ticks(np.linspace(0, n_steps - 1, params.keyframes)) if params.keyframes > 0 else set()
    sched = TickSchedule.build(ref, dt=dt, k=k, n_steps=n_steps, settle_time=params.settle_time)
    rec = Recorder(sim, len(sched.tau))
    keyframes: list[tuple[float, np.ndarray]] = []
    dq = np.zeros(m.nu)
    fell_at: float | None = None
    stop_step = n_steps
    plan_h = (ref.qpos[:, 2] - ref.sole[:, :, 2].min(axis=1)).tolist()
    sole_floor = ref.sole[:, :, 2].min(axis=1).tolist()
    up_plan = planned_up(ref)
    rb = int(sim.root_body)
    com_vel = np.zeros(3)
    first_bump: tuple[float, tuple[int, ...]] | None = None
    bumped: set[int] = set()
    ticks_i, ticks_tau, ctrl = sched.i.tolist(), sched.tau.tolist(), sched.ctrl
    start = wallclock.perf_counter()
    step = 0
    while step < stop_step:
        tick = step // k
        tau, i = ticks_tau[tick], ticks_i[tick]
        contact = None
        if stab is not None and step % stab_every == 0:
            contact = sensor.read(d)
            com = d.subtree_com[rb]
            if mode == "dcm":
                mujoco.mj_subtreeVel(m, d)
                com_vel = d.subtree_linvel[rb]
            p_des = stab.target_zmp(zmp_ref[i], com, com_vel, com_ref[i], com_vel_ref[i])
            dq = stab.update(d, contact, p_des, stab_every * dt, weight)
        # the set-point is held for k steps (a servo updated at 1 / control_dt), taken mid-hold
        d.ctrl[:] = ctrl[tick] + dq if stab is not None else ctrl[tick]
        if disturb is not None:
            disturb(sim, d, tau)
        if step % sample_every == 0 or step in key_times:
            if step in key_times:
                keyframes.append((step * dt, d.qpos.copy()))
            contact = contact or sensor.read(d)
            if contact.obstacle_bodies:
                if first_bump is None:
                    first_bump = (tau, contact.obstacle_bodies)
                bumped.update(contact.obstacle_bodies)
            tilt = tilt_of(d.xmat[rb, 6:9].tolist(), up_plan[i])
            h = float(d.xpos[rb, 2]) - sole_floor[i]
            rec.record(d, tick, step * dt, tilt, h / max(plan_h[i], 1e-6), contact.cop, contact.foot_fz)
            if fell_at is None and (tilt > params.fall_tilt_rad
                                    or h < params.fall_height_fraction * plan_h[i]):
                fell_at = tau
                stop_step = min(n_steps, step + int(AFTER_FALL_S / dt))
                if params.keyframes > 0:  # show the fall: now, and where it ends
                    if step not in key_times:
                        keyframes.append((step * dt, d.qpos.copy()))
                    last = ((stop_step - 1) // k) * k
                    key_times = {s for s in key_times if s < step} | ({last} if last > step else set())
        n = min(k, stop_step - step)
        mujoco.mj_step(m, d, n)
        step += n
    wall = wallclock.perf_counter() - start
    samples = rec.samples(sched, ref, zmp_ref)
    R_end = d.xmat[sim.root_body].reshape(3, 3)
    p_end = d.xpos[sim.root_body]
    soles_end = np.stack([d.site_xpos[sim.sole_sites[s]] for s in ("left", "right")])
    final_stance = soles_end[:, :2].mean(axis=0)
    playing = (samples["time"] > t0) & np.all(np.isfinite(samples["cop"]), axis=1)
    if fell_at is not None:
        playing &= samples["time"] < fell_at
    err = np.linalg.norm(samples["cop"][playing] - samples["zmp_ref"][playing], axis=1)
    loaded = samples["foot_fz"] > 0.1 * weight
    slip = foot_slip(samples["sole"][:, :, :2], loaded)
    sim_time = step * dt
    names = {b: mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_BODY, b) or str(b) for b in bumped}
    obstacle_contact = None if first_bump is None else {
        "first_time_s": float(first_bump[0]),
        "first_links": sorted(names[b] for b in first_bump[1]),
        "links": sorted(names.values()),
    }
    return SimResult(
        fell=fell_at is not None, fall_time_s=fell_at,
        final_base=[float(p_end[0]), float(p_end[1]), float(p_end[2]), yaw_of(R_end)],
        goal_error_m=float(np.linalg.norm(final_stance - np.asarray(planned_final_stance)[:2])),
        max_tilt_rad=float(samples["tilt"].max()) if len(samples["tilt"]) else 0.0,
        realtime_factor=sim_time / max(wall, 1e-9),
        cop_zmp_rms_m=float(np.sqrt(np.mean(err**2))) if len(err) else float("nan"),
        cop_zmp_max_m=float(err.max()) if len(err) else float("nan"),
        foot_slip_m={"left": float(slip[0]), "right": float(slip[1])},
        final_stance=final_stance.tolist(),
        planned_final_stance=[float(v) for v in np.asarray(planned_final_stance)[:2]],
        stabilizer=mode, sim_time_s=sim_time, wall_time_s=wall,
        samples=samples, keyframes=keyframes,
        extra={"obstacle_contact": obstacle_contact, "goal_tolerance_m": params.goal_tolerance_m},
    )
