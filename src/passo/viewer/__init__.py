"""The web viewer (viser): Rviz's displays and tools for passo's worlds, robots, plans and walks."""

from passo.viewer.app import PoseCheck, Viewer, ray_floor_hit
from passo.viewer.config import DisplayConfig
from passo.viewer.walk_data import WalkData

__all__ = ["DisplayConfig", "PoseCheck", "Viewer", "WalkData", "ray_floor_hit"]
