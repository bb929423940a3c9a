"""``passo export``: a walk directory or a ``path.json`` as a ROS 2 bag and a JointTrajectory YAML."""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from passo.errors import FileMissing, InvalidArgument, OutputError
from passo.export.joint_trajectory_yaml import joint_trajectory_yaml
from passo.export.ros2_bag import (
    Topic,
    limb_path_trajectory,
    path_json_topics,
    walk_topics,
    write_bag,
)


@dataclass(frozen=True)
class ExportResult:
    """What was written: the bag (or ``None``), the YAML (or ``None``), and per topic its count."""

    mcap: Path | None
    joint_trajectory: Path | None
    counts: dict[str, int]


def _yaml_of(source: Path) -> str:
    if source.is_file():
        names, times, q = limb_path_trajectory(source)
        return joint_trajectory_yaml(names, times, q)
    from passo.trajectory import JointTrajectory

    traj = JointTrajectory.from_csv(source / "trajectory.csv")
    t = np.asarray(traj.time, dtype=float)
    qd = np.gradient(traj.positions, t, axis=0) if len(t) > 1 else None
    return joint_trajectory_yaml(traj.joint_names, t, traj.positions, qd)


def export_ros2(source: str | os.PathLike[str], *, mcap: str | os.PathLike[str] | None = None,
                joint_trajectory: str | os.PathLike[str] | None = None, link_tf: bool = False) -> ExportResult:
    """Export a walk directory (or a ``path.json``) for ROS 2.

    Args:
        source: A walk directory (``passo walk``/``passo demo``) or a ``path.json`` (``passo motion``).
        mcap: ``OUT.mcap`` (one MCAP file) or ``OUT`` (a ROS 2 bag folder with ``metadata.yaml``);
            see :mod:`passo.export.ros2_bag`.
        joint_trajectory: ``OUT.yaml``: the whole-body trajectory (a walk) or the limb path
            (``path.json``) as a ``trajectory_msgs/JointTrajectory`` for ``ros2 topic pub``.
        link_tf: Also every moving joint's transform on ``/tf`` (robot_state_publisher's output),
            for Foxglove without ROS.

    Raises:
        PassoError: A missing or broken source, or an output that cannot be written; nothing is
            written then.
    """
    from passo._io import write_text

    if mcap is None and joint_trajectory is None:
        raise InvalidArgument("nothing to export: give --mcap OUT.mcap and/or --joint-trajectory OUT.yaml")
    src = Path(source)
    if not src.exists():
        raise FileMissing(src, "walk directory or path.json")
    if joint_trajectory is not None:
        jt = Path(joint_trajectory)
        if not (jt.parent if str(jt.parent) else Path(".")).is_dir():
            raise OutputError(f"output directory does not exist: {jt.parent}; create it first")
    topics: list[Topic] = ((walk_topics(src, link_tf=link_tf) if src.is_dir() else path_json_topics(src))
                           if mcap is not None else [])
    text = _yaml_of(src) if joint_trajectory is not None else None
    out = write_bag(topics, mcap) if mcap is not None else None
    if text is not None:
        write_text(joint_trajectory, text)  # type: ignore[arg-type]
    return ExportResult(out, Path(joint_trajectory) if joint_trajectory is not None else None,
                        {t.name: len(t.messages) for t in topics})
