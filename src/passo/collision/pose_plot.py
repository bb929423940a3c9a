"""The picture of a pose check: top and side views, robot green when free, red in collision.

The thesis showed the robot in Rviz, green or red (§5.9). Here matplotlib draws, around the
robot, the occupied voxels (top view: the columns above the floor, shaded by height; side view:
the voxels in a band across the robot, seen along its lateral axis) and each collision
geometry of the robot as the convex hull of its projected corners; the colliding links are
drawn in a darker red with their names listed in the title.
"""

from __future__ import annotations

import os
from typing import Any

import numpy as np
import pinocchio as pin
from scipy.spatial import ConvexHull, QhullError

from passo._io import atomic_path
from passo.collision.pose import PoseCheck
from passo.collision.world_geometry import WorldGeometry

GREEN, RED, DARK_RED = "#2ca02c", "#e05050", "#8b0000"


def _hull2d(pts: np.ndarray) -> np.ndarray:
    try:
        return pts[ConvexHull(pts).vertices]
    except (QhullError, ValueError):
        return pts


def _robot_polygons(robot: Any, q: np.ndarray) -> list[tuple[str, np.ndarray]]:
    """``(link, (K, 3) world points)`` per collision geometry at ``q``."""
    from passo.robot.geometry import object_points

    data = robot.model.createData()
    pin.forwardKinematics(robot.model, data, q)
    out = []
    for obj in robot.collision_model.geometryObjects:
        M = data.oMi[obj.parentJoint]
        pts = object_points(obj) @ M.rotation.T + M.translation
        out.append((robot.model.frames[obj.parentFrame].name, pts))
    return out


def render_pose_check(robot: Any, world: Any, result: PoseCheck, path: str | os.PathLike[str],
                      *, window: float | None = None) -> None:
    """Write a PNG of ``result`` (top view left, side view right) atomically to ``path``."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import Polygon, Rectangle

    wg = WorldGeometry.from_world(world)
    x, y, yaw = result.pose
    height = float(getattr(getattr(robot, "humanoid", None), "height", 0.5) or 0.5)
    half = window if window is not None else max(0.6, 1.5 * height)
    polys = _robot_polygons(robot, result.q)
    bad = set(result.links)
    base = GREEN if result.free else RED
    r = wg.resolution
    z0 = result.floor_z
    near = wg.within(np.array([x - half, y - half, z0 - r]), np.array([x + half, y + half, z0 + 2 * half]))
    c = near.centers
    above = c[c[:, 2] >= z0] if len(c) else c

    fig, (ax_top, ax_side) = plt.subplots(1, 2, figsize=(12, 6))
    # top view: columns above the floor, shaded by their highest voxel
    if len(above):
        cols, inv = np.unique(np.floor(above[:, :2] / r).astype(np.int64), axis=0, return_inverse=True)
        top = np.full(len(cols), -np.inf)
        np.maximum.at(top, inv.ravel(), above[:, 2] + r / 2)
        shade = plt.cm.Greys(0.35 + 0.6 * np.clip((top - z0) / (2 * half), 0, 1))
        for (i, j), col in zip(cols, shade, strict=True):
            ax_top.add_patch(Rectangle((i * r, j * r), r, r, color=col, lw=0))
    for link, pts in sorted(polys, key=lambda lp: lp[1][:, 2].max()):
        colour = DARK_RED if link in bad else base
        ax_top.add_patch(Polygon(_hull2d(pts[:, :2]), closed=True, fc=colour, ec="k", lw=0.4, alpha=0.85))
    for s in result.soles.values():
        ax_top.add_patch(Polygon(s[:, :2], closed=True, fill=False, ec="#1f3fbf", lw=1.0))
    ax_top.arrow(x, y, 0.15 * half * np.cos(yaw), 0.15 * half * np.sin(yaw), width=0.004 * half,
                 color="#1f3fbf", length_includes_head=True)
    ax_top.set_xlim(x - half, x + half)
    ax_top.set_ylim(y - half, y + half)
    ax_top.set_xlabel("x [m]")
    ax_top.set_ylabel("y [m]")
    ax_top.set_title("top view")

    # side view along the robot's lateral axis: coordinates (forward s, z)
    fwd = np.array([np.cos(yaw), np.sin(yaw)])
    lat = np.array([-np.sin(yaw), np.cos(yaw)])
    if len(c):
        rel = c[:, :2] - [x, y]
        band = np.abs(rel @ lat) <= 0.5 * half
        sv = rel[band] @ fwd
        zv = c[band, 2]
        for s_, z_ in zip(sv, zv, strict=True):
            ax_side.add_patch(Rectangle((s_ - r / 2, z_ - r / 2), r, r, color="0.6", lw=0))
    for link, pts in sorted(polys, key=lambda lp: float(((lp[1][:, :2] - [x, y]) @ lat).mean())):
        sp = np.column_stack([(pts[:, :2] - [x, y]) @ fwd, pts[:, 2]])
        colour = DARK_RED if link in bad else base
        ax_side.add_patch(Polygon(_hull2d(sp), closed=True, fc=colour, ec="k", lw=0.4, alpha=0.85))
    ax_side.axhline(z0, color="#1f3fbf", lw=0.8, ls="--")
    ax_side.set_xlim(-half, half)
    ax_side.set_ylim(z0 - 0.1 * half, z0 + 1.9 * half)
    ax_side.set_xlabel("forward [m]")
    ax_side.set_ylabel("z [m]")
    ax_side.set_title("side view (robot's forward to the right)")
    for ax in (ax_top, ax_side):
        ax.set_aspect("equal")
        ax.grid(True, lw=0.3)
    status = "FREE" if result.free else "IN COLLISION: " + ", ".join(result.links)
    fig.suptitle(f"{getattr(robot, 'name', 'robot')} at x={x:.3f} y={y:.3f} yaw={yaw:.3f} on "
                 f"{wg.name} — {status}", color=GREEN if result.free else DARK_RED, fontsize=11)
    fig.tight_layout()
    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=110, format="png")
    plt.close(fig)
