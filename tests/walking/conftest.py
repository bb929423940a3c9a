"""Fixtures for the walking tests: footstep lists, both built-in robots, cached walks."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

from passo.footsteps import arc_footsteps

SOLE = np.array([[0.05, 0.03], [-0.05, 0.03], [-0.05, -0.03], [0.05, -0.03]])


walk_footsteps = arc_footsteps  # the walking tests' name for it


@pytest.fixture(scope="session")
def toy_plan() -> SimpleNamespace:
    """A footstep plan stand-in (no robot): 6 steps with soles 0.10 × 0.06 m, 0.1 m apart."""
    feet = {"left": {"frame": "l", "sole": SOLE.tolist()}, "right": {"frame": "r", "sole": SOLE.tolist()}}
    return SimpleNamespace(footsteps=walk_footsteps(6, 0.06, 0.1), feet=feet)


@pytest.fixture(scope="session")
def toy_turn_plan() -> SimpleNamespace:
    feet = {"left": {"frame": "l", "sole": SOLE.tolist()}, "right": {"frame": "r", "sole": SOLE.tolist()}}
    return SimpleNamespace(footsteps=walk_footsteps(8, 0.05, 0.1, turn=0.15), feet=feet)


@pytest.fixture(scope="session")
def robots() -> dict:
    from passo.robot import BUILTIN_ROBOTS, load_robot

    return {name: load_robot(name) for name in BUILTIN_ROBOTS}


@pytest.fixture(scope="session")
def walks(robots: dict) -> dict:
    """``(robot name, generator) → (robot, plan, WholeBodyResult)`` of a short walk (turning
    when the robot's legs can turn)."""
    from passo.walking import WalkingParams, WholeBodyIK, generate

    out = {}
    for name, robot in robots.items():
        spec = robot.humanoid
        turn = 0.15 if spec.step_limits.has_yaw else 0.0
        steps = walk_footsteps(5, 0.8 * spec.step_limits.max_forward, spec.foot_separation, turn)
        for gen in ("lipm", "preview"):
            params = WalkingParams(generator=gen)
            wb = WholeBodyIK(robot, params)
            plan = generate(steps, spec, params, com_height=wb.default_com_height())
            out[(name, gen)] = (robot, plan, wb.solve(plan))
    return out
