"""Robots × routes, planned and simulated as ``passo walk --simulate`` does at its defaults.

Each walk must pass everything a user relies on: the multibody ZMP at least 5 mm inside the
support polygon on every tick, free of world and self collisions on every tick, joint
positions and velocities within their limits, the robot staying up in MuJoCo and its final
stance within 5 cm of the planned one (``summary.json``'s ``status`` is ``"ok"`` and the
figures agree with it). The routes and robots are in :mod:`tests.integration.routes`.

:data:`DEFAULT` lists the robot × route pairs of the default run: those that pass today, fast
enough for CI. ``PASSO_ROUTES=all`` (or ``robot:route,…``) runs others, e.g. while fixing one.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import pytest
from tests.integration.routes import ERD_URDFS, ROBOTS, ROUTES, robots_dir, run_route

DEFAULT = [
    ("passo-mini", "straight"), ("passo-mini", "turn"), ("robovie-x", "straight"),
    ("g1", "straight"), ("alexander", "turn"), ("human", "turn"),
]
"""The pairs that pass today (3-8 s of CPU each for the walk, 1-3 s for the simulation). Not
yet: every box route (passo-mini: ZMP 2.1 mm and 1.14× a hip's velocity limit after the 22.5°
turning steps of ε = 2's plan; robovie-x 1.02× its knee's velocity limit;
Talos falls; Romeo and iCub: a step out of reach; G1 and Alexander: the multibody ZMP), and
Talos (leg–leg collision, falls on the straight route), Romeo (falls), iCub (multibody ZMP),
G1's turn (ZMP −8 mm), Alexander's straight route (ZMP 0.9 mm) and the human's (falls).
Robovie-X has no hip yaw: it cannot turn on the spot (the planner says so)."""


def _selected() -> list[tuple[str, str]]:
    want = os.environ.get("PASSO_ROUTES", "").strip()
    if not want:
        return DEFAULT
    if want == "all":
        return [(r, k) for r in ROBOTS for k in ROUTES]
    return [tuple(p.split(":", 1)) for p in want.split(",")]  # type: ignore[misc]


@pytest.fixture(scope="module")
def worlds(tmp_path_factory: pytest.TempPathFactory) -> Path:
    from passo.progress import set_quiet

    set_quiet(True)
    return tmp_path_factory.mktemp("route-worlds")


@pytest.mark.slow
@pytest.mark.parametrize(("robot", "route"), _selected(), ids=[f"{r}-{k}" for r, k in _selected()])
def test_walks_the_route_and_stays_up_in_physics(robot: str, route: str, worlds: Path,
                                                 tmp_path: Path) -> None:
    if robot in ERD_URDFS and robots_dir() is None:
        pytest.skip("example-robot-data is not installed")
    run = run_route(robot, route, tmp_path / "walk", worlds)
    s: dict[str, Any] = run.summary
    ch, sim = s["checks"], s["simulation"]
    print(run.row())
    assert s["footstep_status"] == "exact"
    assert ch["zmp_fraction_outside"] == 0.0 and s["zmp_margin_min_m"] >= 0.005, ch
    assert ch["collision_world_checked"] and ch["collision_ticks_checked"] == s["ticks"]
    assert s["collision_free"], ch["collision_pairs"]
    assert ch["joint_position_ok"] and ch["joint_velocity_ratio_max"] <= 1.0, ch
    assert not sim["fell"], sim
    assert sim["goal_error_m"] <= 0.05 and sim["stabilizer"] == ("dcm" if robot in ERD_URDFS else "off")
    assert sim["obstacle_contact"] is None, sim["obstacle_contact"]
    assert s["status"] == "ok" and s["failed_checks"] == []
    # the walk ends where it was asked to: the planned final stance at the route's goal
    goal = ROUTES[route].goal
    stance = sim["planned_final_stance"]
    assert abs(stance[0] - goal[0]) < 0.1 and abs(stance[1] - goal[1]) < 0.1
