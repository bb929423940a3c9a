"""What the viewer's tools do: pose check, footstep planning, walk, simulation.

Each action calls passo's own API (the same code the CLI runs), so what a person sees in the
viewer is what ``passo check-pose``, ``passo footsteps``, ``passo walk`` and ``passo simulate``
compute.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from passo.errors import PlanningError


def world_geometry(v: Any) -> Any:
    """The world's occupied voxels for the exact collision check (built once per viewer)."""
    if getattr(v, "_world_geometry", None) is None and v.world is not None:
        from passo.collision.world_geometry import WorldGeometry

        v._world_geometry = WorldGeometry.from_world(v.world)
    return getattr(v, "_world_geometry", None)


def check_pose(v: Any, pose: tuple[float, float, float]) -> Any:
    """The robot standing at ``pose``: free or the colliding links (``passo check-pose``)."""
    from passo.collision.pose import check_pose as _check
    from passo.viewer.app import PoseCheck

    wg = world_geometry(v)
    if wg is None:
        from passo.collision.world_geometry import WorldGeometry

        wg = WorldGeometry(np.zeros((0, 3)), 0.05, "empty")
    result = _check(v.robot, wg, pose)
    return PoseCheck(pose=(float(pose[0]), float(pose[1]), float(pose[2])), free=bool(result.free),
                     links=list(result.links), q=result.q)


def plan_footsteps(v: Any, on_solution: Any = None) -> Any:
    """ARA* from the viewer's start to its goal on its floor map (``passo footsteps``)."""
    from passo.footsteps import FootstepPlanner, FootstepPlannerParams

    if v.start_pose is None or v.goal_pose is None:
        raise PlanningError("set both a start and a goal first (Click sets: start / goal)")
    if v.floor_map is None:
        raise PlanningError("the viewer has no floor map; start it with a world (--world W)")
    params = getattr(v, "footstep_params", None) or FootstepPlannerParams()
    planner = FootstepPlanner(v.floor_map, v.robot.humanoid, params)
    return planner.plan(v.start_pose, v.goal_pose, on_solution=on_solution)


def build_walk(v: Any) -> Any:
    """Pattern generator + whole-body IK + checks on the viewer's footstep plan (``passo walk``)."""
    from passo.pipeline import walk_footsteps
    from passo.walking import WalkingParams

    plan = getattr(v, "plan_obj", None)
    if plan is None or not plan.found:
        raise PlanningError("plan the footsteps first (Plan footsteps)")
    params = getattr(v, "walking_params", None) or WalkingParams()
    return walk_footsteps(v.robot, plan, params, floor_map=v.floor_map, world=v.world)


def simulate(v: Any, outcome: Any) -> Any:
    """MuJoCo run of the viewer's walk (``passo simulate``): the :class:`SimResult`."""
    from passo.simulation import SimulationParams, simulate_trajectory

    plan = outcome.plan
    com_zmp = {"time": np.asarray(plan.time), "com": np.asarray(plan.com), "zmp": np.asarray(plan.zmp)}
    params = getattr(v, "simulation_params", None) or SimulationParams()
    result, _ = simulate_trajectory(v.robot, outcome.body.trajectory, params, world=v.world,
                                    com_zmp=com_zmp, phases=plan.phases)
    return result
