"""Realtime factor of the demo simulation (target >= 10x on this machine).

Figure: simulated seconds per wall-clock second of the physics loop while each built-in robot
plays the demo walk (``passo demo``'s route through the room, from the pipeline's own stages)
with the default settings (1 ms step, PD servos with feed-forward, contact sensing, fall
checks), with the stabilizer off and with the DCM stabilizer, on the bare floor (the whole
walk; with the furniture the current plans touch it and the run stops at the fall).
Anchor (same run): a bare loop of ``mujoco.mj_step`` on the same compiled model with constant
controls: MuJoCo's own speed with no passo work; the ratio says what control and measurement
cost. Timings are noisy on a machine shared with other jobs.
"""

from __future__ import annotations

import time

import mujoco

from passo.robot import BUILTIN_ROBOTS, load_robot
from passo.simulation import SimulationParams, simulate_trajectory
from passo.simulation.scenarios import demo_walk

TARGET = 10.0


def bare_step_rtf(sim, qpos, seconds: float = 3.0) -> float:
    m, d = sim.model, mujoco.MjData(sim.model)
    d.qpos[:] = qpos
    d.ctrl[:] = qpos[sim.qpos_adr]
    n = int(seconds / m.opt.timestep)
    t0 = time.perf_counter()
    for _ in range(n):
        mujoco.mj_step(m, d)
    return n * m.opt.timestep / (time.perf_counter() - t0)


def main() -> None:
    print(f"{'robot':12s} {'stabilizer':10s} {'sim s':>6s} {'RTF':>7s} {'target':>6s} {'RTF/target':>10s} "
          f"{'bare mj_step RTF':>16s} {'RTF/bare':>8s} fell")
    worst = float("inf")
    for name in sorted(BUILTIN_ROBOTS):
        robot = load_robot(name)
        walk, _ = demo_walk(robot, "room", first_solution=True)
        for stab in ("off", "dcm"):
            params = SimulationParams(stabilizer=stab, keyframes=0)
            res, sim = simulate_trajectory(robot, walk.trajectory, params, com_zmp=walk.com_zmp,
                                           phases=walk.phases, planned_final_stance=walk.final_stance)
            traj = walk.trajectory
            anchor = bare_step_rtf(sim, sim.qpos_from(traj.base[0], traj.reorder(sim.joint_names)[0]))
            worst = min(worst, res.realtime_factor)
            print(f"{name:12s} {stab:10s} {res.sim_time_s:6.1f} {res.realtime_factor:6.1f}x {TARGET:5.0f}x "
                  f"{res.realtime_factor / TARGET:10.2f} {anchor:15.1f}x {res.realtime_factor / anchor:8.2f} {res.fell}")
    print(f"worst realtime factor {worst:.1f}x vs target {TARGET:.0f}x: ratio {worst / TARGET:.2f} "
          f"({'met' if worst >= TARGET else 'NOT met'})")


if __name__ == "__main__":
    main()
