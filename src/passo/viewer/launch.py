"""Building a :class:`~passo.viewer.app.Viewer` from what the user named, all checked first.

Everything that can be wrong with the input (a missing or broken walk directory, a bad
scenario, an unknown world or robot, a port in use) is found here, before a server starts.
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from passo.commands._common import parse_pose2d, sdf_options
from passo.errors import FileMissing, ViewerError
from passo.viewer.app import Viewer
from passo.viewer.config import DisplayConfig
from passo.viewer.server import check_port_free
from passo.viewer.walk_data import WalkData


def _load_world(source: str | dict[str, Any], package_paths: list[str], **sdf: Any) -> Any:
    from passo.world import load_world

    if isinstance(source, dict):
        opts = dict(source)
        src = opts.pop("source")
        allowed = {"resolution", "scale", "up", "bbox", "fill", "mark_free", "model_path", "geometry"}
        return load_world(src, **{**{k: v for k, v in opts.items() if k in allowed}, **sdf})
    return load_world(source, **sdf)


def _load_robot(source: str, package_paths: list[str]) -> Any:
    from passo.robot import load_robot

    return load_robot(source, package_paths=package_paths)


def viewer_from_args(args: argparse.Namespace) -> Viewer:
    """The viewer the CLI asked for (not started); raises a PassoError on any bad input."""
    check_port_free(args.host, args.port)
    pkg = list(getattr(args, "package_path", []) or [])
    config = DisplayConfig.load(args.config) if getattr(args, "config", None) else DisplayConfig()
    start = parse_pose2d(args.start, "start") if getattr(args, "start", None) else None
    goal = parse_pose2d(args.goal, "goal") if getattr(args, "goal", None) else None
    walk = None
    scenario = None
    world_src: Any = args.world
    robot_src: Any = args.robot
    if args.source:
        src = Path(args.source)
        if src.suffix == ".toml":
            if not src.exists():
                raise FileMissing(src, "scenario")
            from passo.scenario import load_scenario

            scenario = load_scenario(src)
            world_src = world_src or {k: v for k, v in scenario.world.items() if k != "package_path"}
            robot_src = robot_src or scenario.robot["source"]
            pkg = pkg + list(scenario.robot.get("package_path", []))
            start = start or scenario.start
            goal = goal or scenario.goal
        else:
            walk = WalkData.load(src)
            robot_src = robot_src or (walk.summary.get("robot") or {}).get("source") or walk.robot_urdf
            world_src = world_src or walk.summary.get("world")
            if walk.footsteps and not start:
                start = walk.summary.get("start") and tuple(walk.summary["start"])
                goal = goal or (walk.summary.get("goal") and tuple(walk.summary["goal"]))
    if world_src is None and robot_src is None and walk is None:
        from passo.world.builtin import BUILTIN_WORLDS, builtin_world_route

        world_src = next(iter(BUILTIN_WORLDS))
        start, goal = builtin_world_route(world_src)
    world = _load_world(world_src, pkg, **sdf_options(args)) if world_src is not None else None
    if robot_src is None:
        from passo.robot.builtin import BUILTIN_ROBOTS

        robot_src = next(iter(BUILTIN_ROBOTS))
    robot = _load_robot(robot_src, pkg)
    if walk is not None and walk.trajectory is not None:
        try:
            walk.trajectory.check_joints(robot.joint_names)
        except Exception as e:
            raise ViewerError(f"the walk in {walk.directory} does not match robot {robot.name}: {e}") from e
    return Viewer(world=world, robot=robot, walk=walk, start=start, goal=goal, config=config,
                  host=args.host, port=args.port, scenario=scenario)
