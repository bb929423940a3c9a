"""The picture of a kinodynamic plan: positions, velocities and controls over time, replayed."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from passo.planning.control.problem import ControlProblem
from passo.planning.control.replay import Replay


def plot_control_plan(problem: ControlProblem, rep: Replay, controls: np.ndarray,
                      durations: np.ndarray, path: str | Path, title: str = "") -> None:
    """Three panels against time [s]: positions with the goal band, velocities with their
    limits, and the piecewise-constant controls with their bounds."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    sp, cs = problem.space, problem.control_space
    h = problem.dt / (len(rep.fine) / max(1, len(rep.steps)))
    t = h * np.arange(1, len(rep.fine) + 1)
    x = np.concatenate([problem.start[None], rep.fine])
    t = np.concatenate([[0.0], t])
    fig, ax = plt.subplots(3, 1, figsize=(8, 7.5), sharex=True)
    for i, n in enumerate(sp.position_names):
        line, = ax[0].plot(t, x[:, i], label=n)
        g = problem.goal.position[i]
        ax[0].axhspan(g - problem.goal.position_tolerance, g + problem.goal.position_tolerance,
                      color=line.get_color(), alpha=0.12)
    ax[0].set_ylabel("position")
    ax[0].legend(loc="best", fontsize=8)
    for i, n in enumerate(sp.velocity_names):
        line, = ax[1].plot(t, x[:, sp.nq + i], label=n)
        for s in (-1, 1):
            ax[1].axhline(s * sp.velocity_limit[i], color=line.get_color(), ls=":", lw=0.8)
    ax[1].set_ylabel("velocity")
    ax[1].legend(loc="best", fontsize=8)
    edges = np.concatenate([[0.0], np.cumsum(durations) * problem.dt])
    for i, n in enumerate(cs.names):
        line, = ax[2].step(edges, np.concatenate([controls[:, i], controls[-1:, i]]), where="post",
                           label=n)
        for s in (cs.low[i], cs.high[i]):
            ax[2].axhline(s, color=line.get_color(), ls=":", lw=0.8)
    ax[2].set_ylabel(cs.kind)
    ax[2].set_xlabel("time [s]")
    ax[2].legend(loc="best", fontsize=8)
    fig.suptitle(title or problem.name)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)
