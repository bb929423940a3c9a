"""``passo robot ROBOT [--srdf OUT] [--json]``: what a robot is, and its planning description."""

from __future__ import annotations

import argparse
import json
from typing import Any

from passo.commands._common import POSITIVE_INT, add_package_path, add_seed, cli_type, output_file


def register(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    p = sub.add_parser(
        "robot", help="what a robot is (DoF, joints, groups, legs, feet, soles); writes its SRDF",
        description="Load a URDF/xacro file or a built-in robot and describe it: degrees of freedom, "
        "joints with limits, planning groups, legs, feet, sole size, mass, height. --srdf writes the "
        "SRDF with the self-collision matrix (MoveIt Setup Assistant's method).",
    )
    p.add_argument("robot", metavar="ROBOT", help="URDF or xacro file, or built-in robot name")
    p.add_argument("--srdf", metavar="OUT", help="write the SRDF (groups, standing state, virtual joint, "
                   "self-collision matrix) to OUT")
    p.add_argument("--json", action="store_true", help="print the description as JSON")
    p.add_argument("--samples", type=cli_type(POSITIVE_INT, "--samples"), default=10_000,
                   help="random configurations for the self-collision matrix (default 10000)")
    p.add_argument("--frames", metavar="OUT", help="write the frame tree (.dot, .png, .svg or .pdf)")
    p.add_argument("--overrides", metavar="FILE", help="TOML file with what the humanoid description "
                   "cannot infer (legs, feet, soles, standing joints)")
    p.add_argument("--xacro-arg", action="append", default=[], metavar="NAME:=VALUE",
                   help="value of a xacro argument (repeatable)")
    add_package_path(p)
    add_seed(p)
    p.set_defaults(func=run)


def parse_xacro_args(items: list[str]) -> dict[str, str]:
    """``["a:=1", "b:=x"]`` → ``{"a": "1", "b": "x"}``."""
    from passo.errors import InvalidArgument

    out = {}
    for item in items:
        name, sep, value = item.partition(":=")
        if not sep or not name.strip():
            raise InvalidArgument(f"--xacro-arg takes NAME:=VALUE, got {item!r}")
        out[name.strip()] = value
    return out


def robot_summary(robot: Any) -> dict[str, Any]:
    """The ``--json`` object of DESIGN.md."""
    from passo.robot.srdf import planning_groups

    spec = robot.humanoid
    return {
        "name": robot.name,
        "urdf": str(robot.urdf_path),
        "mass": spec.mass,
        "height": spec.height,
        "joints": [{"name": n, "type": robot.joint_types[n], "lower": float(lo), "upper": float(hi)}
                   for n, lo, hi in zip(robot.joint_names, robot.lower, robot.upper, strict=True)],
        "groups": {g.name: list(g.joints) for g in planning_groups(robot).values()},
        "legs": {side: {"joints": list(leg.joints), "foot": leg.foot_frame,
                        "sole": [[float(x), float(y)] for x, y in leg.sole]}
                 for side, leg in spec.legs.items()},
        "standing": dict(spec.standing),
    }


def _z(v: float) -> float:
    """``v`` with tiny values shown as 0 (not -0.000)."""
    return 0.0 if abs(v) < 5e-4 else float(v)


def _table(robot: Any) -> str:
    from passo.robot.srdf import planning_groups

    spec = robot.humanoid
    lines = [f"robot {robot.name}  ({robot.urdf_path})",
             f"  DoF: {len(robot.joint_names)} joints + 6 floating base   mass {spec.mass:.3f} kg   "
             f"height {spec.height:.3f} m   leg length {spec.leg_length:.3f} m",
             "  joints:"]
    w = max(len(n) for n in robot.joint_names)
    for n, lo, hi, v, e in zip(robot.joint_names, robot.lower, robot.upper, robot.velocity_limit,
                               robot.effort_limit, strict=True):
        lines.append(f"    {n:<{w}}  {robot.joint_types[n]:<10} [{lo:+.3f}, {hi:+.3f}]  "
                     f"vel {v:.2f}  effort {e:.2f}  standing {_z(spec.standing[n]):+.3f}")
    lines.append("  groups:")
    for g in planning_groups(robot).values():
        chain = f" ({g.chain[0]} -> {g.chain[1]})" if g.chain else ""
        lines.append(f"    {g.name}{chain}: {', '.join(g.joints)}")
    lines.append(f"  pelvis: {spec.pelvis}")
    for side, leg in spec.legs.items():
        lines.append(f"  {side} leg: {', '.join(leg.joints)}; foot {leg.foot_frame}; "
                     f"sole {leg.sole_size[0]:.3f} x {leg.sole_size[1]:.3f} m")
    sl = spec.step_limits
    lines.append(f"  foot separation {spec.foot_separation:.3f} m; steps: forward {sl.max_forward:.3f}, "
                 f"backward {sl.max_backward:.3f}, turn {'±' if sl.has_yaw else 'none'}"
                 + (f" in {sl.max_turn_in:.2f} / out {sl.max_turn_out:.2f} rad" if sl.has_yaw else ""))
    return "\n".join(lines)


def run(args: argparse.Namespace) -> int:
    import numpy as np

    from passo.robot import load_robot
    from passo.validate import check_memory

    output_file(args.srdf, "--srdf")
    output_file(args.frames, "--frames", (".dot", ".gv", ".png", ".svg", ".pdf"))
    robot = load_robot(args.robot, package_paths=args.package_path, overrides=args.overrides,
                       xacro_args=parse_xacro_args(args.xacro_arg))
    if args.srdf:
        from passo.robot.srdf import planning_description, write_srdf

        # the random configurations are drawn at once: samples × nq doubles
        check_memory(8.0 * args.samples * robot.model.nq, f"--samples {args.samples}",
                     "lower --samples (MoveIt's default is 10000)")

        pd = planning_description(robot, samples=args.samples, rng=np.random.default_rng(args.seed))
        write_srdf(args.srdf, pd)
    if args.frames:
        from passo.robot.frames import write_frame_tree

        write_frame_tree(robot, args.frames)
    if args.json:
        print(json.dumps(robot_summary(robot), indent=2))
    else:
        print(_table(robot))
        if args.srdf:
            counts = pd.matrix.counts()
            print(f"  SRDF written to {args.srdf}: " + ", ".join(f"{k} {v}" for k, v in counts.items()))
    return 0
