"""An SDF scene as a :class:`~passo.world.World`: primitives and meshes voxelized, a plane the floor.

Each geometry is turned into triangles in the world frame: ``box`` (``trimesh.creation.box``),
``cylinder`` and ``capsule`` along the geometry's z, ``sphere``, ``ellipsoid`` (a scaled sphere);
round shapes get enough facets that their sagitta stays under a tenth of a voxel. A ``mesh`` is
read by :func:`passo.world.mesh_io.load_mesh` — COLLADA's ``<unit meter>`` applied (STL and OBJ
are metres, as Gazebo reads them), a COLLADA ``<up_axis>Y_UP`` turned Z-up — then ``<scale>`` per
axis. Primitives are solid: each is voxelized on its own with its interior filled; meshes are
surfaces (``fill=True`` fills their closed interiors, as ``passo map --fill``). A horizontal
``plane`` is not voxelized: it is the ground (``World.floor_z`` at its height,
``has_floor=False``: the floor map stands every cell on it, as Gazebo's ground plane); the
highest such plane counts.
"""

from __future__ import annotations

import os
import xml.etree.ElementTree as ET
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
import trimesh

from passo.errors import SdfError
from passo.progress import stage
from passo.world.mesh_io import check_bbox, load_mesh
from passo.world.octree import OccupancyOctree
from passo.world.sdf.reader import SdfGeometry, SdfScene, read_sdf
from passo.world.voxelize import check_resolution, voxelize_surface

_SAGITTA = 0.1  # [voxels] the largest gap between a round surface and its facets
_MAX_SECTIONS = 256


def _sections(radius: float, resolution: float) -> int:
    """Facets around a circle of ``radius`` so that ``r (1 − cos(π / n)) ≤ 0.1 voxel``."""
    ratio = min(_SAGITTA * resolution / max(radius, 1e-9), 1.0)
    n = int(np.ceil(np.pi / np.arccos(1.0 - ratio))) if ratio < 1.0 else 8
    return int(np.clip(n, 16, _MAX_SECTIONS))


def _collada_y_up(path: Path) -> bool:
    try:
        for _, el in ET.iterparse(str(path), events=("end",)):
            tag = el.tag.rsplit("}", 1)[-1]
            if tag == "up_axis":
                return (el.text or "").strip().upper() == "Y_UP"
            if tag == "asset":
                break
    except ET.ParseError:
        return False  # load_mesh reports a broken file
    return False


def primitive_mesh(g: SdfGeometry, resolution: float) -> trimesh.Trimesh:
    """The triangles of a primitive geometry (box, cylinder, sphere, capsule, ellipsoid), in the world."""
    p, T = g.params, g.T_world_geom
    if g.kind == "box":
        m = trimesh.creation.box(extents=p["size"], transform=T)
    elif g.kind == "cylinder":
        m = trimesh.creation.cylinder(p["radius"], height=p["length"],
                                      sections=_sections(p["radius"], resolution), transform=T)
    elif g.kind == "capsule":
        n = _sections(p["radius"], resolution)
        m = trimesh.creation.capsule(height=p["length"], radius=p["radius"], count=[n, n], transform=T)
    elif g.kind in ("sphere", "ellipsoid"):
        radii = [p["radius"]] * 3 if g.kind == "sphere" else p["radii"]
        n = _sections(max(radii), resolution)
        m = trimesh.creation.uv_sphere(radius=1.0, count=[n, n])
        m.apply_transform(T @ np.diag([*radii, 1.0]))
    else:  # pragma: no cover - the reader names only these
        raise SdfError(f"not a primitive: {g.kind}")
    return m


def _mesh_geometry(g: SdfGeometry, cache: dict[Path, trimesh.Trimesh]) -> trimesh.Trimesh:
    path = Path(g.params["path"])
    if path not in cache:
        m = load_mesh(path, up="y" if path.suffix.lower() == ".dae" and _collada_y_up(path) else "z")
        cache[path] = m
    m = cache[path].copy()
    scale = np.asarray(g.params["scale"], dtype=float)
    if np.any(scale == 0) or not np.all(np.isfinite(scale)):
        raise SdfError(f"mesh {g.params['uri']} of model {g.model!r} has <scale> {scale.tolist()}; "
                       "give non-zero scales")
    m.apply_transform(g.T_world_geom @ np.diag([*scale, 1.0]))
    return m


def _ground_height(g: SdfGeometry) -> float:
    n = np.asarray(g.params["normal"], dtype=float)
    n_world = g.T_world_geom[:3, :3] @ (n / max(np.linalg.norm(n), 1e-12))
    if n_world[2] < 0.999:
        raise SdfError(f"plane of model {g.model!r} link {g.link!r} has normal {np.round(n_world, 3).tolist()} "
                       "in the world; passo turns only a horizontal plane (normal 0 0 1) into the floor; "
                       "model a slope as a box or mesh")
    return float(g.T_world_geom[2, 3])


def scene_meshes(scene: SdfScene, resolution: float) -> tuple[list[tuple[trimesh.Trimesh, bool]], float | None]:
    """``[(mesh in the world, solid)]`` for every geometry, and the ground plane's height (or ``None``)."""
    parts: list[tuple[trimesh.Trimesh, bool]] = []
    ground: float | None = None
    cache: dict[Path, trimesh.Trimesh] = {}
    for g in scene.geometries:
        if g.kind == "plane":
            h = _ground_height(g)
            ground = h if ground is None else max(ground, h)
        elif g.kind == "mesh":
            parts.append((_mesh_geometry(g, cache), False))
        else:
            parts.append((primitive_mesh(g, resolution), True))
    return parts, ground


def load_sdf_world(source: str | os.PathLike[str], *, resolution: float = 0.05,
                   model_path: str | os.PathLike[str] | Sequence[str | os.PathLike[str]] | None = None,
                   geometry: str = "collision", fill: bool | None = None, bbox: Any = None,
                   mark_free: bool = False, max_bytes: int | None = None) -> Any:
    """A :class:`~passo.world.World` from an SDF world or model file, or a Gazebo model folder.

    Args:
        source: ``.sdf`` / ``.world`` file or model folder.
        resolution: Voxel size [m].
        model_path: Extra folders for ``model://`` URIs, searched first.
        geometry: ``"collision"`` (default) or ``"visual"``.
        fill: Also fill the closed interiors of meshes (primitives are always solid).
        bbox: Crop ``(xmin, ymin, zmin, xmax, ymax, zmax)`` [m]: voxels outside are dropped.
        mark_free: Mark the unknown space inside the bounds free.
        max_bytes: Memory budget for voxelization.

    Raises:
        SdfError: See :func:`~passo.world.sdf.read_sdf`; a world with no geometry; a tilted plane.
    """
    from passo.world.world import World, _detect_floor, fill_interiors

    r = check_resolution(resolution)
    box = check_bbox(bbox)
    with stage(f"reading {Path(source).name}"):
        scene = read_sdf(source, model_path=model_path, geometry=geometry)
        parts, ground = scene_meshes(scene, r)
    if not parts:
        what = "only a ground plane" if ground is not None else "no geometry at all"
        raise SdfError(f"{scene.file}: {len(scene.models)} model(s) but {what} to build a map from "
                       f"(geometry={geometry!r}); give a world with collision or visual shapes")
    n_tri = sum(len(m.faces) for m, _ in parts)
    with stage(f"voxelizing {scene.name} at {r:g} m ({len(parts)} shapes, {n_tri} triangles)"):
        keys_all = []
        for mesh, solid in parts:
            k = voxelize_surface(mesh.triangles, r, max_bytes=max_bytes, unique=solid or bool(fill))
            if solid or fill:
                k = fill_interiors(k, max_bytes=max_bytes, resolution=r)
            keys_all.append(k)
        keys = np.concatenate(keys_all)
    union = trimesh.util.concatenate([m for m, _ in parts])
    assert isinstance(union, trimesh.Trimesh)
    bounds = np.array(union.bounds, dtype=float)
    if box is not None:
        lo_k, hi_k = np.floor(box[0] / r), np.ceil(box[1] / r) - 1
        keys = keys[np.all((keys >= lo_k) & (keys <= hi_k), axis=1)]
        bounds = np.stack([np.maximum(bounds[0], box[0]), np.minimum(bounds[1], box[1])])
        if len(keys) == 0:
            raise SdfError(f"nothing of {scene.file} lies inside bbox {box.ravel().tolist()}; the world spans "
                           f"{np.round(union.bounds, 3).tolist()} m")
    free_box = None
    if mark_free:
        lo = np.floor(bounds[0] / r).astype(np.int64)
        free_box = (lo, np.maximum(np.ceil(bounds[1] / r).astype(np.int64) - 1, lo))
    with stage("building the octree"):
        octree = OccupancyOctree.from_voxels(keys, r, free_box=free_box)
    if ground is not None:
        floor_z, has_floor = ground, False
    else:
        floor_z, has_floor = _detect_floor(octree, bounds)
    models = [{"name": m.name, "pose": m.pose(), "static": m.static, "file": m.file, "geometries": m.geometries}
              for m in scene.models]
    return World(scene.name, octree, union, bounds, floor_z, has_floor, str(scene.file), models=models)
