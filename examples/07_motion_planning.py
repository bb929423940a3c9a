"""Sampling-based motion planning: an abstract problem, then a humanoid arm around a box.

1. A point through a narrow passage with every planner (status, time, checks, path length).
2. The built-in passo-mini humanoid, standing, moves its left arm around a box; the path is
   simplified, re-checked exactly, time-parameterized and written as ``path.json``,
   ``trajectory.csv`` and a PNG in ``passo-motion/``.

Run: ``.venv/bin/python examples/07_motion_planning.py``
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from passo._io import write_json
from passo.planning import MotionProblem, RealVectorSpace, make_planner, planner_names
from passo.planning.benchmark.problems import ARM_GOAL, ARM_START, load_problem
from passo.planning.limb import LimbOptions, plan_limb_motion
from passo.planning.limb_plot import plot_limb_plan


def narrow_passage() -> None:
    space = RealVectorSpace([0, 0], [1, 1])

    def is_valid(x: np.ndarray) -> np.ndarray:
        wall = np.abs(x[:, 0] - 0.5) < 0.06
        gap = np.abs(x[:, 1] - 0.5) < 0.05
        return ~(wall & ~gap)

    problem = MotionProblem(space, is_valid, [0.1, 0.1], [0.9, 0.9], cost_threshold=np.inf)
    for name in planner_names():
        r = make_planner(name, rng=0).solve(problem, 2.0)
        print(f"{name:11s} {r.status.value:8s} {r.stats.time_s:6.3f} s  "
              f"{r.stats.state_checks:6d} checks in {r.stats.validity_calls:5d} calls  "
              f"length {r.length:.3f}")


def humanoid_arm(out: Path) -> None:
    bp = load_problem("arm_box")  # passo-mini, left arm, a box in the way
    setup = bp.problem.is_valid.__self__
    plan = plan_limb_motion(setup, ARM_START, ARM_GOAL, LimbOptions(planner="RRTConnect"), rng=0)
    out.mkdir(exist_ok=True)
    write_json(out / "path.json", plan.to_dict())
    if plan.trajectory is not None:
        plan.trajectory.to_csv(out / "trajectory.csv")
    plot_limb_plan(plan, out / "path.png")
    print(f"arm: {plan.status.value}, {len(plan.path) if plan.path is not None else 0} "
          f"waypoints, exact re-check {'passed' if plan.exact_valid else 'failed'}, "
          f"{plan.time_s:.2f} s → {out}/")


def main() -> None:
    narrow_passage()
    humanoid_arm(Path("passo-motion"))


if __name__ == "__main__":
    main()
