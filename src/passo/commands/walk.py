"""``passo walk``: the whole pipeline on a scenario file, or on a world, a robot and two poses.

``passo walk SCENARIO.toml [-o DIR]`` or ``passo walk --world W --robot R --start x,y,yaw
--goal x,y,yaw [-o DIR] [--simulate]`` writes the walk directory (DESIGN.md): footsteps.json,
trajectory.csv, com_zmp.csv, summary.json, report.html and the PNGs (and sim.json when
simulated). Exit status 0 when every check passes, 1 when the walk was written but a check
failed (ZMP margin, collision, joint limits, or a fall in the simulation), 2 on bad input
(nothing is written then). ``--mcap OUT`` also writes the walk as a ROS 2 bag
(:func:`passo.export.export_ros2`, as ``passo export``).
"""

from __future__ import annotations

import argparse
import os
import sys

from passo.commands._common import (
    add_package_path,
    add_sdf_options,
    add_seed,
    parse_pose2d,
    sdf_options,
)
from passo.errors import InvalidArgument, OutputError


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        "walk",
        help="the whole pipeline: footsteps, LIPM walk, whole-body trajectory, checks, report",
        description="Plan footsteps from start to goal, generate a balanced walk (LIPM primitives "
        "or ZMP preview control), turn it into a whole-body joint trajectory at the control "
        "rate, check it (multibody ZMP in the support polygon, collisions, joint limits) and "
        "write the walk directory with report.html. Give a SCENARIO.toml, or --world, "
        "--robot, --start and --goal. Exit 0 when every check passes, 1 when one fails (the "
        "directory is still written), 2 on bad input.",
    )
    p.add_argument("scenario", nargs="?", metavar="SCENARIO.toml", help="scenario file (TOML)")
    p.add_argument("--world", metavar="W", help="mesh (.obj .stl .ply .off .dae), OctoMap .bt, Gazebo .sdf/.world "
                   "or model folder, or built-in world")
    p.add_argument("--robot", metavar="R", help="URDF or xacro file, or built-in robot name")
    p.add_argument("--start", metavar="x,y,yaw", help="start stance [m, m, rad]")
    p.add_argument("--goal", metavar="x,y,yaw", help="goal stance [m, m, rad]")
    p.add_argument("-o", "--output", metavar="DIR", help="walk directory (default: the scenario's "
                   "[output] dir, or passo-walk/)")
    p.add_argument("--generator", choices=("lipm", "preview"), help="walking pattern generator "
                   "(default: the scenario's, else lipm)")
    p.add_argument("--simulate", action="store_true", help="also run the MuJoCo simulation (sim.json)")
    p.add_argument("--mcap", metavar="OUT.mcap", help="also write the walk as a ROS 2 bag (as passo export)")
    add_sdf_options(p)
    add_package_path(p)
    add_seed(p)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from passo.pipeline import run_scenario
    from passo.scenario import load_scenario, scenario_from_options
    from passo.walking import WalkingParams

    if args.mcap and not os.path.isdir(os.path.dirname(os.path.abspath(args.mcap))):
        raise OutputError(f"--mcap {args.mcap}: its folder does not exist; create it first")

    if args.scenario:
        given = [f"--{k}" for k in ("world", "robot", "start", "goal") if getattr(args, k)]
        if given:
            raise InvalidArgument(f"give either SCENARIO.toml or {', '.join(given)}, not both")
        from dataclasses import replace
        from pathlib import Path

        scenario = load_scenario(args.scenario)
        if args.generator:
            scenario = replace(scenario, walking=scenario.walking.with_(generator=args.generator))
        if args.package_path:
            extra = [str(Path(p).resolve()) for p in args.package_path]
            robot = dict(scenario.robot, package_path=[*scenario.robot.get("package_path", []), *extra])
            scenario = replace(scenario, robot=robot)
    else:
        missing = [f"--{k}" for k in ("world", "robot", "start", "goal") if not getattr(args, k)]
        if missing:
            raise InvalidArgument("passo walk needs a SCENARIO.toml or --world W --robot R --start x,y,yaw "
                                  f"--goal x,y,yaw; missing {', '.join(missing)}")
        scenario = scenario_from_options(
            args.world, args.robot, parse_pose2d(args.start, "--start"), parse_pose2d(args.goal, "--goal"),
            package_paths=args.package_path, simulate=args.simulate, seed=args.seed,
            out_dir=args.output or "passo-walk", walking=WalkingParams(generator=args.generator or "lipm"))
    if sdf_options(args):  # SDF worlds: --model-path / --geometry
        from dataclasses import replace as _replace

        scenario = _replace(scenario, world={**scenario.world, **sdf_options(args)})
    from passo._io import check_output_dir

    check_output_dir(args.output or scenario.output.dir, "-o" if args.output else "[output] dir")
    outcome = run_scenario(scenario, args.output, simulate=True if args.simulate else None)
    status = report_outcome(outcome)
    if args.mcap:
        from passo._io import staged_path
        from passo.export import export_ros2

        # the walk directory is published with the bag, at the end of the command
        assert outcome.out_dir is not None
        print(f"wrote {export_ros2(str(staged_path(outcome.out_dir)), mcap=args.mcap).mcap}")
    return status


def report_outcome(outcome: object) -> int:
    """Print where the walk went and how its checks came out; the exit status."""
    from passo.walk_status import describe_failures

    s = outcome.summary  # type: ignore[attr-defined]
    sim = s.get("simulation")
    print(f"walk: {s['steps']} steps, {s['duration_s']:.2f} s ({s['generator']}); ZMP margin "
          f"{1000 * s['zmp_margin_min_m']:.1f} mm; collision-free: {s['collision_free']}; "
          f"joint limits: {s['checks']['joint_limits_ok']}"
          + (f"; simulation: {sim_verdict(sim)}" if isinstance(sim, dict) else "")
          + f"; status: {s['status']}")
    print(f"wrote {outcome.out_dir}/ (open report.html)")  # type: ignore[attr-defined]
    if s["status"] != "ok":
        print(f"passo walk: {s['status']}: {describe_failures(s.get('failed_checks', []), s)}; "
              "see summary.json and report.html", file=sys.stderr)
        return 1
    return 0


def sim_verdict(sim: dict) -> str:
    if sim.get("error"):
        return "could not run"
    if sim.get("fell"):
        return "fell"
    return f"stayed up, final stance {1000 * float(sim.get('goal_error_m', float('nan'))):.0f} mm from the plan"
