"""What the viewer reads from a walk directory (DESIGN.md's files), checked before the server starts."""

from __future__ import annotations

import json
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from passo.errors import FileMissing, InputError, PassoError, ViewerError
from passo.trajectory import JointTrajectory


@dataclass
class WalkData:
    """The parsed content of a walk directory; every part optional but ``summary.json``.

    Attributes:
        directory: the walk directory.
        summary: ``summary.json``.
        footsteps: ``footsteps.json`` (DESIGN.md's footstep plan), or ``None``.
        trajectory: ``trajectory.csv``, or ``None``.
        com_zmp: ``(N, 6)`` rows ``time, com_x, com_y, com_z, zmp_x, zmp_y``, or ``None``.
        sim_trajectory: the simulated trajectory (``sim_trajectory.csv``) when simulated.
        sim: ``sim.json`` when simulated.
    """

    directory: Path
    summary: dict[str, Any]
    footsteps: dict[str, Any] | None = None
    trajectory: JointTrajectory | None = None
    com_zmp: np.ndarray | None = None
    sim_trajectory: JointTrajectory | None = None
    sim: dict[str, Any] | None = None
    problems: list[str] = field(default_factory=list)

    @classmethod
    def load(cls, directory: str | os.PathLike[str]) -> WalkData:
        """Read a walk directory; raises :class:`ViewerError` when it is missing or broken."""
        d = Path(directory)
        if not d.exists():
            raise FileMissing(d, "walk directory")
        if not d.is_dir():
            raise ViewerError(f"{d} is not a directory; pass a walk directory (from passo walk/demo) or a scenario .toml")
        summary_path = d / "summary.json"
        if not summary_path.exists():
            raise ViewerError(f"{d} holds no summary.json, so it is not a walk directory; run passo walk or passo demo to make one")
        summary = _read_json(summary_path)
        data = cls(directory=d, summary=summary)
        if (d / "footsteps.json").exists():
            data.footsteps = _read_json(d / "footsteps.json")
            if not isinstance(data.footsteps.get("footsteps"), list):
                raise ViewerError(f"{d / 'footsteps.json'} has no 'footsteps' list; regenerate it with passo footsteps")
        try:
            if (d / "trajectory.csv").exists():
                data.trajectory = JointTrajectory.from_csv(d / "trajectory.csv")
            if (d / "sim_trajectory.csv").exists():
                data.sim_trajectory = JointTrajectory.from_csv(d / "sim_trajectory.csv")
        except PassoError as e:
            raise ViewerError(f"broken walk directory {d}: {e}") from e
        if (d / "com_zmp.csv").exists():
            try:
                arr = np.loadtxt(d / "com_zmp.csv", delimiter=",", skiprows=1, ndmin=2)
            except ValueError as e:
                raise ViewerError(f"{d / 'com_zmp.csv'} is not a numeric CSV: {e}") from e
            if arr.shape[1] != 6:
                raise ViewerError(f"{d / 'com_zmp.csv'} must have 6 columns (time,com_x,com_y,com_z,zmp_x,zmp_y)")
            data.com_zmp = arr
        if (d / "sim.json").exists():
            data.sim = _read_json(d / "sim.json")
        return data

    @property
    def robot_urdf(self) -> str | None:
        r = self.summary.get("robot_urdf")
        return str(r) if r else None


def _read_json(path: Path) -> dict[str, Any]:
    try:
        obj = json.loads(path.read_text())
    except (json.JSONDecodeError, UnicodeDecodeError) as e:
        raise ViewerError(f"{path} is not valid JSON ({e}); the walk directory is broken, regenerate it") from e
    if not isinstance(obj, dict):
        raise InputError(f"{path} must hold a JSON object")
    return obj
