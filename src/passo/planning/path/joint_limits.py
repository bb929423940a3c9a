"""Joint velocity and acceleration limits from a ``joint_limits.yaml`` (arm_navigation/MoveIt).

The file the thesis' arm_navigation set-up used, still MoveIt's format::

    joint_limits:
      l_shoulder_pitch:
        has_velocity_limits: true
        max_velocity: 2.0
        has_acceleration_limits: true
        max_acceleration: 4.0

A joint the file does not name (or whose ``has_…`` flag is false) keeps the URDF velocity
limit and the default acceleration limit.
"""

from __future__ import annotations

import math
import os
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from passo.errors import FileMissing, InputError


@dataclass(frozen=True)
class JointLimits:
    """Per-joint limits [rad/s, rad/s²] read from a file (only the joints it limits)."""

    velocity: dict[str, float] = field(default_factory=dict)
    acceleration: dict[str, float] = field(default_factory=dict)

    def arrays(
        self,
        joints: Sequence[str],
        velocity_default: np.ndarray,
        acceleration_default: float,
    ) -> tuple[np.ndarray, np.ndarray]:
        """``(vmax, amax)`` for ``joints``: the file's values over the defaults."""
        v = np.array([self.velocity.get(j, float(d)) for j, d in zip(joints, velocity_default)])
        a = np.array([self.acceleration.get(j, acceleration_default) for j in joints])
        return v, a


def load_joint_limits(path: str | os.PathLike[str]) -> JointLimits:
    """Read a ``joint_limits.yaml``; :class:`InputError` when it is malformed."""
    p = os.fspath(path)
    if not os.path.exists(p):
        raise FileMissing(p, "joint limits file")
    try:
        import yaml
    except ImportError as e:  # pragma: no cover - pyyaml comes with xacro
        raise InputError("reading joint_limits.yaml needs PyYAML: pip install pyyaml") from e
    try:
        with open(p) as f:
            doc = yaml.safe_load(f) or {}
    except yaml.YAMLError as e:
        raise InputError(f"{p}: not valid YAML ({e})") from e
    table = doc.get("joint_limits") if isinstance(doc, dict) else None
    if not isinstance(table, dict):
        raise InputError(f"{p}: needs a top-level 'joint_limits:' mapping of joint names")
    vel: dict[str, float] = {}
    acc: dict[str, float] = {}
    for joint, entry in table.items():
        if not isinstance(entry, dict):
            raise InputError(f"{p}: joint {joint!r} must map to its limits")
        for flag, key, out in (("has_velocity_limits", "max_velocity", vel),
                               ("has_acceleration_limits", "max_acceleration", acc)):
            if entry.get(flag, key in entry) and key in entry:
                try:
                    val = float(entry[key])
                except (TypeError, ValueError) as e:
                    raise InputError(f"{p}: {joint}.{key} must be a number") from e
                if not (math.isfinite(val) and val > 0):
                    raise InputError(f"{p}: {joint}.{key} must be positive, got {val}")
                out[str(joint)] = val
    return JointLimits(vel, acc)
