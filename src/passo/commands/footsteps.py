"""``passo footsteps``: a footstep plan between two robot poses on a world.

Writes ``footsteps.json`` (DESIGN.md contract) and a PNG of the plan on the floor map (beside
it, same name with ``.png``, unless ``--png`` names another file or ``--no-png``). Exit status 0
with a plan, 1 when the search ended without one (``infeasible`` / ``timeout``; the file still
says so), 2 on bad input.
"""

from __future__ import annotations

import argparse
from dataclasses import replace

from passo.commands._common import (
    POSITIVE,
    Range,
    add_package_path,
    add_robot,
    add_seed,
    add_world,
    cli_type,
    output_file,
    parse_pose2d,
    sdf_options,
)


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        "footsteps",
        help="footstep plan between two robot poses (ARA* on a footstep lattice)",
        description="Plan alternating footsteps from the start pose to the goal pose with anytime "
        "ARA* (Hornung et al.'s footstep planner), and write footsteps.json and a PNG. Exit 0 "
        "with a plan, 1 without one (infeasible or timeout), 2 on bad input.",
    )
    add_world(p)
    add_robot(p)
    p.add_argument("--start", required=True, metavar="x,y,yaw", help="start robot pose [m, m, rad]")
    p.add_argument("--goal", required=True, metavar="x,y,yaw", help="goal robot pose [m, m, rad]")
    p.add_argument("-o", "--output", required=True, metavar="PLAN.json", help="footsteps.json to write")
    p.add_argument("--resolution", type=cli_type(POSITIVE, "--resolution"), default=0.02, metavar="M",
                   help="floor map cell size [m] when W is a mesh (default 0.02)")
    p.add_argument("--time-limit", type=cli_type(POSITIVE, "--time-limit"), default=None, metavar="S",
                   help="wall-clock limit of the search [s] (default none: the search stops on "
                   "--max-expansions, so the plan is the same on any machine; the anchor used 7 s)")
    p.add_argument("--max-expansions", type=cli_type(Range(lo=1, integer=True), "--max-expansions"),
                   default=None, metavar="N",
                   help="work budget of the anytime search: states expanded over all its ε "
                   "iterations (default 7 000 000); the same budget gives the same plan"),
    p.add_argument("--initial-epsilon", type=cli_type(Range(lo=1.0), "--initial-epsilon"), default=8.0, metavar="E",
                   help="ARA* initial inflation ε (default 8; 1 = optimal A*)")
    p.add_argument("--first-solution", action="store_true",
                   help="stop at the first solution (weighted A* with ε = --initial-epsilon)")
    p.add_argument("--forward", action="store_true", help="search from the start (default: backward)")
    p.add_argument("--heuristic", default="path_cost",
                   choices=("euclidean", "euclidean_step", "path_cost", "stance", "stance_path", "stance_heading",
                            "heading_lattice"),
                   help="default path_cost (see docs/footsteps.md)")
    p.add_argument("--collision-check", default="recursive",
                   choices=("recursive", "circumcircle", "incircle"), help="default recursive")
    p.add_argument("--cell-size", type=cli_type(Range(lo=1e-4), "--cell-size"), default=0.01, metavar="M",
                   help="lattice cell [m] (0.01)")
    p.add_argument("--angle-bins", type=cli_type(Range(lo=4, hi=4096, integer=True, even=True), "--angle-bins"),
                   default=64, metavar="N", help="heading bins, even, 4 … 4096 (64)")
    p.add_argument("--footstep-set", metavar="FILE", help="footstep set (.json/.yaml, anchor layout)")
    p.add_argument("--3d", dest="three_d", action="store_true",
                   help="plan on the height map: flat soles, step up/down within the robot's limits; "
                   "the floor map then has standing surfaces (stair treads, platforms free at their "
                   "tops, obstacles within the robot's height above them occupied)")
    p.add_argument("--flat-tolerance", type=cli_type(POSITIVE, "--flat-tolerance"), default=0.01, metavar="M",
                   help="3D: largest height spread under a sole [m] (0.01)")
    p.add_argument("--max-step-height", type=cli_type(Range(lo=0.0), "--max-step-height"), metavar="M",
                   help="3D: step up/down limit [m] instead of the robot's own (e.g. a URDF's "
                   "conservative estimate)")
    p.add_argument("--margin", type=cli_type(Range(lo=0.0), "--margin"), default=0.0, metavar="M",
                   help="ground added around the world's bounds [m] (a model without a floor, "
                   "e.g. a staircase: room to start in front of it); default 0")
    p.add_argument("--png", metavar="OUT.png", help="where to draw the plan (default: beside -o)")
    p.add_argument("--no-png", action="store_true", help="do not draw the plan")
    add_package_path(p)
    add_seed(p)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from passo.footsteps import FootSpec, FootstepPlanner, FootstepPlannerParams, load_footstep_set
    from passo.robot import load_robot
    from passo.world import load_world

    start = parse_pose2d(args.start, "--start")
    goal = parse_pose2d(args.goal, "--goal")
    out = output_file(args.output, "-o")
    assert out is not None
    png = None if args.no_png else output_file(args.png, "--png", (".png",)) if args.png else out.with_suffix(".png")
    if png is not None:
        output_file(str(png), "--png", (".png",))
    budget = {} if args.max_expansions is None else {"max_expansions": args.max_expansions}
    params = FootstepPlannerParams(
        cell_size=args.cell_size, num_angle_bins=args.angle_bins, collision_check=args.collision_check,
        heuristic=args.heuristic, initial_epsilon=args.initial_epsilon, time_limit=args.time_limit,
        until_first_solution=args.first_solution, forward_search=args.forward, three_d=args.three_d,
        flat_tolerance=args.flat_tolerance, **budget,
    )
    step_h = args.max_step_height
    robot = load_robot(args.robot, package_paths=args.package_path)
    spec = FootSpec.from_humanoid(robot.humanoid, name=robot.name)
    if step_h is not None:
        spec = replace(spec, max_step_up=step_h, max_step_down=step_h)
    fset = load_footstep_set(args.footstep_set, spec) if args.footstep_set else None
    is_bt = str(args.world).lower().endswith(".bt")
    world = load_world(args.world) if is_bt else load_world(args.world, resolution=args.resolution,
                                                            **sdf_options(args))
    surfaces = None
    if args.three_d:  # a band of the robot's height (and 10 %) above each surface; its step as edges
        from passo.world.floor_projection import SurfaceBand

        body = 1.1 * float(getattr(robot.humanoid, "height", 0.0)) or SurfaceBand.body_height
        surfaces = SurfaceBand(body_height=body, max_step=max(spec.max_step_up, spec.max_step_down))
    floor_map = world.floor_map(resolution=max(args.resolution, float(world.resolution)),
                                surfaces=surfaces, margin=args.margin)
    planner = FootstepPlanner(floor_map, spec, params, footstep_set=fset)
    plan = planner.plan(start, goal)
    if png is not None:
        from passo.footsteps.plot import plot_footstep_plan

        plot_footstep_plan(plan, floor_map, png, start=start, goal=goal,
                           title=f"{robot.name} on {world.name}")
    plan.to_json(out)
    if plan.found:
        print(f"{plan.status}: {plan.steps} steps, cost {plan.cost:.3f}, ε {plan.epsilon:g}, "
              f"{plan.expansions} expansions in {plan.planning_time_s:.2f} s → {out}")
        return 0
    print(f"{plan.status}: {plan.message} → {out}")
    return 1
