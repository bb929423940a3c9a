"""Points on a link's collision geometry, for bounding boxes, soles and heights.

coal's shapes (``Box``, ``Cylinder``, ``Sphere``, ``Capsule``, ``Cone``, ``Ellipsoid``,
convex and BVH meshes) expose their parameters; this module turns each into a set of points
on its surface in the geometry's own frame, enough to find a link's lowest face (the sole)
and a robot's height. For curved shapes the points are a fine polygonal sampling of the
surface (an approximation from inside by at most ``r (1 - cos(π/n))``).
"""

from __future__ import annotations

import coal
import numpy as np
import pinocchio as pin

_N_RING = 24


def _ring(r: float, z: float, n: int = _N_RING) -> np.ndarray:
    a = np.linspace(0.0, 2 * np.pi, n, endpoint=False)
    return np.column_stack([r * np.cos(a), r * np.sin(a), np.full(n, z)])


def _sphere_points(r: float, n: int = 12) -> np.ndarray:
    th = np.linspace(0.0, np.pi, n + 1)
    rings = [_ring(r * np.sin(t), r * np.cos(t)) for t in th]
    return np.vstack(rings)


def shape_points(geom: coal.CollisionGeometry) -> np.ndarray:
    """``(N, 3)`` points on the surface of a coal shape, in its own frame [m]."""
    if isinstance(geom, coal.Box):
        half = np.asarray(geom.halfSide)
        signs = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)], float)
        return signs * half
    if isinstance(geom, coal.Sphere):
        return _sphere_points(float(geom.radius))
    if isinstance(geom, coal.Ellipsoid):
        return _sphere_points(1.0) * np.asarray(geom.radii)
    if isinstance(geom, coal.Cylinder):
        r, h = float(geom.radius), float(geom.halfLength)
        return np.vstack([_ring(r, -h), _ring(r, h)])
    if isinstance(geom, coal.Cone):
        r, h = float(geom.radius), float(geom.halfLength)
        return np.vstack([_ring(r, -h), [[0.0, 0.0, h]]])
    if isinstance(geom, coal.Capsule):
        r, h = float(geom.radius), float(geom.halfLength)
        s = _sphere_points(r)
        return np.vstack([s[s[:, 2] >= 0] + [0, 0, h], s[s[:, 2] <= 0] - [0, 0, h]])
    if hasattr(geom, "vertices"):
        v = np.asarray(geom.vertices(), float)
        if v.size:
            return v.reshape(-1, 3)
    if hasattr(geom, "points"):
        return np.asarray(geom.points(), float).reshape(-1, 3)
    raise TypeError(f"no surface points for geometry of type {type(geom).__name__}")


def object_points(obj: pin.GeometryObject) -> np.ndarray:
    """Points of a pinocchio geometry object in its parent joint's frame [m]."""
    pts = shape_points(obj.geometry)  # meshes are loaded already scaled by pinocchio
    M = obj.placement
    return pts @ M.rotation.T + M.translation


def link_points_world(
    model: pin.Model, data: pin.Data, geom_model: pin.GeometryModel, frame_of_geom: list[str]
) -> dict[str, np.ndarray]:
    """Link (frame) name → ``(N, 3)`` world points of its collision geometry, at ``data``'s FK."""
    out: dict[str, list[np.ndarray]] = {}
    for obj, link in zip(geom_model.geometryObjects, frame_of_geom, strict=True):
        oMi = data.oMi[obj.parentJoint]
        pts = object_points(obj) @ oMi.rotation.T + oMi.translation
        out.setdefault(link, []).append(pts)
    return {k: np.vstack(v) for k, v in out.items()}
