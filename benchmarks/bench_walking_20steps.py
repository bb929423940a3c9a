"""A 20-step walk, pattern generation + whole-body IK at 200 Hz: target ≤ 0.5 s.

For both built-in robots and both generators: the time of :func:`passo.walking.generate`
plus :meth:`passo.walking.WholeBodyIK.solve` on 20 steps (turning 0.1 rad per step where the
legs can turn), best of 3 runs, and its ratio to the 0.5 s target. The anchor measured in the
same run is the textbook way: Kajita's numerical whole-body IK
(:func:`passo.kinematics.solve_ik`, both feet and the CoM as targets, free base, warm-started
from the previous tick) on 100 ticks of the same plan, extrapolated to all ticks. The machine
is shared: timings are noisy.

Run: ``.venv/bin/python benchmarks/bench_walking_20steps.py``
"""

from __future__ import annotations

import time

import numpy as np
import pinocchio as pin

from passo.footsteps import arc_footsteps

TARGET_S = 0.5


def numerical_anchor(robot, wb, plan, q0: np.ndarray, ticks: int = 100) -> float:
    """Seconds Kajita's numerical IK would take for the whole plan (timed on ``ticks`` ticks)."""
    from passo.kinematics import ComTarget, FrameTarget, IKOptions, solve_ik

    feet = wb.foot_targets(plan)
    frames = {s: robot.humanoid.legs[s].foot_frame for s in ("left", "right")}
    idx = np.linspace(0, len(plan) - 1, ticks).astype(int)
    q = q0.copy()
    opts = IKOptions(tol=1e-6)
    data = robot.model.createData()
    t0 = time.perf_counter()
    for i in idx:
        targets = [FrameTarget(frames[s], pin.SE3(feet[s][i])) for s in ("left", "right")]
        targets.append(ComTarget(plan.com[i]))
        q = solve_ik(robot, q, targets, free_base=True, options=opts, data=data).q
    return (time.perf_counter() - t0) / ticks * len(plan)


def main() -> None:
    from passo.robot import BUILTIN_ROBOTS, load_robot
    from passo.walking import WalkingParams, WholeBodyIK, generate

    print(f"20-step walk (pattern + whole-body IK at 200 Hz), best of 3; target ≤ {TARGET_S} s")
    for name in BUILTIN_ROBOTS:
        robot = load_robot(name)
        spec = robot.humanoid
        turn = 0.1 if spec.step_limits.has_yaw else 0.0
        fs = arc_footsteps(20, 0.8 * spec.step_limits.max_forward, spec.foot_separation, turn)
        for gen in ("lipm", "preview"):
            params = WalkingParams(generator=gen)
            wb = WholeBodyIK(robot, params)
            z_c = wb.default_com_height()
            best = np.inf
            for _ in range(3):
                t0 = time.perf_counter()
                plan = generate(fs, spec, params, com_height=z_c)
                res = wb.solve(plan)
                best = min(best, time.perf_counter() - t0)
            anchor = numerical_anchor(robot, wb, plan, res.q[0])
            print(f"{name:10s} {gen:7s}: {best:.3f} s for {len(plan)} ticks ({plan.time[-1]:.1f} s of walk), "
                  f"ratio to target {best / TARGET_S:.2f} ({'met' if best <= TARGET_S else 'NOT met'}); "
                  f"CoM error max {1e6 * res.com_error.max():.2f} µm; numerical per-tick IK (anchor) "
                  f"{anchor:.2f} s extrapolated, anchor/passo {anchor / best:.1f}x")


if __name__ == "__main__":
    main()
