"""A humanoid drawn y-up (OpenSim-style: legs along −y at q = 0) is stood with its y axis up."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest
from tests.robot.urdf_snippets import biped, joint, link, write

from passo.errors import NotAHumanoid
from passo.robot import load_robot


@pytest.mark.parametrize(("rpy", "up"), [("-1.5707963267948966 0 0", "+y"), ("1.5707963267948966 0 0", "-y"),
                                         ("0 1.5707963267948966 0", "+x")])
def test_turned_model_stands_like_the_upright_one(tmp_path: Path, rpy: str, up: str) -> None:
    upright = load_robot(write(tmp_path, biped(), "upright.urdf"))
    # a new root holding the same biped turned: the pelvis' up (z) is the root's `up` axis
    turned_text = biped(extra=link("model_root", None, mass=1e-6) + joint("turn", "model_root", "pelvis", "fixed", rpy=rpy))
    turned = load_robot(write(tmp_path, turned_text, "turned.urdf"))
    assert any(f"{up} axis up" in w for w in turned.description.warnings)
    a, b = upright.humanoid, turned.humanoid
    assert b.leg_length == pytest.approx(a.leg_length, abs=1e-9)
    assert b.foot_separation == pytest.approx(a.foot_separation, abs=1e-9)
    assert b.legs["left"].foot_frame == a.legs["left"].foot_frame  # left still +y of the heading
    data = turned.new_data()
    pin.framesForwardKinematics(turned.model, data, turned.q_standing)
    for leg in b.legs.values():
        T = data.oMf[turned.frame_id(leg.foot_frame)] * leg.T_foot_sole
        assert abs(T.translation[2]) < 1e-7 and T.rotation == pytest.approx(np.eye(3), abs=1e-6)
    up_world = data.oMf[turned.frame_id("pelvis")].rotation[:, 2]
    assert up_world == pytest.approx([0, 0, 1], abs=1e-6)  # the pelvis upright in the world
    for j in a.standing:
        assert b.standing[j] == pytest.approx(a.standing[j], abs=1e-4)


def test_a_robot_without_legs_in_any_orientation_is_still_refused(tmp_path: Path) -> None:
    arm = ('<?xml version="1.0"?>\n<robot name="arm">' + link("base") + link("a") + link("b") + link("c")
           + joint("j1", "base", "a", xyz=(0, 0, 0.1)) + joint("j2", "a", "b", xyz=(0, 0, 0.1))
           + joint("j3", "b", "c", xyz=(0, 0, 0.1)) + "</robot>")
    with pytest.raises(NotAHumanoid, match="looks for two legs"):
        load_robot(write(tmp_path, arm, "arm.urdf"))
