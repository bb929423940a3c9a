"""``passo check-pose``: is the robot standing at x, y, yaw on a world in collision?

Exit status 0 when free, 1 when in collision (the colliding links are printed), 2 on bad input.
``--png OUT`` also draws the top and side views, the robot green or red.
"""

from __future__ import annotations

import argparse
import json

from passo.commands._common import (
    POSITIVE,
    add_package_path,
    add_robot,
    add_seed,
    add_world,
    cli_type,
    output_file,
    parse_pose2d,
    sdf_options,
)
from passo.errors import OutOfBounds


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        "check-pose",
        help="is the robot standing at x,y,yaw in collision, and which links",
        description="Place the robot in its standing pose at (x, y, yaw) on the world's floor and "
        "check it exactly against the world and itself. Exit 0 when free, 1 when in collision "
        "(the colliding links are printed), 2 on bad input.",
    )
    add_world(p)
    add_robot(p)
    p.add_argument("--pose", required=True, metavar="x,y,yaw",
                   help="robot pose on the floor: x [m], y [m], yaw [rad]")
    p.add_argument("--png", metavar="OUT", help="write a PNG with top and side views")
    p.add_argument("--resolution", type=cli_type(POSITIVE, "--resolution"), default=None, metavar="M",
                   help="voxel size [m] when W is a mesh (default: load_world's)")
    p.add_argument("--json", action="store_true", help="print the answer as JSON")
    add_package_path(p)
    add_seed(p)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from passo.collision.pose import check_pose
    from passo.robot import load_robot
    from passo.world import load_world

    pose = parse_pose2d(args.pose, "--pose")
    output_file(args.png, "--png", (".png",))
    kw = {} if args.resolution is None else {"resolution": args.resolution}
    robot = load_robot(args.robot, package_paths=args.package_path)  # cheap checks first
    world = load_world(args.world, **kw, **sdf_options(args))
    (x0, y0, _), (x1, y1, _) = world.bounds
    if not (x0 <= pose[0] <= x1 and y0 <= pose[1] <= y1):
        raise OutOfBounds(f"--pose {pose[0]:g},{pose[1]:g} is off the map (x ∈ [{x0:.2f}, {x1:.2f}], "
                          f"y ∈ [{y0:.2f}, {y1:.2f}]); choose a pose on the map")
    result = check_pose(robot, world, pose)
    if args.png is not None:
        from passo.collision.pose_plot import render_pose_check

        render_pose_check(robot, world, result, args.png)
    if args.json:
        print(json.dumps({
            "free": result.free, "pose": list(result.pose), "floor_z": result.floor_z,
            "links": list(result.links), "pairs": [list(p) for p in result.report.pairs],
        }))
    elif result.free:
        print(f"free: {robot.name} at x={pose[0]:g} y={pose[1]:g} yaw={pose[2]:g} "
              f"(floor z={result.floor_z:g})")
    else:
        print(f"in collision: {', '.join(result.links)}")
        for a, b in result.report.pairs:
            print(f"  {a} — {b}")
    return 0 if result.free else 1
