"""The override file: what the humanoid description cannot infer from a URDF.

A TOML file (or the same structure as a dict), every key optional::

    pelvis = "base_link"                    # frame of the pelvis
    forward = "+y"                          # the robot's forward in its root frame: +x, -x, +y, -y or [x, y]
    head = ["neck_yaw", "neck_pitch"]
    standing = { l_knee = 0.4, r_knee = 0.4 }   # joint values of the standing pose [rad, m]

    [legs.left]
    joints = ["l_hip_yaw", "l_hip_roll", "l_hip_pitch", "l_knee", "l_ankle_pitch", "l_ankle_roll"]
    foot_frame = "l_foot"
    hip_frame = "l_hip_yaw"
    sole = [0.10, 0.06]                     # length, width [m]
    sole_center = [0.01, 0.0, -0.03]        # in the foot frame [m]

    [arms]
    left = ["l_shoulder_pitch", "l_shoulder_roll", "l_elbow"]

    [step_limits]
    max_forward = 0.08

An unknown key is an error naming the keys it could be.
"""

from __future__ import annotations

import os
import sys
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from passo.errors import FileMissing, InvalidArgument

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

TOP_KEYS = {"pelvis", "forward", "legs", "arms", "head", "standing", "step_limits"}
LEG_KEYS = {"joints", "foot_frame", "hip_frame", "sole", "sole_center"}
STEP_KEYS = {"max_forward", "max_backward", "max_inward", "max_outward", "max_turn_in", "max_turn_out",
             "max_step_up", "max_step_down", "has_yaw"}


def _check_keys(d: Mapping[str, Any], allowed: set[str], where: str) -> None:
    bad = sorted(set(d) - allowed)
    if bad:
        raise InvalidArgument(f"unknown key(s) {', '.join(bad)} in {where}; known: " + ", ".join(sorted(allowed)))


def load_overrides(source: Mapping[str, Any] | str | os.PathLike[str] | None) -> dict[str, Any]:
    """The checked override dict (empty when ``source`` is ``None``).

    Raises:
        FileMissing: the file does not exist.
        InvalidArgument: the file is not TOML, or a key is unknown or of the wrong kind.
    """
    if source is None:
        return {}
    if isinstance(source, Mapping):
        data = dict(source)
        where = "the robot overrides"
    else:
        path = Path(source)
        if not path.is_file():
            raise FileMissing(path, what="robot override file")
        try:
            data = tomllib.loads(path.read_text())
        except tomllib.TOMLDecodeError as e:
            raise InvalidArgument(f"robot override file {path} is not valid TOML: {e}") from e
        where = str(path)
    _check_keys(data, TOP_KEYS, where)
    for side, leg in dict(data.get("legs", {})).items():
        if side not in ("left", "right"):
            raise InvalidArgument(f"legs.{side} in {where}: a leg is 'left' or 'right'")
        _check_keys(leg, LEG_KEYS, f"{where} [legs.{side}]")
        if "sole" in leg and (len(leg["sole"]) != 2 or min(float(v) for v in leg["sole"]) <= 0):
            raise InvalidArgument(f"legs.{side}.sole in {where} must be [length, width] > 0 [m]")
        if "sole_center" in leg and len(leg["sole_center"]) != 3:
            raise InvalidArgument(f"legs.{side}.sole_center in {where} must be [x, y, z] [m]")
    _check_keys(dict(data.get("arms", {})), {"left", "right"}, f"{where} [arms]")
    _check_keys(dict(data.get("step_limits", {})), STEP_KEYS, f"{where} [step_limits]")
    for j, v in dict(data.get("standing", {})).items():
        if not isinstance(v, (int, float)):
            raise InvalidArgument(f"standing.{j} in {where} must be a number, got {v!r}")
    return data
