"""COLLADA meshes drawn with y (or x) up: turned to z up as their files declare.

A COLLADA file names its up axis in ``<asset><up_axis>`` (COLLADA 1.4.1 spec §5-10). The ROS
tools (rviz and MoveIt through assimp, which drop the root node's axis conversion), coal's
assimp loader (pinocchio's ``buildGeomFromUrdf``) and trimesh all keep the raw vertex
coordinates, and most URDF meshes are made for that: MeshLab and pycollada/trimesh label their
files ``Y_UP`` whatever the content (TIAGo's collision meshes match its STL visuals only raw).
Some files are only right turned as declared: iCub's (example-robot-data) load with the feet
0.06 m long, 0.16 m wide and lying across each other. :func:`passo.robot.load_robot` reads
meshes raw and takes the declared axis only when the raw reading gives no humanoid or feet
wider than long (``Robot.collada_up_axis`` then says so).

:func:`apply_up_axis` composes each geometry's placement with the rotation the file asks for,
``Y_UP``: ``R_x(+90°)`` (``y → z``, ``z → −y``); ``X_UP``: ``R_y(−90°)`` (``x → z``). No
library exposes the declared axis without loading the whole scene (pycollada would parse
every mesh again), so the header is read here with a bounded regular expression.
"""

from __future__ import annotations

import re
from functools import lru_cache
from pathlib import Path

import numpy as np
import pinocchio as pin

_UP = re.compile(rb"<up_axis>\s*([XYZ])_UP\s*</up_axis>", re.IGNORECASE)
_HEAD_BYTES = 65536  # <asset> comes first in a COLLADA document

_TO_Z_UP = {
    b"Z": None,
    b"Y": pin.SE3(pin.utils.rotate("x", np.pi / 2), np.zeros(3)),
    b"X": pin.SE3(pin.utils.rotate("y", -np.pi / 2), np.zeros(3)),
}


@lru_cache(maxsize=1024)
def collada_up_axis(path: str) -> str:
    """``"X"``, ``"Y"`` or ``"Z"``: the up axis a ``.dae`` file declares (``"Z"`` if it says none
    or cannot be read: the mesh is then taken as it is)."""
    try:
        with Path(path).open("rb") as f:
            head = f.read(_HEAD_BYTES)
    except OSError:
        return "Z"
    m = _UP.search(head)
    return m.group(1).upper().decode() if m else "Z"


def up_axis_correction(mesh_path: str) -> pin.SE3 | None:
    """The rotation mesh → z-up frame for one mesh file, ``None`` when there is none to make."""
    if not mesh_path.lower().endswith(".dae"):
        return None
    return _TO_Z_UP[collada_up_axis(mesh_path).encode()]


def has_turned_collada(*geom_models: pin.GeometryModel) -> bool:
    """Whether any geometry of the models is a COLLADA mesh declared y-up or x-up."""
    return any(up_axis_correction(str(o.meshPath or "")) is not None
               for g in geom_models for o in g.geometryObjects)


def apply_up_axis(geom_model: pin.GeometryModel) -> int:
    """Turn every y-up / x-up COLLADA geometry of ``geom_model`` to z up (in place).

    Returns:
        How many geometry objects were turned.
    """
    n = 0
    for obj in geom_model.geometryObjects:
        C = up_axis_correction(str(obj.meshPath or ""))
        if C is not None:
            obj.placement = obj.placement * C
            n += 1
    return n
