"""Centre of pressure in MuJoCo vs the planned ZMP: RMS and max error [m] over the demo walk.

Figure: RMS and max distance between the simulated centre of pressure (contact forces) and
the planned ZMP while the demo walk (``passo demo``'s route, bare floor) plays, for each
built-in robot and stabilizer mode.
Anchor (same run): the multibody ZMP of the planned joint trajectory itself
(``passo.balance.zmp_multibody_trajectory``, Kajita eq. 3.x) against the planned ZMP — the
part of the error that is already in the kinematic trajectory before any physics; the ratio
says how much MuJoCo's contacts and servos add. Target: RMS below 1.5 cm (a fifth of the
~7-8 cm sole length of these robots).
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from passo.balance import zmp_multibody_trajectory
from passo.robot import BUILTIN_ROBOTS, load_robot
from passo.simulation import SimulationParams, simulate_trajectory
from passo.simulation.scenarios import demo_walk

TARGET_RMS_M = 0.015


def planned_multibody_zmp_error(robot, walk) -> tuple[float, float]:
    traj = walk.trajectory
    Q = np.column_stack([traj.base, traj.reorder(robot.joint_names)])
    dt = np.diff(traj.time)
    V = np.zeros((len(Q), robot.model.nv))
    for i in range(len(Q) - 1):
        V[i] = pin.difference(robot.model, Q[i], Q[i + 1]) / dt[i]
    A = np.gradient(V, traj.time, axis=0)
    zmp = zmp_multibody_trajectory(robot, Q, V, A)
    ref = np.column_stack([np.interp(traj.time, walk.com_zmp["time"], walk.com_zmp["zmp"][:, k]) for k in range(2)])
    err = np.linalg.norm(zmp - ref, axis=1)
    err = err[np.isfinite(err)]
    return float(np.sqrt(np.mean(err**2))), float(err.max())


def main() -> None:
    print(f"{'robot':12s} {'stabilizer':10s} {'RMS [cm]':>8s} {'max [cm]':>8s} {'target RMS':>10s} "
          f"{'RMS/target':>10s} {'plan mbZMP RMS':>14s} {'plan max':>8s} {'RMS/plan':>8s}")
    for name in sorted(BUILTIN_ROBOTS):
        robot = load_robot(name)
        walk, _ = demo_walk(robot, "room", first_solution=True)
        a_rms, a_max = planned_multibody_zmp_error(robot, walk)
        for stab in ("off", "zmp", "dcm"):
            res, _ = simulate_trajectory(robot, walk.trajectory, SimulationParams(stabilizer=stab, keyframes=0),
                                         com_zmp=walk.com_zmp, phases=walk.phases,
                                         planned_final_stance=walk.final_stance)
            print(f"{name:12s} {stab:10s} {100 * res.cop_zmp_rms_m:8.2f} {100 * res.cop_zmp_max_m:8.2f} "
                  f"{100 * TARGET_RMS_M:9.1f}  {res.cop_zmp_rms_m / TARGET_RMS_M:10.2f} "
                  f"{100 * a_rms:13.2f}  {100 * a_max:8.2f} {res.cop_zmp_rms_m / a_rms:8.2f}"
                  + ("  FELL" if res.fell else ""))


if __name__ == "__main__":
    main()
