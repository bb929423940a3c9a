"""Kinodynamic planning: controls instead of paths, propagated by RK4 or by MuJoCo.

1. The second-order car (problem (a)) around a wall with every control planner: status,
   planning time, the plan's duration, and the open-loop replay's verdict.
2. passo-mini's shoulder as a pendulum (problem (c)): a 0.05 N m motor lifts the arm 0.64 rad
   at most while holding it, so the plan swings it — planned with SST in MuJoCo, replayed
   open loop in MuJoCo, written as ``passo-kino/swing.json`` and ``swing.png``.
3. Problem (b): the geometric plan of the shoulder and elbow, time-parameterized, asks for
   more torque than the motors have; the control plan does not.

Run: ``.venv/bin/python examples/13_kinodynamic.py``
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from passo._io import write_json
from passo.planning.control import car_problem, control_planner_names, make_control_planner
from passo.planning.control.command import kinodynamic_dict
from passo.planning.control.plot import plot_control_plan
from passo.planning.control.problems import (
    ARM_GOAL,
    ARM_START,
    ARM_TORQUE,
    arm_torque_problem,
    swing_problem,
)
from passo.planning.control.replay import replay, verify_plan
from passo.planning.limb import LimbOptions, plan_limb_motion


def car() -> None:
    p = car_problem(cost_threshold=np.inf)  # SST: stop at the first plan here
    for name in control_planner_names():
        r = make_control_planner(name, rng=0).solve(p, 20.0)
        ok = verify_plan(p, r).ok if r.states is not None else False
        print(f"car    {name:8s} {r.status.value:8s} {r.stats.time_s:6.2f} s planning, "
              f"{r.duration:5.1f} s of motion, replay {'in the goal' if ok else '-'}")


def swing(out: Path) -> None:
    p = swing_problem()
    setup = p.meta["setup"]
    r = make_control_planner("SST", rng=0).solve(p, 5.0)  # improves until the time limit
    check = verify_plan(p, r, setup.collision_free_exact) if r.states is not None else None
    out.mkdir(exist_ok=True)
    write_json(out / "swing.json", kinodynamic_dict(setup, p, r, check))
    if r.states is not None and check is not None:
        plot_control_plan(p, replay(p.propagator, p.start, r.controls, r.durations), r.controls,
                          r.durations, out / "swing.png", "SST: the shoulder swings up")
        print(f"swing  SST {r.status.value}: {r.duration:.2f} s of motion "
              f"({len(r.solutions)} plans, each shorter than the last), replay ends "
              f"{check.goal_distance:.3f} rad from the goal → {out / 'swing.json'}")


def torque_limits() -> None:
    p = arm_torque_problem()
    setup = p.meta["setup"]
    plan = plan_limb_motion(setup.limb, ARM_START, ARM_GOAL, LimbOptions(), rng=0)
    if plan.trajectory is None:
        return
    tr = plan.trajectory
    cols = [tr.joint_names.index(j) for j in setup.joint_names]
    need = np.abs(setup.required_torques(tr.time, tr.positions[:, cols])).max(axis=0)
    r = make_control_planner("RRT", rng=0).solve(p, 20.0)
    used = np.abs(r.controls).max(axis=0) if r.controls is not None else np.full(2, np.nan)
    print(f"arm    motors {ARM_TORQUE} N m; the geometric plan needs {np.round(need, 3)} N m, "
          f"the control plan ({r.status.value}) uses {np.round(used, 3)} N m")


def main() -> None:
    car()
    swing(Path("passo-kino"))
    torque_limits()


if __name__ == "__main__":
    main()
