"""Sampling-based motion planning: spaces, batched validity, the thesis' planners, paths.

Planners by OMPL name (case-insensitive) through :func:`make_planner`; each returns a
:class:`PlanResult` with a :class:`PlannerStatus`.
"""

from passo.planning.limb import LimbOptions, LimbPlan, LimbSetup, plan_limb_motion
from passo.planning.path import (
    reduce_vertices,
    shortcut,
    simplify,
    smooth_bspline,
    time_parameterize,
    to_joint_trajectory,
)
from passo.planning.planner import (
    PLANNERS,
    Planner,
    PlannerOptions,
    make_planner,
    planner_class,
    planner_names,
)
from passo.planning.problem import MotionProblem, Termination
from passo.planning.result import PlannerStats, PlannerStatus, PlanResult
from passo.planning.rigid_body import RigidBodySetup
from passo.planning.samplers import (
    GaussianValidSampler,
    ObstacleBasedValidSampler,
    UniformValidSampler,
)
from passo.planning.spaces import (
    CompoundSpace,
    JointGroupSpace,
    RealVectorSpace,
    SE2Space,
    SE3Space,
    SO2Space,
    SO3Space,
    StateSpace,
)
from passo.planning.validity import MotionValidator, vectorize_validity

__all__ = [
    "PLANNERS",
    "CompoundSpace",
    "GaussianValidSampler",
    "JointGroupSpace",
    "LimbOptions",
    "LimbPlan",
    "LimbSetup",
    "MotionProblem",
    "MotionValidator",
    "ObstacleBasedValidSampler",
    "PlanResult",
    "Planner",
    "PlannerOptions",
    "PlannerStats",
    "PlannerStatus",
    "RealVectorSpace",
    "RigidBodySetup",
    "SE2Space",
    "SE3Space",
    "SO2Space",
    "SO3Space",
    "StateSpace",
    "Termination",
    "UniformValidSampler",
    "make_planner",
    "plan_limb_motion",
    "planner_class",
    "planner_names",
    "reduce_vertices",
    "shortcut",
    "simplify",
    "smooth_bspline",
    "time_parameterize",
    "to_joint_trajectory",
    "vectorize_validity",
]
