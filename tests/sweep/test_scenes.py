"""Scene generators: free start and goal, a route on the pipeline's own floor map, seeds reproduce."""

from __future__ import annotations

import numpy as np
import pytest

from passo.errors import ScenarioError
from passo.pipeline import load_scenario_world
from passo.scenario import load_scenario
from passo.sweep import generate
from passo.sweep.floor_route import box_floor_map, route_exists, stance_free
from passo.sweep.scene_files import scene_document, toml_dumps, world_obj, write_scene_files

CASES = [("clutter", {"size": [2.0, 2.0], "density": 0.15, "distance": 1.0}),
         ("corridor", {"length": 2.5, "doors": 2, "door_widths": [0.45, 0.6]}),
         ("rooms", {"nx": 2, "ny": 1, "room_size": 1.2}),
         ("world", {"source": "room", "distance": 1.2})]


@pytest.mark.parametrize(("name", "params"), CASES, ids=[c[0] for c in CASES])
def test_scenes_have_free_stances_and_a_route_on_the_floor_map(tmp_path, name, params) -> None:
    for seed in range(3):
        scene = generate(name, seed, params)
        doc = scene_document(scene, "robovie-x", name="t", seed=seed, footsteps={}, walking={}, simulation=None)
        path = write_scene_files(tmp_path / f"{name}{seed}", toml_dumps(doc), world_obj(scene))
        scenario = load_scenario(path)  # the files are a valid scenario
        assert scenario.start == scene.start and scenario.goal == scene.goal
        world = load_scenario_world(scenario)  # the world as the pipeline loads it (voxels and all)
        fm = world.floor_map(resolution=0.02, z_band=(world.floor_z, world.floor_z + 0.4))
        assert stance_free(fm, scene.start[:2], scene.stance_clearance)
        assert stance_free(fm, scene.goal[:2], scene.stance_clearance)
        assert route_exists(fm, scene.start[:2], scene.goal[:2], scene.clearance)
        if "distance" in params:
            d = np.hypot(scene.goal[0] - scene.start[0], scene.goal[1] - scene.start[1])
            assert d == pytest.approx(params["distance"], abs=0.1 + 1e-3)


@pytest.mark.parametrize(("name", "params"), CASES, ids=[c[0] for c in CASES])
def test_seeds_reproduce_scenes_exactly(name, params) -> None:
    a, b, c = generate(name, 7, params), generate(name, 7, params), generate(name, 8, params)
    assert a == b and world_obj(a) == world_obj(b)
    assert a != c


def test_route_check_sees_a_wall_across_the_floor() -> None:
    wall = [(0.95, 0.0, 0.0, 1.05, 2.0, 0.5)]
    fm = box_floor_map(wall, (0.0, 0.0, 2.0, 2.0), inflate=0.0)
    assert not route_exists(fm, (0.5, 1.0), (1.5, 1.0), 0.1)
    gap = [(0.95, 0.0, 0.0, 1.05, 0.9, 0.5), (0.95, 1.5, 0.0, 1.05, 2.0, 0.5)]
    assert route_exists(box_floor_map(gap, (0.0, 0.0, 2.0, 2.0), inflate=0.0), (0.5, 1.0), (1.5, 1.0), 0.1)
    assert not route_exists(box_floor_map(gap, (0.0, 0.0, 2.0, 2.0), inflate=0.0), (0.5, 1.0), (1.5, 1.0), 0.35)


def test_clutter_keeps_its_density_and_the_stances_clear() -> None:
    s = generate("clutter", 1, {"size": [3.0, 3.0], "density": 0.2, "distance": 1.5})
    assert 0.2 <= s.info["covered"] < 0.25
    for b in s.boxes:
        for p in (s.start, s.goal):
            dx = max(b[0] - p[0], 0.0, p[0] - b[3])
            dy = max(b[1] - p[1], 0.0, p[1] - b[4])
            assert np.hypot(dx, dy) >= s.stance_clearance


def test_bad_generator_parameters_are_errors_that_name_them() -> None:
    with pytest.raises(ScenarioError, match="densty"):
        generate("clutter", 0, {"densty": 0.1})
    with pytest.raises(ScenarioError, match="generators"):
        generate("maze", 0, {})
    with pytest.raises(ScenarioError, match="door"):
        generate("corridor", 0, {"door_widths": [0.2], "clearance": 0.15})
