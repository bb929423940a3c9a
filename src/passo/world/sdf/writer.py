"""Box worlds (the built-in ones) written as a Gazebo model folder, for Gazebo and for round trips.

``write_boxes_sdf(builtin_world("room").boxes, "room/", name="room")`` writes ``room/model.config``
and ``room/model.sdf``: one static model, one link, and per box a ``<collision>`` and a
``<visual>`` whose pose is the box centre and whose size its extents (numbers written with
``repr``, so they read back bit for bit). Put the folder's parent on ``GZ_SIM_RESOURCE_PATH`` and
``<include><uri>model://room</uri></include>`` it in a Gazebo world.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from pathlib import Path
from xml.sax.saxutils import quoteattr

from passo._io import write_text
from passo.errors import InvalidArgument, OutputError

_CONFIG = """<?xml version="1.0"?>
<model>
  <name>{name}</name>
  <version>1.0</version>
  <sdf version="{version}">model.sdf</sdf>
  <description>{description}</description>
</model>
"""


def _nums(values: Sequence[float]) -> str:
    return " ".join(repr(float(v)) for v in values)


def write_boxes_sdf(boxes: Sequence[Sequence[float]], folder: str | os.PathLike[str], *, name: str,
                    description: str = "", version: str = "1.9") -> Path:
    """Write boxes ``(x_min, y_min, z_min, x_max, y_max, z_max)`` [m] as a Gazebo model folder.

    Returns:
        The folder (created if missing; its ``model.config`` and ``model.sdf`` replaced).

    Raises:
        InvalidArgument: A box with min > max or not six numbers. OutputError: ``folder`` is a file.
    """
    out = Path(folder)
    if out.exists() and not out.is_dir():
        raise OutputError(f"{out} exists and is not a folder; choose another output path")
    shapes = []
    for i, b in enumerate(boxes):
        if len(b) != 6 or any(b[k] > b[k + 3] for k in range(3)):
            raise InvalidArgument(f"box {i} must be x_min y_min z_min x_max y_max z_max with min ≤ max, got {b}")
        centre = [(b[k] + b[k + 3]) / 2 for k in range(3)]
        size = [b[k + 3] - b[k] for k in range(3)]
        geom = f"<geometry><box><size>{_nums(size)}</size></box></geometry>"
        pose = f"<pose>{_nums(centre)} 0 0 0</pose>"
        shapes.append(f'      <collision name="box_{i}">{pose}{geom}</collision>\n'
                      f'      <visual name="box_{i}">{pose}{geom}</visual>\n')
    sdf = (f'<?xml version="1.0"?>\n<sdf version="{version}">\n  <model name={quoteattr(name)}>\n'
           "    <static>true</static>\n    <link name=\"boxes\">\n" + "".join(shapes)
           + "    </link>\n  </model>\n</sdf>\n")
    out.mkdir(parents=True, exist_ok=True)
    write_text(out / "model.sdf", sdf)
    esc = name.replace("&", "&amp;").replace("<", "&lt;")
    write_text(out / "model.config", _CONFIG.format(name=esc, version=version,
                                                    description=description.replace("&", "&amp;").replace("<", "&lt;")))
    return out
