"""``passo simulate DIR``: run the physics simulation of a walk directory."""

from __future__ import annotations

import argparse
import json
import sys

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

from passo.commands._common import POSITIVE, Range, add_package_path, add_seed, cli_type
from passo.errors import FileMissing, ScenarioError


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        "simulate", help="run the MuJoCo simulation of a walk directory",
        description="Play a walk directory's trajectory.csv on the robot in MuJoCo (PD joint servos, "
        "free base, floor and obstacles); write sim.json, plots and keyframes into DIR. Exit 0 when "
        "the robot stayed up and ended within 5 cm (goal_tolerance_m) of the planned final stance, "
        "1 when it fell or ended further away, 2 on bad input.",
    )
    p.add_argument("dir", metavar="DIR", help="walk directory (from passo walk / passo demo)")
    p.add_argument("--config", metavar="FILE.toml",
                   help="a TOML file whose [simulation] table (or top level) sets the options")
    p.add_argument("--stabilizer", choices=("auto", "off", "zmp", "dcm"),
                   help="balance feedback at the ankles (default auto: dcm for a life-size robot, off for a small one)")
    p.add_argument("--feedforward", choices=("none", "velocity", "torque"), help="servo feed-forward")
    p.add_argument("--timestep", type=cli_type(POSITIVE, "--timestep"), help="physics step [s] (default 0.001)")
    p.add_argument("--kp", type=cli_type(Range(lo=0.0), "--kp"), help="pgain of every joint [N m/rad]")
    p.add_argument("--kd", type=cli_type(Range(lo=0.0), "--kd"), help="dgain of every joint [N m s/rad]")
    p.add_argument("--obstacles", choices=("auto", "boxes", "mesh", "none"),
                   help="world obstacles: octree boxes, mesh pieces, auto (mesh if any) or none")
    p.add_argument("--no-render", action="store_true", help="skip the keyframe pictures")
    add_package_path(p)
    add_seed(p)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from pathlib import Path

    from passo.simulation import SimulationParams, simulate_walk_dir

    d = Path(args.dir)
    if not d.is_dir():
        raise FileMissing(d, "walk directory")
    from passo._io import check_output_file

    check_output_file(d / "sim.json", "DIR")
    table: dict = {}
    if args.config:
        try:
            with open(args.config, "rb") as f:
                data = tomllib.load(f)
        except FileNotFoundError as e:
            raise FileMissing(args.config, "simulation config") from e
        except (tomllib.TOMLDecodeError, UnicodeDecodeError) as e:
            raise ScenarioError(f"{args.config} is not valid TOML ({e})") from e
        section = data.get("simulation", data)
        if not isinstance(section, dict):
            raise ScenarioError(f"{args.config}: [simulation] must be a table, got {section!r}")
        table = dict(section)
    for key in ("stabilizer", "feedforward", "timestep", "kp", "kd", "obstacles"):
        if getattr(args, key) is not None:
            table[key] = getattr(args, key)
    if args.no_render:
        table["render"] = False
    params = SimulationParams.from_dict(table)
    result = simulate_walk_dir(args.dir, params, package_paths=args.package_path)
    out = result.to_json()
    out.pop("params", None)
    print(json.dumps({k: out[k] for k in ("status", "fell", "final_base", "goal_error_m", "max_tilt_rad",
                                          "realtime_factor", "stabilizer", "cop_zmp_error_rms_m")}))
    if result.status != "ok":
        from passo.walk_status import describe_failures, simulation_failures

        print(f"passo simulate: {describe_failures(simulation_failures(out), {'simulation': out})}; "
              f"see {args.dir}/sim.json", file=sys.stderr)
        return 1
    return 0
