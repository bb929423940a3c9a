"""Support polygons for the walk, on :mod:`passo.balance`: placing soles, hulls, clamping a ZMP.

:func:`clamp_into` (the closest point at least a margin inside a convex polygon) is written
here because the generators need it to keep the modified foot placement inside the planned
sole, and neither :mod:`passo.balance` nor scipy offer the projection onto a shrunk polygon.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from passo.balance import signed_distance as _signed_distance
from passo.balance import sole_polygon_from_pose, support_polygon


def place_sole(pose: np.ndarray, sole: np.ndarray) -> np.ndarray:
    """The sole polygon ``(K, 2)`` (around the sole centre) placed at ``pose = (x, y, z, yaw)``."""
    return sole_polygon_from_pose(np.asarray(sole, dtype=float).tolist(), np.asarray(pose, dtype=float).tolist())


def support_hull(poses: Sequence[np.ndarray], soles: Sequence[np.ndarray]) -> np.ndarray:
    """Counter-clockwise convex hull of the soles at ``poses``."""
    return support_polygon([place_sole(p, s) for p, s in zip(poses, soles, strict=True)])


def signed_distance(points: np.ndarray, polygon: np.ndarray) -> np.ndarray:
    """Signed distance [m] of ``(N, 2)`` points to a convex polygon, > 0 inside (always an array)."""
    return np.atleast_1d(_signed_distance(np.atleast_2d(points), polygon))


def clamp_into(point: np.ndarray, polygon: np.ndarray, margin: float) -> np.ndarray:
    """The point itself if at least ``margin`` inside the convex polygon, else the closest such point.

    The shrunk polygon is the intersection of the half-planes ``n_i · x ≥ n_i · a_i + margin``
    (each edge moved inward). The closest point of a convex polygon lies on one edge or at a
    vertex, i.e. has one or two active constraints, so every such candidate is tried; if the
    polygon is thinner than ``2 margin`` its centroid is returned.
    """
    p = np.asarray(point, dtype=float)
    a = np.asarray(polygon, dtype=float)
    e = np.roll(a, -1, axis=0) - a
    n = np.column_stack([-e[:, 1], e[:, 0]]) / np.linalg.norm(e, axis=1)[:, None]
    off = np.einsum("kj,kj->k", a, n) + margin  # half-planes n·x ≥ off
    if np.all(n @ p >= off - 1e-12):
        return p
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
