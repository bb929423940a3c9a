"""Triangle meshes of a robot's geometry objects, for drawing.

pinocchio's ``GeometryObject`` holds a coal shape (box, sphere, cylinder, capsule, cone,
convex or BVH mesh) plus, for meshes, the file it came from and its scale. viser draws
triangle meshes, so each shape becomes a ``trimesh.Trimesh`` in the geometry object's own frame.
"""

from __future__ import annotations

import os
from typing import Any

import coal
import numpy as np
import trimesh


def shape_to_trimesh(geometry: object, mesh_path: str = "", mesh_scale: np.ndarray | None = None) -> trimesh.Trimesh | None:
    """A triangle mesh of one coal shape, in the shape's frame; ``None`` for shapes we cannot draw."""
    if isinstance(geometry, coal.Box):
        return trimesh.creation.box(extents=2.0 * np.asarray(geometry.halfSide))
    if isinstance(geometry, coal.Sphere):
        return trimesh.creation.icosphere(subdivisions=2, radius=float(geometry.radius))
    if isinstance(geometry, coal.Cylinder):
        return trimesh.creation.cylinder(radius=float(geometry.radius), height=2.0 * float(geometry.halfLength), sections=24)
    if isinstance(geometry, coal.Capsule):
        return trimesh.creation.capsule(radius=float(geometry.radius), height=2.0 * float(geometry.halfLength), count=[16, 16])
    if isinstance(geometry, coal.Cone):
        return trimesh.creation.cone(radius=float(geometry.radius), height=2.0 * float(geometry.halfLength), sections=24)
    if mesh_path and os.path.exists(mesh_path):
        try:
            loaded = trimesh.load(mesh_path, force="mesh")
            if isinstance(loaded, trimesh.Trimesh) and len(loaded.faces):
                scale = np.ones(3) if mesh_scale is None else np.asarray(mesh_scale, dtype=float)
                loaded.apply_scale(scale) if np.allclose(scale, scale[0]) else loaded.apply_transform(np.diag([*scale, 1.0]))
                return loaded
        except Exception:  # an unreadable visual mesh falls back to the collision BVH below
            pass
    if hasattr(geometry, "vertices") and hasattr(geometry, "num_tris"):
        bvh: Any = geometry
        verts = np.asarray(bvh.vertices(), dtype=float)
        n = int(bvh.num_tris)
        if n == 0 or len(verts) == 0:
            return None
        tris = (bvh.tri_indices(i) for i in range(n))
        faces = np.array([[t[0], t[1], t[2]] for t in tris], dtype=np.int64)
        return trimesh.Trimesh(verts, faces, process=False)
    return None
