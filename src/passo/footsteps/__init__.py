"""Footstep planning: footstep sets, the state lattice, sole checks, heuristics, ARA*, the planner.

The thesis' chapter 6 (after Hornung et al.'s ``footstep_planner``): plan the walk as
alternating footholds with anytime search. Start with :class:`FootstepPlanner`::

    planner = FootstepPlanner(floor_map, robot.humanoid)
    plan = planner.plan((0.0, 0.0, 0.0), (2.0, 1.0, 1.57))
    plan.to_json("footsteps.json")
"""

from passo.footsteps.ara_star import ARAStarOptions, SearchResult, SearchTree, Solution, ara_star
from passo.footsteps.environment import GOAL, START, FootstepGraph, foot_poses
from passo.footsteps.foot_spec import SIDES, FootSpec
from passo.footsteps.footstep_plan import (
    STATUSES,
    Footstep,
    FootstepPlan,
    SolutionRecord,
    arc_footsteps,
)
from passo.footsteps.footstep_set import (
    FootstepSet,
    footstep_set_from_limits,
    load_footstep_set,
    nao_footstep_set,
)
from passo.footsteps.heuristics import HEURISTICS, Heuristic
from passo.footsteps.lattice import Lattice, StepTable, relative_step, wrap_angle
from passo.footsteps.planner import FootstepPlanner, FootstepPlannerParams
from passo.footsteps.plot import plot_footstep_plan
from passo.footsteps.sole_check import COLLISION_MODES, SoleChecker

__all__ = [
    "COLLISION_MODES",
    "GOAL",
    "HEURISTICS",
    "SIDES",
    "START",
    "STATUSES",
    "ARAStarOptions",
    "FootSpec",
    "Footstep",
    "FootstepGraph",
    "FootstepPlan",
    "FootstepPlanner",
    "FootstepPlannerParams",
    "FootstepSet",
    "Heuristic",
    "Lattice",
    "SearchResult",
    "SearchTree",
    "SoleChecker",
    "Solution",
    "SolutionRecord",
    "StepTable",
    "ara_star",
    "arc_footsteps",
    "foot_poses",
    "footstep_set_from_limits",
    "load_footstep_set",
    "nao_footstep_set",
    "plot_footstep_plan",
    "relative_step",
    "wrap_angle",
]
