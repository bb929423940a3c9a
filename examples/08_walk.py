"""Example 8: walking — a footstep list → LIP-3D pattern → whole-body joint trajectory → checks.

Run: ``.venv/bin/python examples/08_walk.py [ROBOT] [--generator lipm|preview] [-o OUT_DIR]``
(default ``passo-mini``, ``lipm``). Builds eight steps along an arc by hand (no world, no
footstep planner), generates the CoM/ZMP plan, solves the whole body at 200 Hz so the full
model's CoM follows it, checks the multibody ZMP and the joint limits, and writes
``trajectory.csv``, ``com_zmp.csv`` and the pictures into OUT_DIR (default ``walk-example``).
"""

from __future__ import annotations

import argparse
import os
from pathlib import Path

from passo.footsteps import arc_footsteps
from passo.report import plot_com_zmp_plane, plot_com_zmp_time
from passo.robot import load_robot
from passo.walking import (
    WalkingParams,
    WholeBodyIK,
    check_limits,
    check_zmp,
    correct_multibody_zmp,
    generate,
)
from passo.walking.lip import primitive_end_velocity, time_constant


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("robot", nargs="?", default="passo-mini")
    ap.add_argument("--generator", choices=("lipm", "preview"), default="lipm")
    ap.add_argument("-o", "--output", default="walk-example")
    args = ap.parse_args()
    os.environ.setdefault("MPLBACKEND", "Agg")
    out = Path(args.output)
    out.mkdir(parents=True, exist_ok=True)

    robot = load_robot(args.robot)
    spec = robot.humanoid
    params = WalkingParams(generator=args.generator)
    wb = WholeBodyIK(robot, params)
    z_c = wb.default_com_height()
    t_c = time_constant(z_c)
    vx, vy = primitive_end_velocity(0.03, spec.foot_separation / 2, params.single_support, t_c)
    print(f"{robot.name}: CoM height {z_c:.3f} m, T_c = {t_c:.3f} s; a 6 cm stride's primitive ends "
          f"with v = ({float(vx):.3f}, {float(vy):.3f}) m/s (eq. 9.17/9.18)")

    turn = 0.12 if spec.step_limits.has_yaw else 0.0
    steps = arc_footsteps(8, 0.8 * spec.step_limits.max_forward, spec.foot_separation, turn)
    plan = generate(steps, spec, params, com_height=z_c)
    print(f"{params.generator}: {len(plan.phase_list)} phases, {plan.time[-1]:.2f} s, {len(plan)} ticks; "
          f"planned ZMP at least {1000 * plan.zmp_margins().min():.1f} mm inside the support polygon")

    body = wb.solve(plan)
    print(f"whole body: full-model CoM within {1e6 * body.com_error.max():.1f} µm of the plan, feet within "
          f"{1e3 * max(e.max() for e in body.foot_error.values()):.3f} mm of their poses")
    zmp = check_zmp(robot, plan, body.q)
    print(f"multibody ZMP: {100 * zmp.fraction_outside:.1f} % of ticks outside, min margin {1e3 * zmp.min_margin:.1f} mm")
    plan, body, zmp = correct_multibody_zmp(robot, wb, plan, body)
    print(f"after Kajita's second stage: min margin {1e3 * zmp.min_margin:.1f} mm")
    lim = check_limits(robot, body.trajectory.positions, body.trajectory.joint_names, plan.dt)
    print(f"joint limits: positions {'inside' if lim.position_ok else 'OUTSIDE'}, fastest joint "
          f"{lim.worst_joint} at {lim.velocity_ratio:.2f} × its velocity limit")

    body.trajectory.to_csv(out / "trajectory.csv")
    plan.to_csv(out / "com_zmp.csv")
    plot_com_zmp_plane(plan, out / "com_zmp_plane.png", zmp_multibody=zmp.zmp)
    plot_com_zmp_time(plan, out / "com_zmp_time.png", zmp_multibody=zmp.zmp, margin=zmp.margin, required=zmp.required)
    print(f"wrote {out}/: trajectory.csv, com_zmp.csv, com_zmp_plane.png, com_zmp_time.png")


if __name__ == "__main__":
    main()
