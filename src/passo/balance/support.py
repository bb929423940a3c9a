"""Support polygon of the soles in contact and the signed distance of points to its border.

The support polygon is the convex hull of the sole polygons of every foot in contact (any
number of feet; Kajita §3.1). scipy's Qhull builds the hull; a degenerate hull (all corners on
one line or one point) is kept as a segment or point, with nothing strictly inside.

Signed distance for a convex polygon with counter-clockwise vertices ``v_i`` and outward unit
edge normals ``n_i``: a point ``p`` is inside when every ``n_i·(p − v_i) ≤ 0``, and then its
distance to the border is ``−max_i n_i·(p − v_i)`` (> 0); outside it is minus the Euclidean
distance to the nearest edge segment. Vectorized over points and edges.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from typing import Any

import numpy as np
import pinocchio as pin
from scipy.spatial import ConvexHull, QhullError

from passo.errors import InvalidArgument
from passo.kinematics._model import data_of, frame_id, model_of


def _points(soles: Any) -> np.ndarray:
    if isinstance(soles, Mapping):
        soles = list(soles.values())
    if isinstance(soles, np.ndarray) and soles.ndim == 2:
        soles = [soles]
    pts = [np.asarray(s, dtype=float).reshape(-1, 2) for s in soles]
    if not pts or sum(len(p) for p in pts) == 0:
        raise InvalidArgument("support_polygon needs at least one sole polygon in contact")
    allp = np.concatenate(pts)
    if not np.all(np.isfinite(allp)):
        raise InvalidArgument("sole polygons contain NaN or infinite values")
    return allp


def support_polygon(soles: Any) -> np.ndarray:
    """Convex hull ``(M, 2)`` (counter-clockwise) of the world sole polygons in contact.

    Args:
        soles: one ``(k, 2)`` polygon, a sequence of them, or a mapping ``side → polygon``
            (world xy of each sole's corners, e.g. from :func:`sole_polygons_world`).

    Raises:
        InvalidArgument: no soles, or non-finite corners.
    """
    pts = _points(soles)
    uniq = np.unique(np.round(pts, 12), axis=0)
    if len(uniq) >= 3:
        try:
            hull = ConvexHull(uniq)
            return uniq[hull.vertices]  # Qhull gives 2D hull vertices counter-clockwise
        except QhullError:
            pass
    if len(uniq) == 1:
        return uniq
    # collinear: the two extreme points of the segment
    d = uniq - uniq[0]
    axis = d[np.argmax(np.linalg.norm(d, axis=1))]
    t = d @ axis
    return uniq[[np.argmin(t), np.argmax(t)]]


def signed_distance(points: Any, polygon: Any) -> np.ndarray | float:
    """Signed distance [m] of point(s) to a convex polygon's border: > 0 inside, < 0 outside.

    Args:
        points: ``(2,)`` or ``(N, 2)``.
        polygon: ``(M, 2)`` convex polygon (as :func:`support_polygon`; either orientation).

    Returns:
        a float for one point, ``(N,)`` otherwise.
    """
    P = np.asarray(points, dtype=float)
    single = P.ndim == 1
    P = P.reshape(-1, 2)
    V = np.asarray(polygon, dtype=float).reshape(-1, 2)
    if len(V) == 0:
        raise InvalidArgument("signed_distance needs a polygon with at least one vertex")
    if len(V) == 1:
        out = -np.linalg.norm(P - V[0], axis=1)
        return float(out[0]) if single else out
    if len(V) >= 3 and float(V[:, 0] @ np.roll(V[:, 1], -1) - V[:, 1] @ np.roll(V[:, 0], -1)) < 0:
        V = V[::-1]  # clockwise given: the outward normals need counter-clockwise order
    E = np.roll(V, -1, axis=0) - V  # edges v_i → v_{i+1}
    L2 = np.einsum("ij,ij->i", E, E)
    D = P[:, None, :] - V[None, :, :]  # (N, M, 2)
    t = np.clip(np.einsum("nmk,mk->nm", D, E) / np.where(L2 > 0, L2, 1.0), 0.0, 1.0)
    closest = D - t[..., None] * E[None]
    dist = np.sqrt(np.einsum("nmk,nmk->nm", closest, closest)).min(axis=1)
    if len(V) >= 3:
        normals = np.stack([E[:, 1], -E[:, 0]], axis=1) / np.sqrt(L2)[:, None]
        side = np.einsum("nmk,mk->nm", D, normals).max(axis=1)
        out = np.where(side <= 0.0, -side, -dist)
    else:
        out = -dist
    return float(out[0]) if single else out


def sole_polygons_world(
    robot: Any,
    q: Any,
    sides: Iterable[str] | None = None,
    *,
    data: pin.Data | None = None,
) -> dict[str, np.ndarray]:
    """World xy ``(k, 2)`` of each sole's corners at ``q`` (sole frame ``T_foot_sole``).

    Args:
        robot: a passo ``Robot`` (its ``humanoid.legs`` give foot frame, ``T_foot_sole`` and
            ``sole`` corners around the sole centre).
        sides: the feet in contact (default: every leg).
    """
    model = model_of(robot)
    legs = robot.humanoid.legs
    d = data_of(model, data)
    pin.forwardKinematics(model, d, np.asarray(q, dtype=float))
    out: dict[str, np.ndarray] = {}
    for side in legs if sides is None else sides:
        if side not in legs:
            raise InvalidArgument(f"unknown leg {side!r}; the robot has {sorted(legs)}")
        leg = legs[side]
        T = pin.updateFramePlacement(model, d, frame_id(model, leg.foot_frame)) * leg.T_foot_sole
        corners = np.asarray(leg.sole, dtype=float)
        local = np.column_stack([corners, np.zeros(len(corners))])
        out[side] = (local @ T.rotation.T + T.translation)[:, :2]
    return out


def sole_polygon_from_pose(sole: Sequence[Sequence[float]], pose: Sequence[float]) -> np.ndarray:
    """World corners of a sole polygon (around the sole centre) at a floor pose ``(x, y, yaw)``
    or a footstep ``(x, y, z, yaw)``."""
    p = np.asarray(pose, dtype=float).reshape(-1)
    if p.shape[0] not in (3, 4):
        raise InvalidArgument(
            f"pose must be (x, y, yaw) or (x, y, z, yaw), got {p.shape[0]} values"
        )
    x, y, yaw = p[0], p[1], p[-1]
    c, s = np.cos(yaw), np.sin(yaw)
    S = np.asarray(sole, dtype=float).reshape(-1, 2)
    return S @ np.array([[c, s], [-s, c]]) + np.array([x, y])
