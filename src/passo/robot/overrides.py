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
from passo.validate import FINITE, Range, check_type, check_value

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
            data = tomllib.loads(path.read_text(encoding="utf-8"))
        except (tomllib.TOMLDecodeError, UnicodeDecodeError) as e:
            raise InvalidArgument(f"robot override file {path} is not valid TOML: {e}") from e
        where = str(path)
    _check_keys(data, TOP_KEYS, where)
    for key in ("legs", "arms", "standing", "step_limits"):
        if key in data and not isinstance(data[key], Mapping):
            raise InvalidArgument(f"{key} in {where} must be a table ([{key}] or {key} = {{ … }}), "
                                  f"got {data[key]!r}")
    for key in ("pelvis",):
        if key in data:
            check_type(data[key], f"{key} in {where}", str, "a frame name")
    if "head" in data and not (isinstance(data["head"], list) and all(isinstance(v, str) for v in data["head"])):
        raise InvalidArgument(f"head in {where} must be a list of joint names, got {data['head']!r}")
    for side, leg in dict(data.get("legs", {})).items():
        if side not in ("left", "right"):
            raise InvalidArgument(f"legs.{side} in {where}: a leg is 'left' or 'right'")
        if not isinstance(leg, Mapping):
            raise InvalidArgument(f"legs.{side} in {where} must be a table ([legs.{side}]), got {leg!r}")
        _check_keys(leg, LEG_KEYS, f"{where} [legs.{side}]")
        for key, n, rng in (("sole", 2, Range(lo=0.0, lo_open=True)), ("sole_center", 3, FINITE)):
            if key in leg:
                v = leg[key]
                if not isinstance(v, list) or len(v) != n:
                    raise InvalidArgument(f"legs.{side}.{key} in {where} must be {n} numbers [m], got {v!r}")
                for i, x in enumerate(v):
                    check_value(x, f"legs.{side}.{key}[{i}] in {where}", rng)
        if "joints" in leg and not (isinstance(leg["joints"], list) and all(isinstance(j, str) for j in leg["joints"])):
            raise InvalidArgument(f"legs.{side}.joints in {where} must be a list of joint names")
    _check_keys(dict(data.get("arms", {})), {"left", "right"}, f"{where} [arms]")
    _check_keys(dict(data.get("step_limits", {})), STEP_KEYS, f"{where} [step_limits]")
    for k, v in dict(data.get("step_limits", {})).items():
        if k == "has_yaw":
            check_type(v, f"step_limits.has_yaw in {where}", bool, "true or false")
        else:
            check_value(v, f"step_limits.{k} in {where}", Range(lo=0.0))
    for j, v in dict(data.get("standing", {})).items():
        check_value(v, f"standing.{j} in {where}", FINITE)
    return data
