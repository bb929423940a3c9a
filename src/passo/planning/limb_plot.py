"""The picture of a limb motion: joint positions over time, and the path in joint space."""

from __future__ import annotations

import os
from typing import Any

from passo._io import atomic_path


def plot_limb_plan(plan: Any, path: str | os.PathLike[str]) -> None:
    """Write a PNG: left, the timed joint trajectory of the group with its limits; right, the
    path's vertices in the plane of its first two joints (planned raw path and final path)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    st = plan.setup
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(11, 4.2))
    if plan.trajectory is not None:
        tr = plan.trajectory
        for j, name in enumerate(st.joint_names):
            (line,) = ax.plot(tr.time, tr.column(name), label=name)
            if not st.space.continuous[j]:
                ax.axhline(st.space.low[j], color=line.get_color(), ls=":", lw=0.8)
                ax.axhline(st.space.high[j], color=line.get_color(), ls=":", lw=0.8)
        ax.set_xlabel("time [s]")
        ax.set_ylabel("joint position [rad]")
        ax.legend(fontsize=7)
    ax.set_title(f"{st.group}: {plan.status.value} ({plan.result.planner})")
    raw = plan.result.path
    if raw is not None and raw.shape[1] >= 2:
        bx.plot(raw[:, 0], raw[:, 1], ".-", color="0.7", lw=0.8, label="planned")
    if plan.path is not None and plan.path.shape[1] >= 2:
        bx.plot(plan.path[:, 0], plan.path[:, 1], "o-", color="C3", label="simplified")
        bx.plot(*plan.path[0, :2], "gs", label="start")
        bx.plot(*plan.path[-1, :2], "k*", ms=12, label="goal")
    if len(st.joint_names) >= 2:
        bx.set_xlabel(f"{st.joint_names[0]} [rad]")
        bx.set_ylabel(f"{st.joint_names[1]} [rad]")
        bx.set_xlim(st.space.low[0], st.space.high[0])
        bx.set_ylim(st.space.low[1], st.space.high[1])
    bx.set_title("path in joint space (first two joints)")
    bx.legend(fontsize=7)
    fig.tight_layout()
    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=110, format="png")
    plt.close(fig)
