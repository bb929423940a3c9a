"""The planner end to end on small maps: collision-free, alternating, within limits, optimal."""

from __future__ import annotations

import itertools
import math
from dataclasses import replace

import numpy as np
import pytest

from passo.errors import (
    GoalInCollision,
    InvalidArgument,
    OutOfBounds,
    StartInCollision,
    Unreachable,
)
from passo.footsteps import FootSpec, FootstepPlanner, foot_poses, relative_step
from passo.footsteps.environment import FootstepGraph

START, GOAL = (0.25, 0.45, 0.0), (1.05, 0.45, 0.0)
BOX = ((0.55, 0.30, 0.66, 0.62),)


def check_plan(plan, fm, spec, exact_sole_free, start=START, goal=GOAL):
    steps = plan.footsteps
    assert plan.status == "exact" and len(steps) >= 4
    sides = [f.side for f in steps]
    assert all(a != b for a, b in itertools.pairwise(sides)), sides
    sf = dict(zip(("left", "right"), foot_poses(start, spec.separation)))
    gf = dict(zip(("left", "right"), foot_poses(goal, spec.separation)))
    for f, ref in ((steps[0], sf), (steps[1], sf), (steps[-2], gf), (steps[-1], gf)):
        assert (f.x, f.y) == pytest.approx(ref[f.side][:2]) and math.cos(f.yaw - ref[f.side][2]) > 1 - 1e-9
    for f in steps:
        assert exact_sole_free(fm, f.x, f.y, f.yaw, spec.sole_length, spec.sole_width), f
    for a, b in itertools.pairwise(steps[1:]):
        dx, dy, dt = relative_step((a.x, a.y, a.yaw), (b.x, b.y, b.yaw), 0 if b.side == "left" else 1)
        assert spec.within_limits(dx, dy, dt, tol=1e-6), (a, b, dx, dy, dt)


@pytest.fixture(scope="module")
def box_map(map_factory):
    return map_factory(1.3, 0.9, 0.02, BOX)


# Exhaustive searches run on a smaller map, so the reference Dijkstra stays quick.
S_START, S_GOAL = (0.22, 0.36, 0.0), (0.86, 0.36, 0.0)


@pytest.fixture(scope="module")
def small_box_map(map_factory):
    return map_factory(1.08, 0.72, 0.02, ((0.48, 0.24, 0.58, 0.50),))


@pytest.mark.parametrize("forward", [True, False])
def test_eps_one_matches_exhaustive_dijkstra(forward, small_box_map, nao, nao_set, small_params,
                                             reference_dijkstra, exact_sole_free):
    params = replace(small_params, initial_epsilon=1.0, forward_search=forward)
    planner = FootstepPlanner(small_box_map, nao, params, footstep_set=nao_set)
    plan = planner.plan(S_START, S_GOAL)
    check_plan(plan, small_box_map, nao, exact_sole_free, start=S_START, goal=S_GOAL)
    opt = reference_dijkstra(planner.build(S_START, S_GOAL))
    assert plan.cost == pytest.approx(opt, rel=1e-9)
    assert planner.last_result.cost == pytest.approx(opt, rel=1e-9)


def test_anytime_bound_and_monotone(small_box_map, nao, nao_set, small_params, reference_dijkstra,
                                    exact_sole_free):
    params = replace(small_params, initial_epsilon=3.0, epsilon_decrease=0.5)
    planner = FootstepPlanner(small_box_map, nao, params, footstep_set=nao_set)
    seen = []
    plan = planner.plan(S_START, S_GOAL, on_solution=seen.append)
    check_plan(plan, small_box_map, nao, exact_sole_free, start=S_START, goal=S_GOAL)
    opt = reference_dijkstra(planner.build(S_START, S_GOAL))
    costs = [s.cost for s in plan.solutions]
    assert len(seen) == len(costs) >= 2
    assert all(b <= a + 1e-9 for a, b in itertools.pairwise(costs))
    for s in plan.solutions:
        assert s.cost <= s.epsilon * opt + 1e-9
    assert plan.epsilon == 1.0 and plan.cost == pytest.approx(opt)
    # every improvement carries its own footsteps (for live displays): a whole plan from the start
    # stance to the goal stance whose cost is the reported one; the last is the plan itself
    final = [f.to_dict() for f in plan.footsteps]
    for sol in seen:
        steps = sol.footsteps
        assert steps[0] == final[0] and steps[1] == final[1]
        assert steps[-1] == final[-1] and steps[-2] == final[-2]
        assert all(a["side"] != b["side"] for a, b in itertools.pairwise(steps))
    assert seen[-1].footsteps == final


@pytest.mark.parametrize("heuristic", ["euclidean", "euclidean_step", "path_cost"])
@pytest.mark.parametrize("mode", ["recursive", "circumcircle"])
def test_heuristics_and_modes_give_valid_plans(heuristic, mode, box_map, nao, nao_set, small_params,
                                               exact_sole_free):
    params = replace(small_params, heuristic=heuristic, collision_check=mode, forward_search=False,
                     until_first_solution=True, initial_epsilon=5.0)
    plan = FootstepPlanner(box_map, nao, params, footstep_set=nao_set).plan(START, GOAL)
    check_plan(plan, box_map, nao, exact_sole_free)


def test_default_set_and_turning_goal(box_map, nao, small_params, exact_sole_free):
    goal = (1.05, 0.45, 1.2)
    params = replace(small_params, until_first_solution=True, initial_epsilon=3.0, turn_cost=0.05)
    plan = FootstepPlanner(box_map, nao, params).plan(START, goal)
    check_plan(plan, box_map, nao, exact_sole_free, goal=goal)


def test_infeasible_map_ends_infeasible(map_factory, nao, nao_set, small_params):
    walls = ((0.60, 0.0, 0.72, 0.9),)  # a wall across the whole map
    fm = map_factory(1.3, 0.9, 0.02, walls)
    planner = FootstepPlanner(fm, nao, replace(small_params, num_angle_bins=8), footstep_set=nao_set)
    plan = planner.plan(START, GOAL)
    assert plan.status == "infeasible" and plan.footsteps == [] and math.isinf(plan.cost)
    assert "every reachable" in plan.message


def test_time_limit_is_honoured(map_factory, nao, nao_set):
    from passo.footsteps import FootstepPlannerParams

    fm = map_factory(6.0, 4.0, 0.02, ((2.0, 0.0, 2.2, 3.6),))
    params = FootstepPlannerParams(heuristic="euclidean", time_limit=0.3, initial_epsilon=1.0)
    plan = FootstepPlanner(fm, nao, params, footstep_set=nao_set).plan((0.5, 2.0, 0.0), (5.5, 2.0, 0.0))
    assert plan.status == "timeout" and plan.planning_time_s < 3.0


def test_replan_avoids_new_obstacle(map_factory, nao, nao_set, small_params, exact_sole_free):
    fm = map_factory(1.3, 0.9, 0.02)
    params = replace(small_params, heuristic="path_cost", until_first_solution=True, initial_epsilon=2.0)
    planner = FootstepPlanner(fm, nao, params, footstep_set=nao_set)
    first = planner.plan(START, GOAL)
    check_plan(first, fm, nao, exact_sole_free)
    h_before = planner.last_graph.heuristic
    mid = first.footsteps[len(first.footsteps) // 2]
    new = map_factory(1.3, 0.9, 0.02, ((mid.x - 0.06, mid.y - 0.06, mid.x + 0.06, mid.y + 0.06),))
    assert not exact_sole_free(new, mid.x, mid.y, mid.yaw, nao.sole_length, nao.sole_width)
    second = planner.replan(floor_map=new)
    check_plan(second, new, nao, exact_sole_free)
    assert planner.last_graph.heuristic is not h_before
    # Start moves: a backward search keeps the heuristic only if its target is the same —
    # here the search is forward (towards the goal), so the heuristic is reused.
    moved = (0.3, 0.5, 0.0)
    third = planner.replan(start_pose=moved)
    check_plan(third, new, nao, exact_sole_free, start=moved)
    assert planner.last_graph.heuristic is planner._heuristic_cache[next(iter(planner._heuristic_cache))]


def test_bad_inputs(box_map, nao, nao_set, small_params):
    planner = FootstepPlanner(box_map, nao, small_params, footstep_set=nao_set)
    with pytest.raises(OutOfBounds, match="start left foot .* off the map"):
        planner.plan((-0.05, 0.45, 0.0), GOAL)
    with pytest.raises(OutOfBounds, match="goal"):
        planner.plan(START, (5.0, 5.0, 0.0))
    with pytest.raises(GoalInCollision, match="right foot"):
        planner.plan(START, (0.60, 0.67, 0.0))
    with pytest.raises(StartInCollision, match="left foot"):
        planner.plan((0.60, 0.25, 0.0), GOAL)
    with pytest.raises(InvalidArgument, match="finite"):
        planner.plan((float("nan"), 0.4, 0.0), GOAL)
    with pytest.raises(InvalidArgument, match=r"\(x, y, yaw\)"):
        planner.plan((0.4, 0.4), GOAL)
    with pytest.raises(InvalidArgument, match="previous plan"):
        FootstepPlanner(box_map, nao, small_params, footstep_set=nao_set).replan(start_pose=START)


def test_robot_without_hip_yaw(box_map, small_params, exact_sole_free):
    spec = FootSpec(sole_length=0.12, sole_width=0.07, separation=0.09, max_forward=0.06,
                    max_backward=0.03, max_inward=0.08, max_outward=0.13, max_turn_in=0.0,
                    max_turn_out=0.0, has_yaw=False, name="robovie-like")
    planner = FootstepPlanner(box_map, spec, replace(small_params, until_first_solution=True,
                                                     initial_epsilon=3.0))
    assert np.all(planner.footstep_set.steps[:, 2] == 0)
    with pytest.raises(Unreachable, match="no hip yaw.*cannot turn"):
        planner.plan(START, (1.05, 0.45, 0.5))
    plan = planner.plan(START, (1.05, 0.2, 0.0))
    check_plan(plan, box_map, spec, exact_sole_free, goal=(1.05, 0.2, 0.0))
    assert all(abs(f.yaw) < 1e-9 for f in plan.footsteps)


def test_graph_is_inspectable(box_map, nao, nao_set, small_params):
    g = FootstepPlanner(box_map, nao, small_params, footstep_set=nao_set).build(START, GOAL)
    assert isinstance(g, FootstepGraph) and g.start_edges and g.goal_edges


@pytest.mark.parametrize("name", ["robovie-x", "passo-mini"])
def test_builtin_robots(name, map_factory, small_params, exact_sole_free):
    from passo.robot import load_robot

    robot = load_robot(name)
    spec = FootSpec.from_humanoid(robot.humanoid, name=robot.name)
    fm = map_factory(1.3, 0.9, 0.02, ((0.55, 0.0, 0.62, 0.35),))
    params = replace(small_params, heuristic="path_cost", until_first_solution=True, initial_epsilon=3.0)
    planner = FootstepPlanner(fm, spec, params)
    assert planner.footstep_set.steps[:, 2].any() == spec.has_yaw
    plan = planner.plan((0.3, 0.45, 0.0), (0.9, 0.5, 0.0))
    check_plan(plan, fm, spec, exact_sole_free, start=(0.3, 0.45, 0.0), goal=(0.9, 0.5, 0.0))
    assert plan.feet["left"]["frame"] == robot.humanoid.legs["left"].foot_frame


@pytest.mark.parametrize("forward", [True, False])
def test_stance_connections_are_complete(forward, box_map, nao, nao_set, small_params):
    """Every free lattice pose a start foot can step to (or a goal foot be stepped onto from) is linked."""
    from passo.footsteps.lattice import relative_step as rel

    goal = (1.0, 0.42, 0.7)
    graph = FootstepPlanner(box_map, nao, replace(small_params, forward_search=forward),
                            footstep_set=nao_set).build(START, goal)
    lat = graph.lattice
    ix, iy, b = (a.ravel() for a in np.meshgrid(np.arange(lat.nx), np.arange(lat.ny), np.arange(lat.bins),
                                                 indexing="ij"))
    x, y, t = lat.pose(ix, iy, b)
    free = graph.checker.free(x, y, t)
    for feet, edges, first in ((graph.start, graph.start_edges, True), (graph.goal, graph.goal_edges, False)):
        want = set()
        for side in (0, 1):
            foot = feet[side]
            if first:
                dx, dy, dt = rel(foot[:3], (x, y, t), 1 - side)
            else:
                dx, dy, dt = rel((x, y, t), foot[:3], side)
            ok = nao_set.reachable(nao, dx, dy, dt) & free
            want |= set(np.asarray(lat.encode(ix[ok], iy[ok], b[ok], 1 - side)).tolist())
        assert want == set(edges) and len(want) > 20


def test_start_move_resumes_the_backward_search(small_box_map, nao, nao_set, small_params,
                                                reference_dijkstra, exact_sole_free):
    params = replace(small_params, forward_search=False, initial_epsilon=1.0)
    planner = FootstepPlanner(small_box_map, nao, params, footstep_set=nao_set)
    planner.plan(S_START, S_GOAL)
    moved = (S_START[0] + 0.06, S_START[1] - 0.03, 0.2)
    again = planner.replan(start_pose=moved)
    assert planner.last_resumed
    check_plan(again, small_box_map, nao, exact_sole_free, start=moved, goal=S_GOAL)
    fresh = FootstepPlanner(small_box_map, nao, params, footstep_set=nao_set)
    ref = fresh.plan(moved, S_GOAL)
    assert again.cost == pytest.approx(ref.cost, rel=1e-9)
    assert again.cost == pytest.approx(reference_dijkstra(fresh.build(moved, S_GOAL)), rel=1e-9)
    assert again.expansions < ref.expansions
    # A map change starts afresh.
    planner.replan(floor_map=small_box_map)
    assert not planner.last_resumed


def test_clearance_keeps_every_sole_that_far_from_obstacles(box_map, nao, nao_set, small_params):
    """With a clearance c, every sole polygon stays ≥ c from every occupied cell (checked on
    the polygon's own sample points against the map's distance field); negative is refused."""
    from passo.footsteps import FootstepPlannerParams

    c = 0.03
    params = replace(small_params, clearance=c, until_first_solution=True, initial_epsilon=5.0)
    plan = FootstepPlanner(box_map, nao, params, footstep_set=nao_set).plan(START, GOAL)
    assert plan.found
    a, b = nao.half_size
    u, v = np.meshgrid(np.linspace(-a, a, 17), np.linspace(-b, b, 9))
    for f in plan.footsteps:
        cth, sth = np.cos(f.yaw), np.sin(f.yaw)
        x = f.x + cth * u - sth * v
        y = f.y + sth * u + cth * v
        d = box_map.distance_at(np.stack([x.ravel(), y.ravel()], -1))
        assert d.min() >= c - box_map.resolution, (f, d.min())
    with pytest.raises(InvalidArgument, match="clearance"):
        FootstepPlannerParams(clearance=-0.1)
