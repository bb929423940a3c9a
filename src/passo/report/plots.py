"""The walk's pictures: footsteps on the map, CoM and ZMP in the plane and over time, joints, stages.

Every function writes one PNG atomically (:func:`passo._io.atomic_path`) with matplotlib's
Agg backend, so it runs on a machine without a display.
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from passo._io import atomic_path
from passo.walking.centroidal_plan import CentroidalPlan
from passo.walking.polygons import place_sole, support_hull

SIDE_COLOURS = {"left": "#1f77b4", "right": "#d62728"}


def _plt() -> Any:
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    return plt


def _save(fig: Any, path: str | os.PathLike[str]) -> None:
    with atomic_path(path) as tmp:
        fig.savefig(tmp, format="png")
    _plt().close(fig)


MAX_POINTS = 2500
"""Lines are decimated to at most this many points (a 200 Hz walk of a minute has 12 000)."""


def _every(n: int) -> slice:
    return slice(None, None, max(1, -(-n // MAX_POINTS)))


def _shade_phases(ax: Any, plan: CentroidalPlan) -> None:
    """Single-support phases shaded by the support side (one artist per side)."""
    from passo.walking.timeline import LEFT, RIGHT

    t = plan.time
    for side, bit in (("left", LEFT), ("right", RIGHT)):
        only = plan.support == bit
        ax.fill_between(t, 0, 1, where=only, transform=ax.get_xaxis_transform(), color=SIDE_COLOURS[side],
                        alpha=0.08, lw=0, step="post")


def plot_com_zmp_plane(plan: CentroidalPlan, path: str | os.PathLike[str], *, zmp_multibody: np.ndarray | None = None,
                       title: str = "") -> None:
    """CoM and ZMP in the floor plane over the soles and the double-support polygons."""
    plt = _plt()
    from matplotlib.patches import Polygon

    span = np.ptp(np.vstack([plan.com[:, :2], plan.zmp]), axis=0)
    fig, ax = plt.subplots(figsize=(9, max(3.5, min(9.0, 9 * (span[1] + 0.1) / (span[0] + 0.1)))), dpi=110)
    for side, pose in zip(plan.sides, plan.footsteps, strict=True):
        ax.add_patch(Polygon(place_sole(pose, plan.soles[side]), closed=True, fill=False,
                             edgecolor=SIDE_COLOURS[side], lw=1.0))
    for ph in plan.phase_list:
        if ph.kind in ("start", "double", "stop"):
            hull = support_hull([ph.poses["left"], ph.poses["right"]], [plan.soles["left"], plan.soles["right"]])
            ax.add_patch(Polygon(hull, closed=True, fill=True, facecolor="0.5", alpha=0.06, edgecolor="none"))
    e = slice(None, None, max(1, len(plan.time) // (4 * MAX_POINTS) + 1))
    ax.plot(plan.com[e, 0], plan.com[e, 1], "-", color="k", lw=1.4, label="CoM (plan)")
    ax.plot(plan.zmp[e, 0], plan.zmp[e, 1], "-", color="#2ca02c", lw=1.0, label="ZMP (plan)")
    if zmp_multibody is not None:
        ax.plot(zmp_multibody[e, 0], zmp_multibody[e, 1], ":", color="#9467bd", lw=1.0, label="ZMP (multibody)")
    ax.plot([], [], "s", mfc="none", color=SIDE_COLOURS["left"], label="left sole")
    ax.plot([], [], "s", mfc="none", color=SIDE_COLOURS["right"], label="right sole")
    ax.set_aspect("equal")
    ax.autoscale_view()
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.12), fontsize=8, ncol=5, frameon=False)
    ax.set_title(title or f"CoM and ZMP over the support polygons ({plan.generator})", fontsize=10)
    fig.tight_layout()
    _save(fig, path)


def plot_com_zmp_time(plan: CentroidalPlan, path: str | os.PathLike[str], *, zmp_multibody: np.ndarray | None = None,
                      margin: np.ndarray | None = None, required: float | None = None) -> None:
    """x(t), y(t) of the CoM and the ZMPs, and the ZMP's margin in the support polygon."""
    plt = _plt()
    rows = 3 if margin is not None else 2
    fig, axes = plt.subplots(rows, 1, figsize=(10, 2.6 * rows), dpi=110, sharex=True)
    e = _every(len(plan.time))
    t = plan.time[e]
    for k, (ax, lab) in enumerate(zip(axes[:2], ("x", "y"), strict=True)):
        _shade_phases(ax, plan)
        ax.plot(t, plan.com[e, k], "k-", lw=1.3, label="CoM")
        ax.plot(t, plan.zmp[e, k], "-", color="#2ca02c", lw=1.0, label="ZMP (plan)")
        ax.plot(t, plan.zmp_ref[e, k], "--", color="#2ca02c", lw=0.6, alpha=0.6, label="ZMP reference")
        if zmp_multibody is not None:
            ax.plot(t, zmp_multibody[e, k], ":", color="#9467bd", lw=1.0, label="ZMP (multibody)")
        ax.set_ylabel(f"{lab} [m]")
    axes[0].legend(loc="upper left", fontsize=8, ncol=4)
    if margin is not None:
        ax = axes[2]
        _shade_phases(ax, plan)
        # the minimum over each decimation window, so no dip is hidden
        step = e.step or 1
        n = len(margin) // step * step
        mb = margin[:n].reshape(-1, step).min(axis=1) if step > 1 else margin
        pm_all = plan.zmp_margins()
        pm = pm_all[:n].reshape(-1, step).min(axis=1) if step > 1 else pm_all
        tt = plan.time[:n:step]
        ax.plot(tt, mb * 1000.0, "-", color="#9467bd", lw=1.0, label="multibody ZMP margin")
        ax.plot(tt, pm * 1000.0, "-", color="#2ca02c", lw=0.8, alpha=0.7, label="plan ZMP margin")
        if required is not None:
            ax.axhline(required * 1000.0, color="r", ls="--", lw=0.8, label=f"required {required * 1000:.0f} mm")
        ax.axhline(0.0, color="k", lw=0.5)
        ax.set_ylabel("margin [mm]")
        ax.legend(loc="upper left", fontsize=8, ncol=3)
    axes[-1].set_xlabel("time [s] (shaded: single support, blue left / red right)")
    fig.suptitle(f"CoM and ZMP over time ({plan.generator})", fontsize=10)
    fig.subplots_adjust(left=0.08, right=0.98, bottom=0.07, top=0.94, hspace=0.12)
    _save(fig, path)


def plot_joints(time: np.ndarray, names: list[str], positions: np.ndarray, path: str | os.PathLike[str], *,
                lower: Mapping[str, float] | None = None, upper: Mapping[str, float] | None = None,
                title: str = "Leg joint angles") -> None:
    """Joint angles over time, one panel per joint, limits dashed."""
    plt = _plt()
    n = len(names)
    cols = 2 if n > 1 else 1
    rows = int(np.ceil(n / cols))
    fig, axes = plt.subplots(rows, cols, figsize=(10, 1.6 * rows + 0.6), dpi=100, sharex=True, squeeze=False)
    for k, name in enumerate(names):
        ax = axes[k % rows, k // rows]
        e = _every(len(time))
        ax.plot(time[e], positions[e, k], lw=1.0)
        for lim in (lower, upper):
            if lim is not None and name in lim and np.isfinite(lim[name]):
                v = lim[name]
                lo, hi = positions[:, k].min(), positions[:, k].max()
                if lo - 0.3 <= v <= hi + 0.3:
                    ax.axhline(v, color="r", ls="--", lw=0.7)
        ax.set_title(name, fontsize=8)
        ax.tick_params(labelsize=7)
    for k in range(n, rows * cols):
        axes[k % rows, k // rows].axis("off")
    for c in range(cols):
        axes[-1, c].set_xlabel("time [s]", fontsize=8)
    fig.suptitle(title + " [rad] (dashed: joint limits)", fontsize=10)
    # fixed margins: tight_layout on a dozen panels costs seconds
    fig.subplots_adjust(left=0.07, right=0.98, bottom=0.5 / fig.get_figheight(), top=1 - 0.45 / fig.get_figheight(),
                        hspace=0.55, wspace=0.18)
    _save(fig, path)


def plot_stages(timings: Mapping[str, float], path: str | os.PathLike[str]) -> None:
    """Time per pipeline stage (horizontal bars)."""
    plt = _plt()
    names = list(timings)
    values = [timings[k] for k in names]
    fig, ax = plt.subplots(figsize=(8, 0.4 * len(names) + 1.2), dpi=110)
    ax.barh(range(len(names)), values, color="#1f77b4")
    ax.set_yticks(range(len(names)), names, fontsize=8)
    ax.invert_yaxis()
    for i, v in enumerate(values):
        ax.text(v, i, f" {v:.3f} s", va="center", fontsize=8)
    ax.set_xlabel("time [s]")
    ax.set_title(f"Time per stage (total {sum(values):.2f} s)", fontsize=10)
    ax.set_xlim(0, max([*values, 1e-3]) * 1.25)
    fig.tight_layout()
    _save(fig, path)


def write_pictures(outcome: Any, directory: str | os.PathLike[str]) -> dict[str, str]:
    """All of a walk's PNGs in ``directory``; returns ``{file name: caption}``."""
    d = Path(directory)
    plan, body, robot = outcome.plan, outcome.body, outcome.robot
    out: dict[str, str] = {}
    if outcome.floor_map is not None and hasattr(outcome.footsteps, "footsteps"):
        from passo.footsteps.plot import plot_footstep_plan

        start = outcome.summary.get("start")
        goal = outcome.summary.get("goal")
        plot_footstep_plan(outcome.footsteps, outcome.floor_map, d / "footsteps.png",
                           start=tuple(start) if start else None, goal=tuple(goal) if goal else None)
        out["footsteps.png"] = "Footsteps on the floor map (left blue, right red; start green, goal orange)"
    zmp_mb = outcome.zmp.zmp if outcome.zmp is not None else None
    plot_com_zmp_plane(plan, d / "com_zmp_plane.png", zmp_multibody=zmp_mb)
    out["com_zmp_plane.png"] = "CoM and ZMP in the plane over the soles (double-support polygons shaded)"
    plot_com_zmp_time(plan, d / "com_zmp_time.png", zmp_multibody=zmp_mb,
                      margin=outcome.zmp.margin if outcome.zmp is not None else None,
                      required=outcome.zmp.required if outcome.zmp is not None else None)
    out["com_zmp_time.png"] = "CoM and ZMP over time, and the ZMP's margin inside the support polygon"
    legs = [j for leg in robot.humanoid.legs.values() for j in leg.joints]
    traj = body.trajectory
    idx = [traj.joint_names.index(j) for j in legs]
    lo = dict(zip(robot.joint_names, np.asarray(robot.lower, dtype=float), strict=True))
    hi = dict(zip(robot.joint_names, np.asarray(robot.upper, dtype=float), strict=True))
    plot_joints(traj.time, legs, traj.positions[:, idx], d / "joints.png", lower=lo, upper=hi)
    out["joints.png"] = "Leg joint angles (the arms and head hold their standing pose)"
    if outcome.timings:
        plot_stages(outcome.timings, d / "stages.png")
        out["stages.png"] = "Time per stage"
    return out
