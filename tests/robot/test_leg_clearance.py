"""Legs that never touch: the clearance table measured from the legs' collision geometry, the
footstep limits and swing paths built on it, and walks whose every tick the self-collision
check (the judge) finds free — turning steps and a route round a box, on both built-in robots
and on PAL Talos (example-robot-data)."""

from __future__ import annotations

import copy
import pickle
from importlib import metadata
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import trimesh

from passo.collision import RobotCollisionChecker
from passo.footsteps.foot_spec import FootSpec
from passo.footsteps.footstep_set import footstep_set_from_limits
from passo.footsteps.lattice import relative_step
from passo.progress import set_quiet
from passo.robot.leg_clearance import LegClearanceTable, measure_leg_clearance


def _talos_urdf() -> tuple[Path, Path] | None:
    """(URDF, robots folder) of example-robot-data's Talos, or None when it is not installed."""
    try:
        dist = metadata.distribution("example-robot-data")
    except metadata.PackageNotFoundError:
        return None
    for f in dist.files or ():
        if f.name == "talos_reduced.urdf":
            path = Path(str(dist.locate_file(f)))
            return path, path.parents[2]
    return None


@pytest.fixture(scope="module")
def talos() -> Any:
    found = _talos_urdf()
    if found is None:
        pytest.skip("example-robot-data (Talos) is not installed")
    from passo.robot import load_robot

    set_quiet(True)
    return load_robot(found[0], package_paths=[found[1]])


@pytest.fixture(scope="module")
def robots(mini: Any, robovie: Any, talos: Any) -> dict[str, Any]:
    return {"passo-mini": mini, "robovie-x": robovie, "talos": talos}


NAMES = ["passo-mini", "robovie-x", "talos"]


def test_table_allows_the_standing_stance_and_forbids_what_collides(mini: Any) -> None:
    table = mini.humanoid.leg_clearance.table
    assert isinstance(table, LegClearanceTable)
    sep = mini.humanoid.foot_separation
    assert 0.0 in table.dx and 0.0 in table.dtheta  # the standing stance is a grid point
    assert table.min_lateral(0.0, 0.0) <= sep + 1e-9
    # measured, not assumed: a foot right beside the other is refused, a wide one is not
    assert float(table.min_lateral(0.0, 0.0)) > float(mini.humanoid.legs["left"].sole_size[1])
    # a foot turned out swings its heel toward the other one: it needs more room
    assert table.min_lateral(0.0, table.dtheta[-1]) > table.min_lateral(0.0, 0.0)
    # bilinear between grid values, the edges hold outside
    i, j = 2, 3
    mid = table.min_lateral(0.5 * (table.dx[i] + table.dx[i + 1]), table.dtheta[j])
    assert mid == pytest.approx(0.5 * (table.ground[i, j] + table.ground[i + 1, j]))
    assert table.min_lateral(10.0, 0.0) == table.min_lateral(table.dx[-1], 0.0)


def test_table_entries_are_what_the_judge_sees(mini: Any) -> None:
    """Double-support stances just outside the table's need are free under the exact checker
    (the walk's judge); the table is measured on convex hulls, which hold the meshes."""
    from passo.walking import WholeBodyIK

    spec = mini.humanoid
    table = spec.leg_clearance.table
    wb = WholeBodyIK(mini)
    checker = RobotCollisionChecker(mini)
    for dx in table.dx[::2]:
        for dt in table.dtheta[::2]:
            need = float(table.min_lateral(dx, dt))
            if not np.isfinite(need):
                continue
            feet = {"right": np.eye(4), "left": np.eye(4)}
            c, s = np.cos(dt), np.sin(dt)
            feet["left"][:3, :3] = [[c, -s, 0], [s, c, 0], [0, 0, 1]]
            feet["left"][:3, 3] = [dx, need, 0.0]
            T = {k: (v @ wb.T_sole_foot[k])[None] for k, v in feet.items()}
            com = np.array([[dx / 2, need / 2, wb.sole_z + wb.default_com_height()]])
            q, _, _ = wb.configurations(com + wb.pelvis_minus_com, np.array([dt / 2]), T)
            assert checker.is_free(q[0]), (dx, dt, need, checker.check(q[0]).pairs)


def test_a_copy_of_the_spec_carries_the_measured_table(mini: Any) -> None:
    table = mini.humanoid.leg_clearance.table
    again = pickle.loads(pickle.dumps(mini.humanoid.leg_clearance))
    assert np.array_equal(again.table.ground, table.ground)
    assert copy.deepcopy(mini.humanoid.leg_clearance).table.clearance == table.clearance
    # the copy poses the robot as the original does (the same pairs, the same needs)
    from passo.walking import WholeBodyIK

    wb = WholeBodyIK(mini)
    feet = {"left": np.array([[0.0, 0.5 * mini.humanoid.foot_separation, 0.0, 0.0]]),
            "right": np.array([[0.0, -0.5 * mini.humanoid.foot_separation, 0.0, 0.0]])}
    com = np.array([[0.0, 0.0, wb.sole_z + wb.default_com_height()]])
    here = mini.humanoid.leg_clearance.slack(feet, com, np.zeros(1))
    assert here[0] > 0.0  # standing clears
    assert again.slack(feet, com, np.zeros(1)) == pytest.approx(here)
    assert set(table.to_dict()) >= {"dx", "dtheta", "ground", "swing", "clearance"}


@pytest.mark.parametrize("name", NAMES)
def test_footstep_limits_know_the_legs(robots: dict[str, Any], name: str) -> None:
    spec = robots[name].humanoid
    fs = FootSpec.from_humanoid(spec)
    assert fs.legs is not None
    assert fs.max_inward >= float(np.min(fs.legs.ground)) - 1e-12
    assert fs.max_inward <= fs.separation
    # the default set derived from the robot holds only steps the legs allow
    steps = footstep_set_from_limits(fs).steps
    assert not fs.too_close(steps[:, 0], steps[:, 1], steps[:, 2]).any()
    # and a step the soles alone would allow but the legs do not is refused
    dx, dt = 0.0, fs.max_turn_out if fs.has_yaw else 0.0
    need = float(fs.legs.min_lateral(dx, dt))
    if np.isfinite(need) and need > fs.max_inward:
        assert not fs.within_limits(dx, 0.5 * (need + fs.max_inward) - 1e-3, dt)


def _box_world(tmp: Path, scale: float) -> Any:
    """A floor and one box in the middle of a ``4·scale`` m route."""
    from passo.world import load_world

    floor = trimesh.creation.box((8 * scale, 4 * scale, 0.05))
    floor.apply_translation((2 * scale, 0.0, -0.025))
    box = trimesh.creation.box((0.6 * scale, 0.6 * scale, 0.5 * scale))
    box.apply_translation((2 * scale, 0.0, 0.25 * scale))
    path = tmp / f"box_{scale:g}.obj"
    trimesh.util.concatenate([floor, box]).export(path)
    return load_world(path, resolution=0.05 if scale > 0.5 else 0.02)


def _walk_self_free(robot: Any, world: Any, start: tuple[float, float, float],
                    goal: tuple[float, float, float]) -> tuple[Any, Any]:
    """Plan (ARA*'s first solution) and walk; returns the outcome and its self-collision check."""
    from passo.pipeline import plan_footsteps, walk_footsteps
    from passo.walking import WalkingParams, check_collisions

    z0 = world.floor_z
    fm = world.floor_map(resolution=0.02, z_band=(z0, z0 + robot.humanoid.height + 0.02))
    plan = plan_footsteps(fm, robot, start, goal, {"until_first_solution": True, "time_limit": 60.0})
    out = walk_footsteps(robot, plan, WalkingParams(), floor_map=fm)
    judge = check_collisions(RobotCollisionChecker(robot), out.body.q, out.plan.time, world=False)
    return out, judge


def _steps_respect_the_legs(robot: Any, out: Any) -> None:
    fs = FootSpec.from_humanoid(robot.humanoid)
    sides, poses = out.plan.sides, out.plan.footsteps
    for k in range(2, len(sides)):
        j = max(i for i in range(k) if sides[i] != sides[k])
        dx, dy, dt = relative_step(poses[j][[0, 1, 3]], poses[k][[0, 1, 3]], 0 if sides[k] == "left" else 1)
        if k < len(sides) - 1:  # the goal stance's last step is any pose the limits allow
            assert not fs.too_close(dx, dy, dt), (k, float(dx), float(dy), float(dt))


@pytest.mark.slow
@pytest.mark.parametrize("name", ["passo-mini", "talos"])
def test_turning_steps_never_touch_the_legs(robots: dict[str, Any], name: str) -> None:
    """Turning on the spot and walking off turned: every tick free of self-collision."""
    from passo.world import load_world

    robot = robots[name]
    out, judge = _walk_self_free(robot, load_world("empty"), (0.0, 0.0, 0.0), (0.0, 0.1 * robot.humanoid.height, 1.57))
    turns = np.abs(np.diff(out.plan.footsteps[:, 3]))
    assert turns.max() > 0.2  # the plan does turn its feet
    assert judge.free and judge.ticks_checked == len(out.plan), judge.pairs
    _steps_respect_the_legs(robot, out)


@pytest.mark.slow
def test_robovie_x_sidesteps_never_touch_the_legs(robovie: Any) -> None:
    """Robovie-X has no hip yaw: its closest steps are the inward ones of a sideways walk."""
    from passo.world import load_world

    out, judge = _walk_self_free(robovie, load_world("empty"), (0.0, 0.0, 0.0), (0.05, 0.25, 0.0))
    assert judge.free and judge.ticks_checked == len(out.plan), judge.pairs
    _steps_respect_the_legs(robovie, out)


@pytest.mark.slow
@pytest.mark.parametrize("name", NAMES)
def test_route_round_a_box_never_touches_the_legs(robots: dict[str, Any], name: str,
                                                  tmp_path: Path) -> None:
    """4 m round a box for Talos (its legs collided on 182 ticks before the table), the same
    route scaled to the robot's height for the small built-ins."""
    robot = robots[name]
    scale = min(1.0, robot.humanoid.height / 1.5)
    out, judge = _walk_self_free(robot, _box_world(tmp_path, scale), (0.0, 0.0, 0.0), (4 * scale, 0.0, 0.0))
    assert judge.free and judge.ticks_checked == len(out.plan), judge.pairs
    assert out.zmp.min_margin > 0.0
    _steps_respect_the_legs(robot, out)


def test_measuring_twice_gives_the_same_table(mini: Any) -> None:
    a = mini.humanoid.leg_clearance.table
    b = measure_leg_clearance(mini)
    assert np.array_equal(a.ground, b.ground) and np.array_equal(a.swing, b.swing)
