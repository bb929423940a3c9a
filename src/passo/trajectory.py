"""Joint trajectories: what the walk and the limb planners produce and the simulator plays.

A :class:`JointTrajectory` holds, per control tick, the time [s], the world pose of the URDF's
root link (position [m] and unit quaternion, order ``qx, qy, qz, qw`` as pinocchio and the
``trajectory.csv`` contract use) and the position of every actuated joint by its URDF name.

File format (``trajectory.csv``, DESIGN.md)::

    time,base_x,base_y,base_z,base_qx,base_qy,base_qz,base_qw,<joint names…>
"""

from __future__ import annotations

import io
import os
import warnings
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from passo._io import write_text
from passo.errors import FileMissing, TrajectoryError

BASE_COLUMNS = ("base_x", "base_y", "base_z", "base_qx", "base_qy", "base_qz", "base_qw")


@dataclass
class JointTrajectory:
    """A time-sampled whole-body trajectory.

    Attributes:
        time: ``(N,)`` strictly increasing times [s].
        base: ``(N, 7)`` root link pose in the world, ``x, y, z, qx, qy, qz, qw``.
        joint_names: the actuated joints, by URDF name, in column order.
        positions: ``(N, len(joint_names))`` joint positions [rad or m].
    """

    time: np.ndarray
    base: np.ndarray
    joint_names: list[str]
    positions: np.ndarray
    meta: dict[str, object] = field(default_factory=dict)

    def __post_init__(self) -> None:
        self.time = np.asarray(self.time, dtype=float).reshape(-1)
        self.base = np.asarray(self.base, dtype=float).reshape(len(self.time), 7)
        self.positions = np.asarray(self.positions, dtype=float).reshape(len(self.time), len(self.joint_names))
        self.joint_names = list(self.joint_names)
        if len(self.time) == 0:
            raise TrajectoryError("a trajectory needs at least one tick")
        if len(self.time) > 1 and not np.all(np.diff(self.time) > 0):
            raise TrajectoryError("trajectory times must be strictly increasing")
        if not (np.all(np.isfinite(self.base)) and np.all(np.isfinite(self.positions))):
            raise TrajectoryError("trajectory holds NaN or infinite values")
        if len(set(self.joint_names)) != len(self.joint_names):
            raise TrajectoryError("trajectory joint names repeat")

    def __len__(self) -> int:
        return len(self.time)

    @property
    def duration(self) -> float:
        """Last time minus first time [s]."""
        return float(self.time[-1] - self.time[0])

    def column(self, joint: str) -> np.ndarray:
        """The positions of one joint over time."""
        try:
            return self.positions[:, self.joint_names.index(joint)]
        except ValueError as e:
            raise TrajectoryError(f"joint {joint!r} is not in the trajectory; it has: {', '.join(self.joint_names)}") from e

    def check_joints(self, robot_joint_names: Sequence[str]) -> None:
        """Raise :class:`TrajectoryError` unless the columns are exactly the robot's joints."""
        have, want = set(self.joint_names), set(robot_joint_names)
        if have != want:
            missing = sorted(want - have)
            extra = sorted(have - want)
            parts = []
            if missing:
                parts.append("missing " + ", ".join(missing))
            if extra:
                parts.append("not in the robot: " + ", ".join(extra))
            raise TrajectoryError(
                "trajectory columns do not match the robot's joints (" + "; ".join(parts)
                + "); regenerate the trajectory for this robot"
            )

    def reorder(self, joint_names: Sequence[str]) -> np.ndarray:
        """The positions with columns in the order of ``joint_names`` (checked first)."""
        self.check_joints(joint_names)
        idx = [self.joint_names.index(j) for j in joint_names]
        return self.positions[:, idx]

    def to_csv(self, path: str | os.PathLike[str]) -> None:
        """Write ``trajectory.csv`` (atomically)."""
        header = ",".join(("time", *BASE_COLUMNS, *self.joint_names))
        data = np.column_stack([self.time, self.base, self.positions])
        buf = io.StringIO()
        np.savetxt(buf, data, delimiter=",", fmt="%.9g", header=header, comments="")
        write_text(path, buf.getvalue())

    @classmethod
    def from_csv(cls, path: str | os.PathLike[str], *, expected_rows: int | None = None,
                 expected_duration: float | None = None) -> JointTrajectory:
        """Read ``trajectory.csv``; raises :class:`TrajectoryError` on a malformed file, or one
        whose row count or last time is not what its walk directory's ``summary.json`` says
        (``expected_rows``: its ``ticks``; ``expected_duration``: its ``duration_s`` [s]) — a
        file cut short is refused, not played."""
        p = os.fspath(path)
        if not os.path.exists(p):
            raise FileMissing(p, "trajectory")
        try:
            with open(p, encoding="utf-8") as f:
                header = f.readline().strip().split(",")
                f.read()
        except UnicodeDecodeError as e:
            raise TrajectoryError(f"{p}: not a UTF-8 text CSV ({e.reason} at byte {e.start}); "
                                  "give the trajectory.csv passo wrote") from e
        if tuple(header[:8]) != ("time", *BASE_COLUMNS):
            raise TrajectoryError(
                f"{p}: header must start with time,{','.join(BASE_COLUMNS)}; got {','.join(header[:8])}"
            )
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")  # an empty file: said below
                data = np.loadtxt(p, delimiter=",", skiprows=1, ndmin=2)
            if data.size == 0:
                raise TrajectoryError(f"{p}: no rows after the header; write it again with passo walk")
        except ValueError as e:
            raise TrajectoryError(f"{p}: not a numeric CSV ({e})") from e
        if data.shape[1] != len(header):
            raise TrajectoryError(f"{p}: rows have {data.shape[1]} columns, header has {len(header)}")
        if expected_rows is not None and data.shape[0] != int(expected_rows):
            raise TrajectoryError(f"{p}: {data.shape[0]} rows, but the walk's summary.json says "
                                  f"{int(expected_rows)} ticks; the file is cut or edited — write it "
                                  "again with passo walk")
        if expected_duration is not None and len(data) and abs(data[-1, 0] - float(expected_duration)) > 1e-4:
            raise TrajectoryError(f"{p}: ends at t = {data[-1, 0]:g} s, but the walk's summary.json "
                                  f"says {float(expected_duration):g} s; write it again with passo walk")
        return cls(time=data[:, 0], base=data[:, 1:8], joint_names=header[8:], positions=data[:, 8:])
