"""The viewer's display configuration: which displays are shown, with which properties.

Mirrors Rviz's display panel: each display has an ``enabled`` flag and a few properties
(Rviz's property tables). The whole configuration saves to and loads from JSON, so a person
can keep the view they set up (Rviz's ``.rviz`` files). Unknown keys are an error naming
the key and the keys it could be.
"""

from __future__ import annotations

import dataclasses
import difflib
import json
import os
from dataclasses import dataclass, field
from typing import Any

from passo._io import write_json
from passo.errors import FileMissing, InvalidArgument


@dataclass
class GridDisplay:
    """Rviz's Grid: a reference grid on a plane."""

    enabled: bool = True
    cell_count: int = 20
    cell_size: float = 0.5
    color: tuple[int, int, int] = (160, 160, 160)
    alpha: float = 0.6
    plane: str = "xy"


@dataclass
class MapDisplay:
    """Rviz's Map: the 2D floor occupancy (occupied black, free white, unknown grey)."""

    enabled: bool = True
    alpha: float = 0.85
    show_distance: bool = False


@dataclass
class OctreeDisplay:
    """OctoMap's occupied cells as boxes, coloured by height."""

    enabled: bool = True
    alpha: float = 1.0
    max_cells: int = 60000
    colormap: str = "viridis"
    hide_floor: bool = True


@dataclass
class RobotModelDisplay:
    """Rviz's RobotModel: visual or collision geometry, with transparency."""

    enabled: bool = True
    geometry: str = "visual"
    alpha: float = 1.0


@dataclass
class TFDisplay:
    """Rviz's TF: the frames with their names, axes and arrows to their parents."""

    enabled: bool = False
    show_names: bool = False
    show_axes: bool = True
    show_arrows: bool = True
    axes_length: float = 0.03


@dataclass
class MarkersDisplay:
    """Footsteps, paths, CoM and ZMP traces, support polygons."""

    enabled: bool = True
    footsteps: bool = True
    com_trace: bool = True
    zmp_trace: bool = True
    support_polygons: bool = False


@dataclass
class OdometryDisplay:
    """Rviz's Odometry: the trail of the base."""

    enabled: bool = True
    keep: int = 200
    color: tuple[int, int, int] = (255, 140, 0)


@dataclass
class DisplayConfig:
    """All displays and the camera view (``orbit``, ``first_person`` or ``top_down``)."""

    grid: GridDisplay = field(default_factory=GridDisplay)
    map: MapDisplay = field(default_factory=MapDisplay)
    octree: OctreeDisplay = field(default_factory=OctreeDisplay)
    robot_model: RobotModelDisplay = field(default_factory=RobotModelDisplay)
    tf: TFDisplay = field(default_factory=TFDisplay)
    markers: MarkersDisplay = field(default_factory=MarkersDisplay)
    odometry: OdometryDisplay = field(default_factory=OdometryDisplay)
    view: str = "orbit"

    VIEWS = ("orbit", "first_person", "top_down")

    def __post_init__(self) -> None:
        if self.view not in self.VIEWS:
            raise InvalidArgument(f"unknown view {self.view!r}; use one of {', '.join(self.VIEWS)}")
        if self.robot_model.geometry not in ("visual", "collision"):
            raise InvalidArgument("robot_model.geometry must be 'visual' or 'collision'")
        if self.grid.plane not in ("xy", "xz", "yz"):
            raise InvalidArgument("grid.plane must be 'xy', 'xz' or 'yz'")

    def to_dict(self) -> dict[str, Any]:
        """A JSON-ready dictionary."""
        return dataclasses.asdict(self)

    def save(self, path: str | os.PathLike[str]) -> None:
        """Write the configuration as JSON (atomically)."""
        write_json(path, self.to_dict())

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> DisplayConfig:
        """Build from a dictionary; unknown keys are errors naming the nearest valid key."""
        if not isinstance(data, dict):
            raise InvalidArgument("a display configuration is a JSON object")
        kwargs: dict[str, Any] = {}
        fields = {f.name: f for f in dataclasses.fields(cls)}
        for key, value in data.items():
            if key not in fields:
                raise InvalidArgument(_unknown(key, fields, "display"))
            if key == "view":
                kwargs[key] = str(value)
                continue
            sub_cls = fields[key].default_factory  # type: ignore[misc]
            if not isinstance(value, dict):
                raise InvalidArgument(f"display {key!r} must be an object of properties")
            sub_fields = {f.name: f for f in dataclasses.fields(sub_cls)}  # type: ignore[arg-type]
            sub_kwargs = {}
            for k, v in value.items():
                if k not in sub_fields:
                    raise InvalidArgument(_unknown(k, sub_fields, f"property of {key}"))
                sub_kwargs[k] = tuple(v) if isinstance(v, list) else v
            kwargs[key] = sub_cls(**sub_kwargs)  # type: ignore[operator]
        return cls(**kwargs)

    @classmethod
    def load(cls, path: str | os.PathLike[str]) -> DisplayConfig:
        """Read a configuration saved by :meth:`save`."""
        if not os.path.exists(path):
            raise FileMissing(path, "display configuration")
        try:
            data = json.loads(open(path).read())
        except json.JSONDecodeError as e:
            raise InvalidArgument(f"{path} is not valid JSON: {e}") from e
        return cls.from_dict(data)


def _unknown(key: str, known: dict[str, Any], what: str) -> str:
    close = difflib.get_close_matches(key, list(known), n=1)
    hint = f" (did you mean {close[0]!r}?)" if close else ""
    return f"unknown {what} {key!r}{hint}; known: {', '.join(sorted(known))}"
