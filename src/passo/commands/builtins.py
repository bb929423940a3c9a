"""``passo builtins``: the built-in worlds and robots, as JSON."""

from __future__ import annotations

import argparse
import json
from typing import Any


def register(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    p = sub.add_parser("builtins", help="the built-in worlds and robots (JSON)",
                       description='Print {"worlds": [...], "robots": [...]}: every built-in world '
                       "(with its demo start and goal) and robot, usable wherever W or R is expected.")
    p.set_defaults(func=run)


def builtins_json() -> dict[str, Any]:
    """``{"worlds": [NAME…], "robots": [NAME…], "details": {"worlds": {NAME: {"description",
    "start", "goal"}}, "robots": {NAME: {"description"}}}}``."""
    from passo.world.builtin import BUILTIN_WORLDS, builtin_world_route

    worlds: dict[str, Any] = {}
    for name, desc in BUILTIN_WORLDS.items():
        start, goal = builtin_world_route(name)
        worlds[name] = {"description": desc, "start": list(start), "goal": list(goal)}
    try:
        from passo.robot.builtin import BUILTIN_ROBOTS
    except ImportError:
        BUILTIN_ROBOTS = {}
    robots = {name: {"description": desc} for name, desc in BUILTIN_ROBOTS.items()}
    return {"worlds": list(worlds), "robots": list(robots),
            "details": {"worlds": worlds, "robots": robots}}


def run(args: argparse.Namespace) -> int:
    print(json.dumps(builtins_json(), indent=2))
    return 0
