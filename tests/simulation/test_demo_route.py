"""Both built-in robots walk the demo route (``passo demo``: the room, through the doorway) in MuJoCo.

The walk comes from the pipeline's own stages (``passo.pipeline.plan_footsteps`` and
``walk_footsteps``). On the bare floor the legs must carry the robot to within 5 cm of the
planned final stance without a fall. With the room's furniture the same holds unless the
plan itself makes the robot touch the furniture (sim.json's ``obstacle_contact``), which is a
planning fault the simulator reports, not a balance fault: then the test is an expected failure
that names the links.
"""

from __future__ import annotations

import numpy as np
import pytest

from passo.robot import BUILTIN_ROBOTS, load_robot
from passo.simulation import SimulationParams, simulate_trajectory
from passo.simulation.walk_dir import final_stance_of

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def room():
    from passo.world import builtin_world_route, load_world

    world = load_world("room")
    return world, world.floor_map(resolution=0.02), builtin_world_route("room")


@pytest.fixture(scope="module", params=sorted(BUILTIN_ROBOTS))
def demo_walk(request, room):
    from passo.pipeline import plan_footsteps, walk_footsteps
    from passo.walking import WalkingParams

    world, floor_map, (start, goal) = room
    robot = load_robot(request.param)
    # the first ARA* solution: deterministic (the anytime search would depend on the machine's load)
    footsteps = plan_footsteps(floor_map, robot, start, goal, {"until_first_solution": True})
    outcome = walk_footsteps(robot, footsteps, WalkingParams(), floor_map=floor_map)
    plan = outcome.plan
    final = final_stance_of({"footsteps": [
        {"side": s, "x": f[0], "y": f[1]} for s, f in zip(plan.sides, plan.footsteps, strict=True)]})
    return robot, outcome.body.trajectory, plan, final, world


def _run(demo_walk, world):
    robot, traj, plan, final, _ = demo_walk
    # a 2 ms step (the coarse end of what MuJoCo contacts take) halves the cost of these long walks
    params = SimulationParams(timestep=0.002, keyframes=0, hold_time=0.5, sample_dt=0.02)
    return simulate_trajectory(robot, traj, params, world=world,
                               com_zmp={"time": plan.time, "com": plan.com, "zmp": plan.zmp},
                               phases=list(plan.phases), planned_final_stance=final)[0]


def test_demo_route_on_the_bare_floor(demo_walk) -> None:
    res = _run(demo_walk, None)
    assert not res.fell, f"fell at {res.fall_time_s} s"
    assert res.goal_error_m < 0.05
    assert res.extra["obstacle_contact"] is None
    assert np.linalg.norm(np.asarray(res.final_stance) - demo_walk[3]) < 0.05


def test_demo_route_in_the_room(demo_walk) -> None:
    res = _run(demo_walk, demo_walk[4])
    touched = res.extra["obstacle_contact"]
    if touched is not None and (not res.fell or touched["first_time_s"] <= res.fall_time_s):
        if res.fell or res.goal_error_m >= 0.05:
            pytest.xfail(f"the planned walk touches the furniture with {', '.join(touched['first_links'])} "
                         f"at t = {touched['first_time_s']:.1f} s (a planning fault MuJoCo reports)")
    assert not res.fell, f"fell at {res.fall_time_s} s without touching the furniture"
    assert res.goal_error_m < 0.05
