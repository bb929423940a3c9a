"""Generated humanoids of each leg-structure class walk the box route and stay up in MuJoCo.

The whole ``passo walk`` pipeline (:func:`passo.pipeline.run_scenario`: footsteps, walk fit,
multibody ZMP, collision and joint-limit checks, the MuJoCo simulation) on a 4 m route round one
box (:func:`tests.robot.generated_bipeds.write_box_route`), for robots whose joint names say
nothing, whose root faces +y, whose right leg's axes mirror the left's, whose legs have seven
joints. The simulation runs with the DCM stabilizer (with the stabilizer off these walks fall:
see the report of this work).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest
from tests.robot.generated_bipeds import BOX_ROUTE, write_box_route, write_humanoid

from passo.progress import set_quiet

pytestmark = pytest.mark.slow

WALKERS: dict[str, tuple[str, dict[str, Any]]] = {
    "seven": ("7", {}),
    "facing_y": ("6", {"facing": "+y"}),
    "mirrored": ("6", {"mirrored": True}),
}


@pytest.fixture(scope="module", params=list(WALKERS))
def walk(request: pytest.FixtureRequest, tmp_path_factory: pytest.TempPathFactory) -> Any:
    from passo.pipeline import run_scenario
    from passo.scenario import scenario_from_dict

    set_quiet(True)
    folder: Path = tmp_path_factory.mktemp(request.param)
    leg, kw = WALKERS[request.param]
    doc = {"start": list(BOX_ROUTE[0]), "goal": list(BOX_ROUTE[1]),
           "world": {"source": str(write_box_route(folder))},
           "robot": {"source": str(write_humanoid(folder, leg, **kw))},
           "footsteps": {"time_limit": 20.0},
           "simulation": {"stabilizer": "dcm"},
           "output": {"dir": str(folder / "walk"), "report": False, "plots": False}}
    return run_scenario(scenario_from_dict(doc))


def test_the_walk_passes_every_check(walk: Any) -> None:
    assert walk.footsteps.status == "exact"
    assert walk.zmp.ok and walk.zmp.min_margin >= walk.params.check_margin, walk.zmp.to_json()
    assert walk.collisions.free, walk.collisions.pairs
    assert walk.limits.ok, walk.limits.to_json()
    # round the box, not through it: some step passes it at |y| > 0.3 + half a sole width
    steps = [f for f in walk.footsteps.footsteps if 1.8 < f.x < 2.2]
    assert steps and min(abs(f.y) for f in steps) > 0.3


def test_it_stays_up_in_mujoco(walk: Any) -> None:
    sim = walk.summary["simulation"]
    assert not sim["fell"], f"fell at {sim.get('fall_time_s')} s"
    assert sim["goal_error_m"] < 0.05
