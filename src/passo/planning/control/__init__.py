"""Kinodynamic planning: OMPL's control-space planners with batched propagation.

Control spaces (:class:`RealVectorControlSpace`: torques, accelerations, velocity commands),
state spaces with velocities (:class:`PhaseSpace`), propagators (:class:`ODEPropagator`: RK4
on user dynamics; :class:`MuJoCoPropagator`: a robot's limb in MuJoCo, the rest welded in its
stance, batched through ``mujoco.rollout``), goal regions (:class:`GoalRegion`), the problem
(:class:`ControlProblem`) and the planners RRT, KPIECE1, EST, PDST and SST by OMPL name
through :func:`make_control_planner`, each returning a :class:`ControlPlanResult`.
"""

from passo.planning.control.car import CarSetup, car_problem, car_setup
from passo.planning.control.control_space import CONTROL_TYPES, RealVectorControlSpace
from passo.planning.control.goal import GoalRegion
from passo.planning.control.mujoco_limb import LimbModel, build_limb_model
from passo.planning.control.mujoco_propagator import MuJoCoPropagator
from passo.planning.control.ode_propagator import ODEPropagator, double_integrator, rk4_step
from passo.planning.control.phase_space import PhaseSpace
from passo.planning.control.planner import (
    CONTROL_PLANNERS,
    ControlPlanner,
    ControlPlannerOptions,
    control_planner_class,
    control_planner_names,
    make_control_planner,
)
from passo.planning.control.problem import ControlProblem
from passo.planning.control.propagator import StatePropagator
from passo.planning.control.result import ControlPlanResult

__all__ = [
    "CONTROL_PLANNERS",
    "CONTROL_TYPES",
    "CarSetup",
    "ControlPlanResult",
    "ControlPlanner",
    "ControlPlannerOptions",
    "ControlProblem",
    "GoalRegion",
    "LimbModel",
    "MuJoCoPropagator",
    "ODEPropagator",
    "PhaseSpace",
    "RealVectorControlSpace",
    "StatePropagator",
    "build_limb_model",
    "car_problem",
    "car_setup",
    "control_planner_class",
    "control_planner_names",
    "double_integrator",
    "make_control_planner",
    "rk4_step",
]
