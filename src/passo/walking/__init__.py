"""Walking: LIP-3D pattern generators, swing feet and the whole-body trajectory (thesis ch. 9).

A footstep plan becomes a :class:`CentroidalPlan` (CoM, ZMP, feet, contact phases) through one
of two generators — ``"lipm"``, the thesis' LIP-3D walking primitives with Kajita's modified
foot placement, or ``"preview"``, Kajita's ZMP preview control — and then a joint trajectory
through :class:`WholeBodyIK`, whose full-model CoM follows the plan::

    plan = generate(footstep_plan, robot.humanoid, WalkingParams(generator="lipm"))
    result = WholeBodyIK(robot).solve(plan)
    result.trajectory.to_csv("trajectory.csv")
"""

from passo.walking.centroidal_plan import CentroidalPlan
from passo.walking.checks import (
    CollisionCheck,
    LimitCheck,
    ZmpCheck,
    check_collisions,
    check_limits,
    check_zmp,
    finite_differences,
    step_velocity_ratios,
)
from passo.walking.generate import generate
from passo.walking.lip import (
    best_support_point,
    foot_placement,
    lip_state,
    modified_foot_placement,
    primitive,
    primitive_end_velocity,
    time_constant,
)
from passo.walking.params import GENERATOR_NAMES, WalkingParams
from passo.walking.swing import apex_height, swing_trajectory
from passo.walking.timeline import LEFT, RIGHT, Phase, build_timeline, footstep_arrays
from passo.walking.walking_parameters import footsteps_from_parameters
from passo.walking.whole_body import WholeBodyIK, WholeBodyResult
from passo.walking.zmp_correction import correct_multibody_zmp

__all__ = [
    "GENERATOR_NAMES",
    "LEFT",
    "RIGHT",
    "CentroidalPlan",
    "CollisionCheck",
    "LimitCheck",
    "Phase",
    "WalkingParams",
    "WholeBodyIK",
    "WholeBodyResult",
    "ZmpCheck",
    "apex_height",
    "best_support_point",
    "build_timeline",
    "check_collisions",
    "check_limits",
    "check_zmp",
    "correct_multibody_zmp",
    "finite_differences",
    "foot_placement",
    "footstep_arrays",
    "footsteps_from_parameters",
    "generate",
    "lip_state",
    "modified_foot_placement",
    "primitive",
    "primitive_end_velocity",
    "step_velocity_ratios",
    "swing_trajectory",
    "time_constant",
]
