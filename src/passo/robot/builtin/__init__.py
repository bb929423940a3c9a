"""The built-in robots, shipped as URDF files written by us from public specifications.

See :mod:`passo.robot.builtin._generate` for their dimensions and how they were made.
"""

from __future__ import annotations

from pathlib import Path

from passo.errors import UnknownName

HERE = Path(__file__).resolve().parent

BUILTIN_ROBOTS: dict[str, str] = {
    "robovie-x": "Vstone Robovie-X: 0.34 m, 1.3 kg, 17 joints, 5-DoF legs (no hip yaw)",
    "passo-mini": "small humanoid with Kajita's 6-DoF legs (intersecting hip and ankle axes), "
    "3-DoF arms and a 2-DoF head: 20 joints, 0.43 m, 1.75 kg",
}

_FILES = {"robovie-x": "robovie_x.urdf", "passo-mini": "passo_mini.urdf"}


def builtin_robot_path(name: str) -> Path:
    """The URDF file of a built-in robot."""
    if name not in _FILES:
        raise UnknownName("built-in robot", name, BUILTIN_ROBOTS)
    return HERE / _FILES[name]
