"""Balance: ZMP (multibody and point mass) and support polygons (thesis ch. 8; Kajita ch. 3)."""

from passo.balance.support import (
    signed_distance,
    sole_polygon_from_pose,
    sole_polygons_world,
    support_polygon,
)
from passo.balance.zmp import GRAVITY, zmp_multibody, zmp_multibody_trajectory, zmp_point_mass

__all__ = [
    "GRAVITY",
    "signed_distance",
    "sole_polygon_from_pose",
    "sole_polygons_world",
    "support_polygon",
    "zmp_multibody",
    "zmp_multibody_trajectory",
    "zmp_point_mass",
]
