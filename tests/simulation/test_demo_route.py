"""Both built-in robots walk the demo route (``passo demo``: the room, through the doorway) in MuJoCo.

The walk comes from the pipeline's own stages (``passo.simulation.scenarios.demo_walk``). On the
bare floor the legs must carry the robot to within 5 cm of the planned final stance without a
fall. With the room's furniture the same holds unless the plan itself makes the robot touch
the furniture (sim.json's ``obstacle_contact``), which is a planning fault the simulator
reports, not a balance fault: then the test is an expected failure that names the links.
"""

from __future__ import annotations

import numpy as np
import pytest

from passo.robot import BUILTIN_ROBOTS, load_robot
from passo.simulation import SimulationParams, simulate_trajectory
from passo.simulation.scenarios import demo_walk

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module", params=sorted(BUILTIN_ROBOTS))
def demo(request):
    robot = load_robot(request.param)
    # the first ARA* solution: deterministic (the anytime search would depend on the machine's load)
    walk, world = demo_walk(robot, "room", first_solution=True)
    return robot, walk, world


def _run(demo, world):
    robot, walk, _ = demo
    # a 2 ms step (the coarse end of what MuJoCo contacts take) halves the cost of these long walks
    params = SimulationParams(timestep=0.002, keyframes=0, hold_time=0.5, sample_dt=0.02)
    res, _ = simulate_trajectory(robot, walk.trajectory, params, world=world, com_zmp=walk.com_zmp,
                                 phases=walk.phases, planned_final_stance=walk.final_stance)
    return res


def test_demo_route_on_the_bare_floor(demo) -> None:
    res = _run(demo, None)
    assert not res.fell, f"fell at {res.fall_time_s} s"
    assert res.goal_error_m < 0.05
    assert res.extra["obstacle_contact"] is None
    assert np.linalg.norm(np.asarray(res.final_stance) - demo[1].final_stance) < 0.05


def test_demo_route_in_the_room(demo) -> None:
    """Through the doorway among the furniture: the pipeline's footsteps keep the body clear
    (``[footsteps] clearance = "auto"``), so the physics touches nothing but the floor."""
    res = _run(demo, demo[2])
    touched = res.extra["obstacle_contact"]
    assert touched is None, (f"the walk touches the furniture with {', '.join(touched['first_links'])} "
                             f"at t = {touched['first_time_s']:.1f} s")
    assert not res.fell, f"fell at {res.fall_time_s} s"
    assert res.goal_error_m < 0.05
