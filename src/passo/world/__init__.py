"""The world: mesh import, voxelization, OctoMap octree (.bt), floor map, built-in worlds.

``load_world(source, …) -> World`` is the entry point; ``World.floor_map(…) -> FloorMap``
flattens it for footstep planning (thesis ch. 4 and 6.1).
"""

from passo.world.builtin import BUILTIN_WORLDS, builtin_world_mesh, builtin_world_route
from passo.world.floor_map import FREE, OCCUPIED, UNKNOWN, FloorMap
from passo.world.octree import OccupancyOctree
from passo.world.world import World, load_world

__all__ = [
    "BUILTIN_WORLDS",
    "FREE",
    "OCCUPIED",
    "UNKNOWN",
    "FloorMap",
    "OccupancyOctree",
    "World",
    "builtin_world_mesh",
    "builtin_world_route",
    "load_world",
]
