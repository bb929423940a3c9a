"""passo: humanoid robot motion planning.

From a mesh of the world and a URDF of the robot to a collision-free footstep plan, a
dynamically balanced whole-body walk, limb motions planned around obstacles and a physics
simulation that shows the robot stays on its feet.

Conventions (see ``docs/conventions.md``): SI units; world frame z up; yaw counter-clockwise
from +x; pinocchio's floating base layout ``q = [x, y, z, qx, qy, qz, qw, joints…]``.

The public API is re-exported here and imported lazily (``import passo`` stays fast; the
subpackage behind a name loads on first use)::

    import passo
    world = passo.load_world("room")
    robot = passo.load_robot("robovie-x")
"""

from __future__ import annotations

import importlib
from typing import Any

from passo.errors import PassoError

__version__ = "0.1.0"

# public name -> module that defines it
_EXPORTS: dict[str, str] = {
    # world
    "load_world": "passo.world",
    "World": "passo.world",
    "FloorMap": "passo.world.floor_map",
    # robot
    "load_robot": "passo.robot",
    "Robot": "passo.robot",
    "HumanoidSpec": "passo.robot",
    "LegSpec": "passo.robot",
    "StepLimits": "passo.robot",
    # collision
    "RobotCollisionChecker": "passo.collision",
    "SphereCollisionChecker": "passo.collision",
    "SphereModel": "passo.collision",
    "check_pose": "passo.collision.pose",
    # kinematics and balance
    "LegIK": "passo.kinematics",
    "solve_ik": "passo.kinematics",
    "frame_pose": "passo.kinematics",
    "frame_jacobian": "passo.kinematics",
    "com": "passo.kinematics",
    "zmp_multibody": "passo.balance",
    "zmp_point_mass": "passo.balance",
    "support_polygon": "passo.balance",
    "signed_distance": "passo.balance",
    # footsteps
    "FootstepPlanner": "passo.footsteps",
    "FootstepPlannerParams": "passo.footsteps",
    "FootstepPlan": "passo.footsteps",
    "Footstep": "passo.footsteps",
    # walking
    "CentroidalPlan": "passo.walking",
    "WholeBodyIK": "passo.walking",
    # planning
    "make_planner": "passo.planning",
    # simulation
    "SimulationParams": "passo.simulation",
    "simulate_walk_dir": "passo.simulation",
    "simulate_trajectory": "passo.simulation",
    # export
    "export_ros2": "passo.export",
    # trajectories, viewer
    "JointTrajectory": "passo.trajectory",
    "Viewer": "passo.viewer",
    "DisplayConfig": "passo.viewer",
}

__all__ = ["PassoError", "__version__", *sorted(_EXPORTS)]


def __getattr__(name: str) -> Any:
    module = _EXPORTS.get(name)
    if module is None:
        raise AttributeError(f"module 'passo' has no attribute {name!r}")
    value = getattr(importlib.import_module(module), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_EXPORTS))
