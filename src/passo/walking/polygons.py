"""Sole and support polygons for the walk: placing soles, shrinking them, clamping a ZMP.

The support polygon is the convex hull of the soles in contact (scipy's Qhull); the distance
of a point to a convex polygon's edges is a few lines of numpy written here because the
generators need the closest point inside a shrunk polygon (to clamp the modified foot
placement), which no library offers for 2D polygons directly.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from scipy.spatial import ConvexHull


def place_sole(pose: np.ndarray, sole: np.ndarray) -> np.ndarray:
    """The sole polygon ``(K, 2)`` (around the sole centre) placed at ``pose = (x, y, z, yaw)``."""
    c, s = np.cos(pose[3]), np.sin(pose[3])
    r = np.array([[c, -s], [s, c]])
    return np.asarray(sole, dtype=float) @ r.T + np.asarray(pose[:2], dtype=float)


def convex_hull(points: np.ndarray) -> np.ndarray:
    """Counter-clockwise convex hull ``(M, 2)`` of 2D points."""
    pts = np.asarray(points, dtype=float).reshape(-1, 2)
    hull = ConvexHull(pts)
    return pts[hull.vertices]  # Qhull gives 2D hull vertices counter-clockwise


def support_hull(poses: Sequence[np.ndarray], soles: Sequence[np.ndarray]) -> np.ndarray:
    """Convex hull of the soles at ``poses``."""
    return convex_hull(np.vstack([place_sole(p, s) for p, s in zip(poses, soles, strict=True)]))


def signed_distance(points: np.ndarray, polygon: np.ndarray) -> np.ndarray:
    """Signed distance [m] of ``(N, 2)`` points to a counter-clockwise convex polygon, > 0 inside."""
    pts = np.atleast_2d(np.asarray(points, dtype=float))
    a = np.asarray(polygon, dtype=float)
    b = np.roll(a, -1, axis=0)
    e = b - a
    length = np.linalg.norm(e, axis=1)
    n = np.column_stack([-e[:, 1], e[:, 0]]) / length[:, None]  # inward normals (CCW)
    d_plane = np.einsum("nkj,kj->nk", pts[:, None, :] - a[None], n)
    inside = d_plane.min(axis=1)
    # Outside: the Euclidean distance to the nearest edge segment.
    t = np.clip(np.einsum("nkj,kj->nk", pts[:, None, :] - a[None], e) / length**2, 0.0, 1.0)
    closest = a[None] + t[..., None] * e[None]
    dist = np.linalg.norm(pts[:, None, :] - closest, axis=2).min(axis=1)
    return np.where(inside >= 0, inside, -dist)


def clamp_into(point: np.ndarray, polygon: np.ndarray, margin: float) -> np.ndarray:
    """The point itself if at least ``margin`` inside the convex polygon, else the closest such point.

    The polygon is shrunk by ``margin`` (each edge moved inward; for the rectangles and hulls
    used here the shrunk polygon is the intersection of the moved half-planes); if the
    polygon is thinner than ``2 margin`` its centroid is returned.
    """
    p = np.asarray(point, dtype=float)
    a = np.asarray(polygon, dtype=float)
    e = np.roll(a, -1, axis=0) - a
    n = np.column_stack([-e[:, 1], e[:, 0]]) / np.linalg.norm(e, axis=1)[:, None]
    off = np.einsum("kj,kj->k", a, n) + margin  # half-planes n·x ≥ off
    if np.all(n @ p >= off - 1e-12):
        return p
    # Small QP: min |x - p|² s.t. n x ≥ off, by projecting onto active sets of one or two edges.
    best, best_d = None, np.inf
    k = len(a)
    for i in range(k):
        x = p + (off[i] - n[i] @ p) * n[i]
        if np.all(n @ x >= off - 1e-9) and np.linalg.norm(x - p) < best_d:
            best, best_d = x, float(np.linalg.norm(x - p))
        for j in range(i + 1, k):
            m = np.vstack([n[i], n[j]])
            if abs(np.linalg.det(m)) < 1e-12:
                continue
            x = np.linalg.solve(m, np.array([off[i], off[j]]))
            if np.all(n @ x >= off - 1e-9) and np.linalg.norm(x - p) < best_d:
                best, best_d = x, float(np.linalg.norm(x - p))
    return best if best is not None else a.mean(axis=0)
