"""State spaces: real vectors, SO(2)/SE(2), SO(3)/SE(3), compounds, robot joint groups."""

from passo.planning.spaces.base import StateSpace
from passo.planning.spaces.compound import CompoundSpace, SE2Space, SE3Space
from passo.planning.spaces.joint_group import JointGroupSpace
from passo.planning.spaces.real_vector import RealVectorSpace
from passo.planning.spaces.so2 import SO2Space, wrap_angle
from passo.planning.spaces.so3 import SO3Space

__all__ = [
    "CompoundSpace",
    "JointGroupSpace",
    "RealVectorSpace",
    "SE2Space",
    "SE3Space",
    "SO2Space",
    "SO3Space",
    "StateSpace",
    "wrap_angle",
]
