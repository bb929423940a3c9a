"""Paths after planning: simplification and time parameterization."""

from passo.planning.path.simplify import reduce_vertices, shortcut, simplify, smooth_bspline
from passo.planning.path.time_parameterize import time_parameterize, to_joint_trajectory

__all__ = [
    "reduce_vertices",
    "shortcut",
    "simplify",
    "smooth_bspline",
    "time_parameterize",
    "to_joint_trajectory",
]
