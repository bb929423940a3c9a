"""Humanoid URDFs that others wrote (PyPI ``example-robot-data``, when installed): the
description must be found without knowing their names. Skipped when the package is absent."""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

from passo.errors import NotAHumanoid
from passo.robot import load_robot


def _robots_dir() -> Path | None:
    for p in sys.path:
        cand = Path(p) / "cmeel.prefix" / "share" / "example-robot-data" / "robots"
        if cand.is_dir():
            return cand
    return None


ROBOTS = _robots_dir()
pytestmark = pytest.mark.skipif(ROBOTS is None, reason="example-robot-data is not installed")

CASES = [  # file, left foot, leg joints, arm joints, head joints
    ("talos_data/robots/talos_reduced.urdf", "leg_left_6_link", 6, 8, 2),
    ("romeo_description/urdf/romeo_small.urdf", "l_ankle", 6, 7, 4),
]


@pytest.mark.parametrize(("path", "left_foot", "n_leg", "n_arm", "n_head"), CASES)
def test_real_humanoid(path: str, left_foot: str, n_leg: int, n_arm: int, n_head: int) -> None:
    assert ROBOTS is not None
    if not (ROBOTS / path).is_file():
        pytest.skip(f"{path} is not in this version of example-robot-data")
    r = load_robot(ROBOTS / path, package_paths=[ROBOTS])
    h = r.humanoid
    assert h is not None
    assert h.legs["left"].foot_frame == left_foot
    assert all(len(leg.joints) == n_leg for leg in h.legs.values())
    assert all(len(a) == n_arm for a in h.arms.values()) and len(h.head) == n_head
    assert h.step_limits.has_yaw
    data = r.new_data()
    pin.framesForwardKinematics(r.model, data, r.q_standing)
    for leg in h.legs.values():
        T = data.oMf[r.frame_id(leg.foot_frame)] * leg.T_foot_sole
        assert abs(T.translation[2]) < 1e-6 and T.rotation == pytest.approx(np.eye(3), abs=1e-5)
    com = pin.centerOfMass(r.model, data, r.q_standing)
    assert abs(com[0]) < 5e-3  # over the feet' midpoint


def test_quadruped_and_arm_are_refused() -> None:
    assert ROBOTS is not None
    for f in ("anymal_c_simple_description/urdf/anymal.urdf", "ur_description/urdf/ur5_robot.urdf"):
        if not (ROBOTS / f).is_file():
            pytest.skip(f"{f} is not in this version of example-robot-data")
    with pytest.raises(NotAHumanoid, match="found 4 foot-like"):
        load_robot(ROBOTS / "anymal_c_simple_description/urdf/anymal.urdf", package_paths=[ROBOTS])
    with pytest.raises(NotAHumanoid, match="looks for two legs"):
        load_robot(ROBOTS / "ur_description/urdf/ur5_robot.urdf", package_paths=[ROBOTS])
