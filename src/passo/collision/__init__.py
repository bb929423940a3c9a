"""Collision checking: exact (coal through pinocchio) and batched conservative (spheres).

* :class:`RobotCollisionChecker` — exact self-collision under the allowed-collision matrix and
  robot-vs-world (the world's octree as a ``coal.OcTree``), colliding pairs and links, and
  distances with closest points for the pairs that do not touch (I-COLLIDE's answer).
* :class:`SphereModel` — spheres that cover every link's collision geometry.
* :class:`SphereCollisionChecker` — ``check_batch(Q)`` for many configurations at once, against a
  3D distance field of the world; never calls a colliding configuration free.
* :class:`MovingObjectsScene` — many moving objects, all colliding pairs each frame
  (I-COLLIDE's N-body problem: a compiled coherent broad phase and warm-started GJK, coal for
  near-touching pairs; coal's broad-phase managers selectable for comparison).
* :func:`check_pose` — the robot standing at ``(x, y, yaw)`` on a world: free or which links.
"""

from passo.collision.acm import adjacent_link_pairs, disabled_link_pairs
from passo.collision.batch_fk import BatchKinematics
from passo.collision.checker import RobotCollisionChecker
from passo.collision.distance_field import VoxelDistanceField
from passo.collision.moving_scene import METHODS, MovingObjectsScene, brute_force_pairs
from passo.collision.pose import PoseCheck, check_pose, standing_configuration
from passo.collision.report import WORLD, CollisionReport, DistanceReport, PairDistance
from passo.collision.sphere_checker import SphereCollisionChecker
from passo.collision.sphere_model import SphereModel, SphereModelOptions
from passo.collision.world_geometry import WorldGeometry

__all__ = [
    "METHODS",
    "WORLD",
    "BatchKinematics",
    "CollisionReport",
    "DistanceReport",
    "MovingObjectsScene",
    "PairDistance",
    "PoseCheck",
    "RobotCollisionChecker",
    "SphereCollisionChecker",
    "SphereModel",
    "SphereModelOptions",
    "VoxelDistanceField",
    "WorldGeometry",
    "adjacent_link_pairs",
    "brute_force_pairs",
    "check_pose",
    "disabled_link_pairs",
    "standing_configuration",
]
