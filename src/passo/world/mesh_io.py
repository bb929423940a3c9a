"""Mesh import: OBJ, STL, PLY, OFF and COLLADA (``.dae``, through trimesh and pycollada).

The COLLADA asset's ``<unit meter="…">`` is applied automatically (the Willow Garage mesh is in
inches: ``meter="0.0254"``); ``scale`` overrides it. ``up="y"`` turns a Y-up mesh Z-up (binvox's
``-rotx``: a +90° turn about x, ``(x, y, z) → (x, −z, y)``). ``bbox`` crops the mesh exactly to
a box (triangles are clipped by the six planes with ``trimesh.intersections.slice_faces_plane``).
"""

from __future__ import annotations

import os
import xml.etree.ElementTree as ET
from collections.abc import Sequence
from pathlib import Path

import numpy as np
import trimesh
from numpy.typing import NDArray

from passo.errors import FileMissing, InvalidArgument, MeshError, UnsupportedFormat

MESH_FORMATS = (".obj", ".stl", ".ply", ".off", ".dae")
UP_AXES = ("z", "y")


def collada_unit(path: str | os.PathLike[str]) -> float:
    """Metres per unit of a COLLADA file (``<asset><unit meter=…>``), 1.0 when not given."""
    try:
        for _, elem in ET.iterparse(str(path), events=("end",)):
            tag = elem.tag.rsplit("}", 1)[-1]
            if tag == "unit":
                return float(elem.attrib.get("meter", "1"))
            if tag in ("asset",):
                break
    except (ET.ParseError, ValueError) as e:
        raise MeshError(f"{path} is not a valid COLLADA file: {e}") from e
    return 1.0


def check_bbox(bbox: Sequence[float] | NDArray[np.float64] | None) -> NDArray[np.float64] | None:
    """``bbox`` ``(xmin, ymin, zmin, xmax, ymax, zmax)`` as a ``(2, 3)`` array, validated."""
    if bbox is None:
        return None
    flat = np.asarray(bbox, dtype=float).reshape(-1)
    if flat.size != 6 or not np.all(np.isfinite(flat)):
        raise InvalidArgument(f"bbox needs six finite numbers xmin ymin zmin xmax ymax zmax, got {list(flat)}")
    b = flat.reshape(2, 3)
    if np.any(b[0] > b[1]):
        bad = [a for a, lo, hi in zip("xyz", b[0], b[1], strict=True) if lo > hi]
        raise InvalidArgument(f"bbox min exceeds max on {', '.join(bad)}: {b[0].tolist()} > {b[1].tolist()}; "
                              "give xmin ymin zmin xmax ymax zmax")
    return b


def load_mesh(path: str | os.PathLike[str], *, scale: float | None = None, up: str = "z",
              bbox: Sequence[float] | NDArray[np.float64] | None = None) -> trimesh.Trimesh:
    """Load a world mesh in metres, Z up, optionally cropped.

    Args:
        path: ``.obj``, ``.stl``, ``.ply``, ``.off`` or ``.dae`` file.
        scale: Metres per file unit; default 1, or the COLLADA unit.
        up: ``"z"`` (as is) or ``"y"`` (the file is Y-up).
        bbox: Crop box ``(xmin, ymin, zmin, xmax, ymax, zmax)`` [m], after scale and rotation.

    Raises:
        FileMissing, UnsupportedFormat: On a missing file or an unknown extension.
        MeshError: On an unreadable or empty mesh, or NaN/infinite vertices.
        InvalidArgument: On a bad scale, up axis or bbox.
    """
    p = Path(path)
    if not p.is_file():
        raise FileMissing(p, "mesh file")
    ext = p.suffix.lower()
    if ext not in MESH_FORMATS:
        raise UnsupportedFormat(p, MESH_FORMATS, "mesh")
    if up not in UP_AXES:
        raise InvalidArgument(f"up axis must be 'z' or 'y', got {up!r}")
    box = check_bbox(bbox)
    if scale is not None and (not np.isfinite(scale) or scale <= 0):
        raise InvalidArgument(f"scale must be a positive number, got {scale!r}")
    unit = collada_unit(p) if ext == ".dae" else 1.0
    try:
        loaded = trimesh.load(str(p), force="mesh", process=False)
    except Exception as e:  # trimesh and its loaders raise many kinds
        raise MeshError(f"cannot read mesh {p}: {type(e).__name__}: {e}") from e
    if not isinstance(loaded, trimesh.Trimesh) or len(loaded.faces) == 0:
        raise MeshError(f"mesh {p} has no triangles; export the surfaces as triangles")
    v = np.asarray(loaded.vertices, dtype=np.float64)
    if not np.all(np.isfinite(v)):
        n_bad = int((~np.isfinite(v)).any(axis=1).sum())
        raise MeshError(f"mesh {p} has {n_bad} vertices with NaN or infinite coordinates; fix the file")
    mesh = trimesh.Trimesh(v * (unit if scale is None else float(scale)), np.asarray(loaded.faces),
                           process=False)
    if not np.any(mesh.area_faces > 0.0):
        raise MeshError(f"mesh {p}: all {len(mesh.faces)} triangles have zero area (their corners "
                        "are on a line or a point); export the surfaces as real triangles")
    if up == "y":
        mesh.apply_transform(trimesh.transformations.rotation_matrix(np.pi / 2, [1, 0, 0]))
    if box is not None:
        mesh = crop_mesh(mesh, box)
        if len(mesh.faces) == 0:
            raise MeshError(f"nothing of mesh {p} lies inside bbox {box.ravel().tolist()}; "
                            f"the mesh spans {mesh_bounds_text(loaded, unit if scale is None else scale)}")
    return mesh


def mesh_bounds_text(mesh: trimesh.Trimesh, scale: float) -> str:
    b = np.asarray(mesh.bounds) * scale
    return f"{np.round(b[0], 3).tolist()} to {np.round(b[1], 3).tolist()} m"


def crop_mesh(mesh: trimesh.Trimesh, box: NDArray[np.float64]) -> trimesh.Trimesh:
    """The part of ``mesh`` inside ``box`` ``(2, 3)`` [m], triangles clipped at its faces."""
    v, f = np.asarray(mesh.vertices), np.asarray(mesh.faces)
    for axis in range(3):
        for sign, value in ((1.0, box[0, axis]), (-1.0, box[1, axis])):
            if len(f) == 0:
                break
            normal = np.zeros(3)
            normal[axis] = sign
            origin = np.zeros(3)
            origin[axis] = value
            v, f = trimesh.intersections.slice_faces_plane(v, f, plane_normal=normal, plane_origin=origin)[:2]
    return trimesh.Trimesh(v, f, process=False)
