"""A picture of a footstep plan on its floor map (matplotlib, PNG)."""

from __future__ import annotations

import math
import os
from typing import Any

import numpy as np

from passo._io import atomic_path
from passo.footsteps.footstep_plan import FootstepPlan

SIDE_COLOURS = {"left": "#1f77b4", "right": "#d62728"}


def plot_footstep_plan(plan: FootstepPlan, floor_map: Any, path: str | os.PathLike[str], *,
                       start: tuple[float, float, float] | None = None,
                       goal: tuple[float, float, float] | None = None, title: str | None = None,
                       margin: float = 0.5) -> None:
    """Draw the map (obstacles dark, unknown grey; on a map with heights, free cells shaded by
    height and each sole labelled with its z), every sole (left blue, right red), the start
    (green) and goal (orange) stances, and write the PNG to ``path`` atomically.

    The view is cropped to the plan (and start/goal) plus ``margin`` [m].
    """
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt
    from matplotlib.patches import Polygon

    occ = np.asarray(floor_map.occupancy)
    img = np.ones((*occ.shape, 3))
    hgt = np.asarray(floor_map.height, dtype=float)
    fin = np.isfinite(hgt)
    relief = fin.any() and float(np.ptp(hgt[fin])) > 1e-9
    if relief:  # standing heights (stairs, platforms): lighter is higher
        lo_h, hi_h = float(hgt[fin].min()), float(hgt[fin].max())
        shade = 0.55 + 0.45 * np.clip((np.where(fin, hgt, lo_h) - lo_h) / (hi_h - lo_h), 0, 1)
        img = np.stack([shade * 0.85, shade * 0.95, shade], -1)
    img[occ == 1] = (0.15, 0.15, 0.15)
    img[occ == -1] = (0.75, 0.75, 0.75)
    (x0, y0), (x1, y1) = floor_map.bounds
    fig, ax = plt.subplots(figsize=(8, 8 * max(0.3, min(3.0, (y1 - y0) / max(x1 - x0, 1e-9)))), dpi=120)
    ax.imshow(img, origin="lower", extent=(x0, x1, y0, y1), interpolation="nearest")
    pts = [(f.x, f.y) for f in plan.footsteps]
    for pose in (start, goal):
        if pose is not None:
            pts.append(pose[:2])
    sole = {s: np.asarray(v["sole"], dtype=float) for s, v in plan.feet.items()}
    for k, f in enumerate(plan.footsteps):
        c, s = math.cos(f.yaw), math.sin(f.yaw)
        poly = sole[f.side] @ np.array([[c, s], [-s, c]]) + [f.x, f.y]
        first_or_last = k < 2 or k >= len(plan.footsteps) - 2
        ax.add_patch(Polygon(poly, closed=True, fill=True, alpha=0.35 if not first_or_last else 0.6,
                             facecolor=SIDE_COLOURS[f.side], edgecolor=SIDE_COLOURS[f.side], lw=0.8))
    if len(plan.footsteps) > 2:
        xy = np.array([(f.x, f.y) for f in plan.footsteps])
        ax.plot(xy[:, 0], xy[:, 1], "-", color="0.4", lw=0.5)
    for pose, colour, label in ((start, "#2ca02c", "start"), (goal, "#ff7f0e", "goal")):
        if pose is not None:
            ax.plot(pose[0], pose[1], "o", color=colour, ms=7, label=label)
            L = 0.15
            ax.arrow(pose[0], pose[1], L * math.cos(pose[2]), L * math.sin(pose[2]), color=colour,
                     width=0.01, length_includes_head=True)
    if relief:
        for f in plan.footsteps:
            ax.annotate(f"{f.z:.2f}", (f.x, f.y), fontsize=6, ha="center", va="center")
        ax.plot([], [], "s", color=(0.47, 0.52, 0.55), label=f"height {lo_h:.2f}–{hi_h:.2f} m (lighter: higher)")
    ax.plot([], [], "s", color=SIDE_COLOURS["left"], label="left foot")
    ax.plot([], [], "s", color=SIDE_COLOURS["right"], label="right foot")
    if pts:
        p = np.array(pts)
        ax.set_xlim(max(x0, p[:, 0].min() - margin), min(x1, p[:, 0].max() + margin))
        ax.set_ylim(max(y0, p[:, 1].min() - margin), min(y1, p[:, 1].max() + margin))
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.legend(loc="upper right", fontsize=8)
    info = f"{plan.status}: {plan.steps} steps" if plan.found else plan.status
    if plan.found:
        info += f", cost {plan.cost:.2f}, ε {plan.epsilon:g}, {plan.planning_time_s:.2f} s"
    ax.set_title(title + " — " + info if title else info, fontsize=10)
    fig.tight_layout()
    with atomic_path(path) as tmp:
        fig.savefig(tmp, format="png")
    plt.close(fig)
