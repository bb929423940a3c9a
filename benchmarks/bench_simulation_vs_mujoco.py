"""passo's simulation speed as a fraction of bare MuJoCo's on the same walk (goal ≥ 50 %).

Figure: for each built-in robot, the demo walk (``passo demo``'s route through the room, the
first footstep solution: the same walk on every machine) played on the bare floor by
:func:`passo.simulation.simulate` with the default :class:`SimulationParams` and with the
stabilizer ``off`` and ``dcm`` — servo set-points, feed-forward, contact sensing, fall checks,
recording — and its realtime factor (simulated s per wall-clock s of the loop).

Anchor, the limit of any controller: bare MuJoCo on the same compiled model, the same time
step and the same number of steps — ``mujoco.mj_step(m, d, k)`` between control ticks, the
servo set-points of each tick copied from a precomputed array (the same physical walk, so the
same contacts; no Python per physics step). The printed fraction is passo's realtime factor
over bare MuJoCo's, measured back to back, best of ``--repeat`` runs each (the machine is
shared: noise only ever slows a run down).

    python benchmarks/bench_simulation_vs_mujoco.py [--repeat 3]
"""

from __future__ import annotations

import argparse
import time
from dataclasses import replace

import mujoco
import numpy as np

from passo.robot import BUILTIN_ROBOTS, load_robot
from passo.simulation import SimulationParams, build_reference, build_sim_model, simulate
from passo.simulation.scenarios import demo_walk

GOAL = 0.5


def bare_rtf(sim, ref, params: SimulationParams) -> float:
    """Bare MuJoCo: the same steps and set-points as :func:`simulate`, nothing else."""
    m = sim.model
    d = mujoco.MjData(m)
    dt = m.opt.timestep
    k = max(1, round(params.control_dt / dt))
    total = params.settle_time + (ref.time[-1] - ref.time[0]) + params.hold_time
    n_ticks = int(np.ceil(total / dt / k))
    tau = np.clip(np.arange(n_ticks) * k * dt - params.settle_time, 0.0, ref.time[-1] - ref.time[0]) + ref.time[0]
    ctrl = np.stack([np.interp(tau, ref.time, ref.ctrl[:, j]) for j in range(ref.ctrl.shape[1])], axis=1)
    d.qpos[:] = ref.qpos[0]
    d.ctrl[:] = ref.ctrl[0]
    mujoco.mj_forward(m, d)
    t0 = time.perf_counter()
    for c in ctrl:
        d.ctrl[:] = c
        mujoco.mj_step(m, d, k)
    return n_ticks * k * dt / (time.perf_counter() - t0)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--repeat", type=int, default=3, help="runs of each, the best kept (default 3)")
    args = ap.parse_args()
    print(f"{'robot':12s} {'stabilizer':10s} {'sim s':>6s} {'passo RTF':>9s} {'bare RTF':>9s} {'fraction':>8s} fell")
    worst = float("inf")
    for name in sorted(BUILTIN_ROBOTS):
        robot = load_robot(name)
        walk, _ = demo_walk(robot, "room", first_solution=True)
        for stab in ("off", "dcm"):
            params = replace(SimulationParams(), stabilizer=stab, keyframes=0, render=False)
            traj = walk.trajectory
            xy = traj.base[:, :2]
            sim = build_sim_model(robot, None, params, region=np.stack([xy.min(0) - 1, xy.max(0) + 1]))
            tz = np.asarray(walk.com_zmp["time"])
            zmp = np.column_stack([np.interp(traj.time, tz, walk.com_zmp["zmp"][:, k]) for k in range(2)])
            com = np.column_stack([np.interp(traj.time, tz, walk.com_zmp["com"][:, k]) for k in range(3)])
            ref = build_reference(sim, traj, feedforward=params.feedforward, zmp_xy=zmp, phases=walk.phases)
            passo_rtf, bare, fell, sim_s = 0.0, 0.0, False, 0.0
            for _ in range(args.repeat):
                res = simulate(sim, ref, params, zmp_ref=zmp, com_ref=com,
                               planned_final_stance=walk.final_stance)
                passo_rtf = max(passo_rtf, res.realtime_factor)
                fell, sim_s = res.fell, res.sim_time_s
                if not res.fell:
                    bare = max(bare, bare_rtf(sim, ref, params))
            if fell:  # a fall stops the run early: the bare loop would time another walk
                print(f"{name:12s} {stab:10s} {sim_s:6.1f} {passo_rtf:8.1f}x {'—':>9s} {'—':>8s} fell")
                continue
            frac = passo_rtf / bare
            worst = min(worst, frac)
            print(f"{name:12s} {stab:10s} {sim_s:6.1f} {passo_rtf:8.1f}x {bare:8.1f}x {frac:8.0%} {fell}")
    print(f"worst fraction of bare MuJoCo's speed {worst:.0%} vs goal {GOAL:.0%}: ratio {worst / GOAL:.2f} "
          f"({'met' if worst >= GOAL else 'NOT met'})")


if __name__ == "__main__":
    main()
