"""Real buildings end to end: a floor that is not at z = 0, and the thesis' Willow Garage walk.

A building's floor slab puts its walking surface above z = 0 (a Gazebo café's slab top lies
0.18 m up): the floor map, the standing check, the footsteps' ``z``, the walk's collision
check and the simulation must all stand the robot on that surface.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import trimesh

from passo.pipeline import run_scenario
from passo.scenario import scenario_from_dict

SLAB_TOP = 0.2  # [m]


def _box(lo: tuple[float, float, float], hi: tuple[float, float, float]) -> trimesh.Trimesh:
    b = trimesh.creation.box(extents=np.subtract(hi, lo))
    b.apply_translation(np.add(lo, hi) / 2)
    return b


@pytest.fixture(scope="module")
def building(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """Two rooms on a 0.2 m thick slab (its top at z = 0.2), joined by a 0.5 m doorway in the
    partition at x = 2, with a table and two cabinets; walls 0.8 m high."""
    f, h = SLAB_TOP, SLAB_TOP + 0.8
    parts = [_box((-0.1, -0.1, 0.0), (4.1, 3.1, f)),
             _box((-0.1, -0.1, f), (4.1, 0.0, h)), _box((-0.1, 3.0, f), (4.1, 3.1, h)),
             _box((-0.1, 0.0, f), (0.0, 3.0, h)), _box((4.0, 0.0, f), (4.1, 3.0, h)),
             _box((1.95, 0.0, f), (2.05, 1.25, h)), _box((1.95, 1.75, f), (2.05, 3.0, h))]
    for cx, cy in ((0.9, 2.3), (1.5, 2.3), (0.9, 2.7), (1.5, 2.7)):  # table legs, then its top
        parts.append(_box((cx - 0.02, cy - 0.02, f), (cx + 0.02, cy + 0.02, f + 0.42)))
    parts += [_box((0.85, 2.25, f + 0.42), (1.55, 2.75, f + 0.46)),
              _box((2.8, 0.3, f), (3.3, 0.7, f + 0.5)), _box((1.0, 0.6, f), (1.3, 0.9, f + 0.3))]
    path = tmp_path_factory.mktemp("building") / "building.obj"
    trimesh.util.concatenate(parts).export(path)
    return path


def test_the_floor_is_the_slab_top(building: Path, mini: Any) -> None:
    from passo.collision import check_pose
    from passo.world import load_world

    world = load_world(building, resolution=0.02)
    assert world.has_floor and world.floor_z == pytest.approx(SLAB_TOP)
    fm = world.floor_map(0.02, z_band=(world.floor_z, world.floor_z + 0.4))
    rooms = np.array([[0.6, 1.5], [3.4, 1.5], [2.0, 1.5]])  # both rooms and the doorway
    assert not fm.occupied_at(rooms).any()
    assert fm.height_at(rooms) == pytest.approx(SLAB_TOP)
    assert fm.occupied_at([[1.15, 0.75], [2.0, 0.5]]).all()  # a cabinet, the partition
    res = check_pose(mini, world, (0.6, 1.5, 0.0))
    assert res.free, res.links
    assert res.floor_z == pytest.approx(SLAB_TOP)
    assert min(float(c[:, 2].min()) for c in res.soles.values()) == pytest.approx(SLAB_TOP)
    assert not check_pose(mini, world, (1.15, 0.75, 0.0)).free  # inside the cabinet


@pytest.mark.slow
def test_a_walk_through_the_doorway_stands_on_the_slab(building: Path, tmp_path: Path) -> None:
    """Round the cabinet and through the doorway, planned, checked and simulated on the slab."""
    out = tmp_path / "walk"
    scenario = scenario_from_dict({
        "start": [0.6, 0.75, 0.0], "goal": [2.6, 1.5, 0.0],
        "world": {"source": str(building), "resolution": 0.02},
        "robot": {"source": "passo-mini"},
        "footsteps": {"until_first_solution": True, "time_limit": 30.0},
        "simulation": {},
    })
    outcome = run_scenario(scenario, out, simulate=True)
    s = json.loads((out / "summary.json").read_text())
    assert s["checks"]["zmp_ok"] and s["checks"]["joint_limits_ok"]
    assert s["collision_free"] and s["checks"]["collision_world_checked"]
    steps = json.loads((out / "footsteps.json").read_text())["footsteps"]
    assert [f["z"] for f in steps] == pytest.approx([SLAB_TOP] * len(steps))
    assert outcome.body.q[:, 2].min() > SLAB_TOP  # the root above the slab, every tick
    sim = json.loads((out / "sim.json").read_text())
    assert not sim["fell"] and sim["goal_error_m"] < 0.05
    assert sim["final_base"][2] > SLAB_TOP


@pytest.mark.slow
@pytest.mark.shared_worlds
def test_willow_garage_office_to_office(willow_collision_mesh: Path, tmp_path: Path) -> None:
    """The thesis' own case: passo-mini from one Willow Garage office to the next (ARA*'s
    first solution, so the plan does not depend on the machine's load)."""
    out = tmp_path / "willow"
    scenario = scenario_from_dict({
        "start": [15.0, 2.5, 0.0], "goal": [21.0, 2.5, 0.0],
        "world": {"source": str(willow_collision_mesh)},
        "robot": {"source": "passo-mini"},
        "footsteps": {"until_first_solution": True, "time_limit": 60.0},
        "output": {"plots": False, "report": False},
    })
    run_scenario(scenario, out, simulate=False)
    s = json.loads((out / "summary.json").read_text())
    assert s["status"] == "ok", s["checks"]
    assert s["collision_free"] and s["checks"]["collision_ticks_checked"] == s["ticks"]
    assert s["zmp_margin_min_m"] >= 0.005 and s["checks"]["joint_limits_ok"]
