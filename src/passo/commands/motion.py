"""``passo motion``: plan a limb motion with the robot standing at a pose; write path.json."""

from __future__ import annotations

import argparse

import numpy as np

from passo.commands._common import (
    POSITIVE,
    add_package_path,
    add_robot,
    add_seed,
    add_world,
    cli_type,
    output_file,
    parse_floats,
    parse_pose2d,
    sdf_options,
)


def register(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    p = sub.add_parser(
        "motion", help="plan a limb motion (arm, leg, head) around obstacles; writes path.json",
        description="Plan one or more joint groups of a humanoid standing at --pose, the rest of "
        "the robot fixed, avoiding the world and self-collision (under the self-collision matrix). "
        "Plans with batched sphere checks, re-checks the final path exactly, writes path.json "
        "and a PNG beside it. Planners (OMPL names, case-insensitive): PRM, RRT, RRTConnect, "
        "pRRT, LazyRRT, KPIECE1, BKPIECE1, LBKPIECE1, EST, SBL, RRTstar, PRMstar.",
    )
    add_world(p)
    add_robot(p)
    p.add_argument("--pose", required=True, metavar="x,y,yaw", help="the robot's stance [m, m, rad]")
    p.add_argument("--group", required=True, help="planning group, e.g. left_arm (several: left_arm+head)")
    p.add_argument("--start", required=True, metavar="q,…", help="start joint values of the group [rad]")
    p.add_argument("--goal", required=True, metavar="q,…", help="goal joint values of the group [rad] (negative values as they are: --goal -1,0,…)")
    p.add_argument("--planner", default=None,
                   help="planner (default RRTConnect; with --kinodynamic SST, or RRT, KPIECE1, EST, PDST)")
    p.add_argument("--time-limit", type=cli_type(POSITIVE, "--time-limit"), default=5.0, metavar="S", help="planning time [s] (default 5)")
    p.add_argument("--validity", default="spheres", choices=("spheres", "exact"),
                   help="planning check: batched spheres with exact fallback (default) or exact only")
    p.add_argument("--resolution", type=cli_type(POSITIVE, "--resolution"), default=0.02, metavar="M",
                   help="voxel size of the world when W is a mesh or built-in [m] (default 0.02)")
    p.add_argument("--trajectory", metavar="CSV", help="also write the timed trajectory.csv")
    p.add_argument("--joint-limits", metavar="YAML",
                   help="joint_limits.yaml (arm_navigation/MoveIt) for the time parameterization")
    p.add_argument("--no-png", action="store_true", help="do not write the PNG beside path.json")
    k = p.add_argument_group("kinodynamic planning (docs/planning_control.md)")
    k.add_argument("--kinodynamic", action="store_true",
                   help="plan controls through MuJoCo (the rest of the robot welded in its stance)")
    k.add_argument("--control", default="torque", metavar="torque|acceleration",
                   help="what the planned controls are (default torque)")
    k.add_argument("--torque-limit", metavar="N[,…]", help="motor limits [N m] (default: the URDF's)")
    k.add_argument("--goal-tolerance", type=float, default=0.1, metavar="R",
                   help="goal region radius [rad] (default 0.1)")
    k.add_argument("--max-steps", type=int, default=20, metavar="N",
                   help="longest control, in 0.02 s propagation steps (default 20)")
    k.add_argument("--optimize", action="store_true",
                   help="keep improving the plan's duration until --time-limit (SST)")
    p.add_argument("-o", "--output", required=True, metavar="path.json", help="output file")
    add_package_path(p)
    add_seed(p)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from passo._io import write_json
    from passo.planning.limb import (
        LimbOptions,
        LimbSetup,
        check_group_values,
        group_joints,
        group_space,
        plan_limb_motion,
    )
    from passo.planning.limb_plot import plot_limb_plan
    from passo.planning.limb_world import resolve_world
    from passo.robot import load_robot

    out = output_file(args.output, "-o", (".json",))
    assert out is not None
    if not args.no_png:
        output_file(str(out.with_suffix(".png")), "the PNG beside -o", (".png",))
    output_file(args.trajectory, "--trajectory", (".csv",))
    if args.kinodynamic:
        from passo.planning.control.command import check_kinodynamic_args

        check_kinodynamic_args(args)  # before anything is loaded
    options = None if args.kinodynamic else LimbOptions(
        planner=args.planner or "RRTConnect", time_limit=args.time_limit, validity=args.validity,
        joint_limits=args.joint_limits)
    if args.joint_limits:
        from passo.planning.path.joint_limits import load_joint_limits

        load_joint_limits(args.joint_limits)  # a bad file fails before any planning
    pose = parse_pose2d(args.pose, "--pose")
    start = parse_floats(args.start, None, "--start")
    goal = parse_floats(args.goal, None, "--goal")
    robot = load_robot(args.robot, package_paths=args.package_path)
    space = group_space(robot, group_joints(robot, args.group))
    check_group_values(space, start, "--start")
    check_group_values(space, goal, "--goal")
    world = resolve_world(args.world, resolution=args.resolution, **sdf_options(args))
    if args.kinodynamic:
        from passo.planning.control.command import run_kinodynamic

        return run_kinodynamic(args, robot, world, pose, start, goal)
    setup = LimbSetup(robot, world, args.group, base_pose=pose)
    plan = plan_limb_motion(setup, np.array(start), np.array(goal), options, rng=args.seed)
    png = out.with_suffix(".png")
    if not args.no_png:
        plot_limb_plan(plan, png)
    if args.trajectory and plan.trajectory is not None:
        plan.trajectory.to_csv(args.trajectory)
    write_json(out, plan.to_dict())
    print(f"{plan.status.value}: {len(plan.path) if plan.path is not None else 0} waypoints, "
          f"length {plan.to_dict()['length']:.3f} rad, {plan.time_s:.2f} s → {out}")
    return 0 if plan.status.value == "exact" else 1
