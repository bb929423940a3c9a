"""Walking: LIP-3D pattern generators, swing feet and the whole-body trajectory (thesis ch. 9)."""

from passo.walking.centroidal_plan import CentroidalPlan
from passo.walking.generate import generate
from passo.walking.params import GENERATOR_NAMES, WalkingParams

__all__ = ["GENERATOR_NAMES", "CentroidalPlan", "WalkingParams", "generate"]
