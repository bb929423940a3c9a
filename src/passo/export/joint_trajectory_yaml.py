"""A ``trajectory_msgs/JointTrajectory`` in the YAML ``ros2 topic pub`` takes.

``ros2 topic pub --once /joint_trajectory trajectory_msgs/msg/JointTrajectory "$(cat OUT.yaml)"``
publishes it (``OUT.yaml`` is the message's fields as YAML: ``header``, ``joint_names``,
``points`` with ``positions``, ``velocities``, ``time_from_start: {sec, nanosec}``). Numbers are
written with ``repr``, so they read back exactly.
"""

from __future__ import annotations

import os
from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

from passo._io import write_text
from passo.export.ros2_messages import WORLD_FRAME, nanoseconds


def _flow(values: NDArray[np.float64]) -> str:
    return "[" + ", ".join(repr(float(v)) for v in values) + "]"


def _name(text: str) -> str:
    return "'" + text.replace("'", "''") + "'"


def joint_trajectory_yaml(names: Sequence[str], times: NDArray[np.float64], q: NDArray[np.float64],
                          qd: NDArray[np.float64] | None = None, frame: str = WORLD_FRAME) -> str:
    """The YAML text of a JointTrajectory: one point per row of ``q`` at ``times`` [s]."""
    lines = ["header:", "  stamp: {sec: 0, nanosec: 0}", f"  frame_id: {_name(frame)}",
             "joint_names: [" + ", ".join(_name(n) for n in names) + "]", "points:"]
    for i, t in enumerate(times):
        sec, nsec = divmod(nanoseconds(float(t)), 1_000_000_000)
        lines.append(f"- positions: {_flow(q[i])}")
        lines.append(f"  velocities: {_flow(qd[i]) if qd is not None else '[]'}")
        lines.append("  accelerations: []")
        lines.append("  effort: []")
        lines.append(f"  time_from_start: {{sec: {sec}, nanosec: {nsec}}}")
    return "\n".join(lines) + "\n"


def write_joint_trajectory_yaml(path: str | os.PathLike[str], names: Sequence[str], times: NDArray[np.float64],
                                q: NDArray[np.float64], qd: NDArray[np.float64] | None = None) -> None:
    """Write :func:`joint_trajectory_yaml` to ``path`` atomically."""
    write_text(path, joint_trajectory_yaml(names, times, q, qd))
