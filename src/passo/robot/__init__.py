"""The robot: URDF/xacro loading, humanoid description, frames, planning description.

Public names: :func:`load_robot`, :class:`Robot`, :class:`HumanoidSpec`, :class:`LegSpec`,
:class:`StepLimits`, :data:`BUILTIN_ROBOTS`.
"""

from passo.robot.builtin import BUILTIN_ROBOTS, builtin_robot_path
from passo.robot.humanoid import HumanoidSpec, LegSpec, StepLimits
from passo.robot.robot import Robot, load_robot

__all__ = [
    "BUILTIN_ROBOTS",
    "HumanoidSpec",
    "LegSpec",
    "Robot",
    "StepLimits",
    "builtin_robot_path",
    "load_robot",
]
