"""``passo demo [-o DIR]``: the whole pipeline on the built-in world and robot, into DIR.

The built-in ``room`` (a partition with a 0.45 m doorway, a table and boxes; its demo route
turns through the doorway) walked by the 6-DoF humanoid ``passo-mini``: the world's octree,
floor map and pictures (:func:`passo.world.report.build_world_demo`), the start and goal
checked, footsteps (ARA*, first solution: the same on every machine), the LIPM walk, the
whole-body trajectory at 200 Hz, the checks, the MuJoCo simulation and ``report.html`` —
everything :func:`passo.pipeline.run_demo` does. Exit 0 when every check passed and the robot
stayed up (``summary.json``'s ``status`` is ``"ok"``), 1 when one failed (the directory is
written all the same), 2 on bad input.
"""

from __future__ import annotations

import argparse
import sys

from passo.commands._common import POSITIVE, add_seed, cli_type
from passo.commands.walk import sim_verdict


def register(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    p = sub.add_parser("demo", help="the whole pipeline on the built-in world and robot; writes DIR (default passo-demo/)",
                       description="Run passo end to end on the built-in room (a route that turns through a "
                       "0.45 m doorway) with the built-in 6-DoF humanoid: world octree and floor map, "
                       "footsteps, LIPM walk, whole-body trajectory, checks, MuJoCo simulation, report.html.")
    p.add_argument("-o", "--output", default="passo-demo", metavar="DIR", help="output directory")
    p.add_argument("--world", default="room", metavar="W", help="built-in world (default room)")
    p.add_argument("--robot", default="passo-mini", metavar="R", help="built-in robot or URDF (default passo-mini)")
    p.add_argument("--generator", choices=("lipm", "preview"), default="lipm", help="walking pattern generator")
    p.add_argument("--resolution", type=cli_type(POSITIVE, "--resolution"), default=0.02, metavar="M",
                   help="octree voxel and floor cell size of the world pictures [m] (default 0.02)")
    p.add_argument("--no-simulate", action="store_true", help="skip the MuJoCo simulation")
    p.add_argument("--world-only", action="store_true", help="only the world stages (octree, floor map, pictures)")
    add_seed(p)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from passo._io import check_output_dir

    check_output_dir(args.output, "-o")
    if args.world_only:
        from passo._io import atomic_dir
        from passo.world.report import build_world_demo

        with atomic_dir(args.output) as tmp:
            written = build_world_demo(args.world, tmp, resolution=args.resolution, echo=print)
        print(f"wrote {args.output}/: " + ", ".join(p.name for p in written))
        return 0
    import time

    from passo.pipeline import run_demo

    t0 = time.perf_counter()
    outcome = run_demo(args.output, world=args.world, robot=args.robot, simulate=not args.no_simulate,
                       generator=args.generator, world_resolution=args.resolution, echo=print)
    s = outcome.summary
    sim = s.get("simulation")
    print(f"walk: {s['steps']} steps, {s['duration_s']:.1f} s ({s['generator']}); multibody ZMP margin "
          f"{1000 * s['zmp_margin_min_m']:.1f} mm; collision-free: {s['collision_free']}"
          + (f" ({', '.join('–'.join(p) for p in s['checks']['collision_pairs'])})" if not s["collision_free"] else "")
          + f"; joint limits: {s['checks']['joint_limits_ok']}"
          + (f"; simulation: {sim_verdict(sim)}" if isinstance(sim, dict) else "")
          + f"; status: {s['status']}")
    print(f"wrote {outcome.out_dir}/ in {time.perf_counter() - t0:.1f} s (open report.html)")
    if s["status"] != "ok":
        from passo.walk_status import describe_failures

        print(f"passo demo: {s['status']}: {describe_failures(s.get('failed_checks', []), s)}; "
              "see summary.json and report.html", file=sys.stderr)
        return 1
    return 0
