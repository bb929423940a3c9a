"""Plots of a simulated run: does the base stay up, and does the pressure follow the plan."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

from passo._io import atomic_path
from passo.simulation.params import SimulationParams
from passo.simulation.run import SimResult


def _plt():
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    return plt


def _save(fig, path: Path) -> Path:
    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=110, format="png")
    _plt().close(fig)
    return path


def plot_base(result: SimResult, params: SimulationParams, path: str | os.PathLike[str]) -> Path:
    """Base height against the plan, tilt against the fall threshold, foot loads; over sim time."""
    plt = _plt()
    s = result.samples
    t = s["t_sim"]
    fig, axes = plt.subplots(3, 1, figsize=(7.5, 6.5), sharex=True)
    axes[0].plot(t, s["base_ref"][:, 2], "--", color="0.4", label="planned")
    axes[0].plot(t, s["base"][:, 2], color="C0", label="simulated")
    axes[0].set_ylabel("base height [m]")
    axes[0].legend(loc="best", fontsize=8)
    axes[1].plot(t, np.degrees(s["tilt"]), color="C1",
                 label=f"tilt vs plan (a fall past {np.degrees(params.fall_tilt_rad):.0f} deg)")
    if result.fell:
        axes[1].axhline(np.degrees(params.fall_tilt_rad), color="C3", ls=":", label="fall threshold")
    else:
        axes[1].set_ylim(0.0, max(2.0, 1.5 * float(np.degrees(s["tilt"]).max())))
    axes[1].set_ylabel("tilt [deg]")
    axes[1].legend(loc="best", fontsize=8)
    axes[2].plot(t, s["foot_fz"][:, 0], color="C2", label="left")
    axes[2].plot(t, s["foot_fz"][:, 1], color="C4", label="right")
    axes[2].set_ylabel("foot load [N]")
    axes[2].set_xlabel("simulated time [s]")
    axes[2].legend(loc="best", fontsize=8)
    verdict = f"FELL at t = {result.fall_time_s:.2f} s" if result.fell else "stayed up"
    fig.suptitle(f"MuJoCo run: {verdict}; stabilizer {result.stabilizer}; "
                 f"goal error {result.goal_error_m * 100:.1f} cm", fontsize=10)
    fig.tight_layout()
    return _save(fig, Path(path))


def plot_cop_zmp(result: SimResult, path: str | os.PathLike[str]) -> Path:
    """Measured centre of pressure against the planned ZMP: x(t), y(t) and the top view."""
    plt = _plt()
    s = result.samples
    t = s["t_sim"]
    fig = plt.figure(figsize=(10, 5.5))
    ax_x = fig.add_subplot(2, 2, 1)
    ax_y = fig.add_subplot(2, 2, 3, sharex=ax_x)
    ax_xy = fig.add_subplot(1, 2, 2)
    for ax, k, name in ((ax_x, 0, "x"), (ax_y, 1, "y")):
        ax.plot(t, s["zmp_ref"][:, k], "--", color="0.3", label="planned ZMP")
        ax.plot(t, s["cop"][:, k], color="C0", lw=0.9, label="simulated CoP")
        ax.set_ylabel(f"{name} [m]")
    ax_y.set_xlabel("simulated time [s]")
    ax_x.legend(loc="best", fontsize=8)
    ax_xy.plot(s["zmp_ref"][:, 0], s["zmp_ref"][:, 1], "--", color="0.3", label="planned ZMP")
    ax_xy.plot(s["cop"][:, 0], s["cop"][:, 1], color="C0", lw=0.8, label="simulated CoP")
    ax_xy.plot(s["sole"][:, 0, 0], s["sole"][:, 0, 1], color="C2", lw=0.8, label="left sole")
    ax_xy.plot(s["sole"][:, 1, 0], s["sole"][:, 1, 1], color="C4", lw=0.8, label="right sole")
    ax_xy.plot(s["com"][:, 0], s["com"][:, 1], color="C1", lw=0.8, label="CoM")
    ax_xy.set_aspect("equal", adjustable="datalim")
    ax_xy.set_xlabel("x [m]")
    ax_xy.set_ylabel("y [m]")
    ax_xy.legend(loc="best", fontsize=7)
    fig.suptitle(f"centre of pressure vs planned ZMP: RMS {result.cop_zmp_rms_m * 100:.2f} cm, "
                 f"max {result.cop_zmp_max_m * 100:.2f} cm", fontsize=10)
    fig.tight_layout()
    return _save(fig, Path(path))
