"""Kinematics of a humanoid: FK, Jacobians, velocities, numerical and analytic IK, CoM.

Thesis chapter 7 (Kajita et al., *Introduction to Humanoid Robotics*, ch. 2–3), on pinocchio.
Every function takes ``robot`` as a passo ``Robot`` or a bare ``pin.Model``.
"""

from passo.kinematics.com import com, com_jacobian, total_mass
from passo.kinematics.forward import (
    base_twist_to_v,
    frame_jacobian,
    frame_pose,
    frame_poses,
    frame_velocity,
    link_twists,
)
from passo.kinematics.ik_numerical import ComTarget, FrameTarget, IKOptions, IKResult, solve_ik
from passo.kinematics.leg_ik import LegIK, LegIKSolution
from passo.kinematics.leg_structure import LegGeometry, leg_geometry
from passo.kinematics.velocity import joint_velocities_for_twist

__all__ = [
    "ComTarget",
    "FrameTarget",
    "IKOptions",
    "IKResult",
    "LegGeometry",
    "LegIK",
    "LegIKSolution",
    "base_twist_to_v",
    "com",
    "com_jacobian",
    "frame_jacobian",
    "frame_pose",
    "frame_poses",
    "frame_velocity",
    "joint_velocities_for_twist",
    "leg_geometry",
    "link_twists",
    "solve_ik",
    "total_mass",
]
