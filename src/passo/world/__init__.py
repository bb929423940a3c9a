"""The world: mesh import, voxelization, OctoMap octree (.bt), floor map, built-in worlds."""

from passo.world.floor_map import FREE, OCCUPIED, UNKNOWN, FloorMap

__all__ = ["FREE", "OCCUPIED", "UNKNOWN", "FloorMap"]
