"""The humanoid description found from the URDF, and the override file."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from tests.robot.urdf_snippets import biped, joint, link, write

from passo.errors import FileMissing, FrameNotFound, InvalidArgument, NotAHumanoid
from passo.robot import Robot, load_robot


def test_builtin_descriptions(builtin_robot: Robot) -> None:
    h = builtin_robot.humanoid
    assert h.pelvis == builtin_robot.description.root
    assert set(h.arms) == {"left", "right"} and all(len(a) == 3 for a in h.arms.values())
    assert len(h.head) >= 1
    assert h.foot_separation > max(leg.sole_size[1] for leg in h.legs.values())  # soles do not overlap
    sl = h.step_limits
    assert 0 < sl.max_backward < sl.max_forward < h.leg_length
    assert leg_sole_area(h) > 0
    assert sl.max_inward <= h.foot_separation <= sl.max_outward
    for side, leg in h.legs.items():
        assert leg.side == side
        assert builtin_robot.model.existFrame(leg.hip_frame) and builtin_robot.model.existFrame(leg.foot_frame)
        assert leg.sole.shape == (4, 2)
        # corners counter-clockwise: positive shoelace area
        x, y = leg.sole[:, 0], leg.sole[:, 1]
        assert 0.5 * np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y) == pytest.approx(np.prod(leg.sole_size))


def leg_sole_area(h: object) -> float:
    return float(sum(np.prod(leg.sole_size) for leg in h.legs.values()))  # type: ignore[attr-defined]


def test_sole_frame_is_the_bottom_face_centre(robovie: Robot) -> None:
    # robovie-x's foot box: 0.09 x 0.055 x 0.01, centred at (0.008, ±0.006, -0.023) in the foot frame
    leg = robovie.humanoid.legs["right"]
    assert leg.sole_size == pytest.approx((0.09, 0.055))
    assert leg.T_foot_sole.translation == pytest.approx([0.008, -0.006, -0.028])
    assert leg.T_foot_sole.rotation == pytest.approx(np.eye(3))


def test_toy_biped_without_arms(tmp_path: Path) -> None:
    r = load_robot(write(tmp_path, biped()))
    h = r.humanoid
    assert h.legs["left"].joints == ("l_hip_roll", "l_hip_pitch", "l_knee", "l_ankle")
    assert h.arms == {"left": (), "right": ()} and h.head == ()
    assert h.standing["l_knee"] > 0.2  # bent, the only way the knee's limits allow
    assert not h.step_limits.has_yaw


def test_overrides_from_toml(tmp_path: Path) -> None:
    f = tmp_path / "over.toml"
    f.write_text('pelvis = "pelvis"\nstanding = { l_knee = 0.3, r_knee = 0.3, l_hip_pitch = -0.15, '
                 'r_hip_pitch = -0.15, l_ankle = -0.15, r_ankle = -0.15, l_hip_roll = 0.0, r_hip_roll = 0.0 }\n'
                 "[legs.left]\nsole = [0.2, 0.05]\n[step_limits]\nmax_forward = 0.05\n")
    r = load_robot(write(tmp_path, biped()), overrides=f)
    h = r.humanoid
    assert h.standing["l_knee"] == 0.3
    assert h.legs["left"].sole_size == (0.2, 0.05) and h.legs["right"].sole_size == pytest.approx((0.1, 0.06))
    assert h.step_limits.max_forward == 0.05
    data = r.new_data()
    pin.framesForwardKinematics(r.model, data, r.q_standing)
    z = [(data.oMf[r.frame_id(leg.foot_frame)] * leg.T_foot_sole).translation[2] for leg in h.legs.values()]
    assert z == pytest.approx([0.0, 0.0], abs=1e-9)


def test_overrides_name_legs_a_robot_hides(tmp_path: Path) -> None:
    # feet with sphere geometry: no flat face, so the sole must come from the override
    text = biped().replace('<box size="0.1 0.06 0.01"/>', '<sphere radius="0.02"/>')
    with pytest.raises(NotAHumanoid, match="no flat bottom face"):
        load_robot(write(tmp_path, text))
    over = {"legs": {s: {"foot_frame": f"{s[0]}_foot", "sole": [0.08, 0.05], "sole_center": [0.0, 0.0, -0.045]}
                     for s in ("left", "right")}}
    r = load_robot(write(tmp_path, text), overrides=over)
    assert r.humanoid.legs["left"].T_foot_sole.translation == pytest.approx([0.0, 0.0, -0.045])


def test_bad_overrides(tmp_path: Path) -> None:
    p = write(tmp_path, biped())
    with pytest.raises(InvalidArgument, match="unknown key.*legz.*known: arms"):
        load_robot(p, overrides={"legz": {}})
    with pytest.raises(InvalidArgument, match="sole"):
        load_robot(p, overrides={"legs": {"left": {"sole": [0.1]}}})
    with pytest.raises(FrameNotFound, match="no_foot"):
        load_robot(p, overrides={"legs": {"left": {"foot_frame": "no_foot"}}})
    with pytest.raises(FileMissing):
        load_robot(p, overrides=tmp_path / "none.toml")
    (tmp_path / "bad.toml").write_text("pelvis = \n")
    with pytest.raises(InvalidArgument, match="not valid TOML"):
        load_robot(p, overrides=tmp_path / "bad.toml")


def test_one_legged_robot_is_not_a_humanoid(tmp_path: Path) -> None:
    text = biped().replace(joint("r_hip_roll", "pelvis", "r_hip", xyz=(0, -0.05, -0.03), axis="1 0 0"),
                           joint("r_hip_roll", "pelvis", "r_hip", xyz=(0, -0.05, 0.3), axis="1 0 0"))
    text = text.replace("</robot>", link("tail", (0.01, 0.01, 0.01)) + joint("tail_j", "pelvis", "tail") + "</robot>")
    with pytest.raises(NotAHumanoid, match="instead of 2"):
        load_robot(write(tmp_path, text))


def test_a_robot_whose_root_faces_minus_x(tmp_path: Path) -> None:
    """Some URDFs (iCub) have the root's x pointing backwards: the knee's bend tells."""
    turned = link("base", None) + joint("base_fixed", "base", "pelvis", "fixed", rpy="0 0 3.141592653589793")
    r = load_robot(write(tmp_path, biped(extra=turned)))
    h = r.humanoid
    assert r.description.root == "base"
    assert h.legs["left"].foot_frame == "l_foot"  # at the root's -y, the robot's left
    data = r.new_data()
    pin.framesForwardKinematics(r.model, data, r.q_standing)
    soles = {s: data.oMf[r.frame_id(leg.foot_frame)] * leg.T_foot_sole for s, leg in h.legs.items()}
    assert soles["left"].translation[1] > 0 > soles["right"].translation[1]
    for T in soles.values():
        assert T.rotation == pytest.approx(np.eye(3), abs=1e-6)  # sole x = forward = world +x
        assert abs(T.translation[2]) < 1e-9
    # the toes (sole centre ahead of the ankle by 0.01 m) point to world +x
    ankle = data.oMf[r.frame_id("l_foot")].translation
    assert soles["left"].translation[0] - ankle[0] == pytest.approx(0.01, abs=2e-3)
    assert h.standing["l_knee"] > 0.2


@settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(thigh=st.floats(0.05, 0.4), shin=st.floats(0.05, 0.4), hip_y=st.floats(0.045, 0.15),
       foot_dx=st.floats(-0.02, 0.03), pelvis_mass=st.floats(0.05, 3.0))
def test_standing_of_any_toy_biped(tmp_path: Path, thigh: float, shin: float, hip_y: float, foot_dx: float,
                                   pelvis_mass: float) -> None:
    """Whatever the proportions: soles flat on z = 0, CoM above their midpoint, knees bent,
    the feet hip-width apart and the leg length hip-to-sole."""
    text = biped(thigh=thigh, shin=shin, hip_y=hip_y, foot_dx=foot_dx, pelvis_mass=pelvis_mass)
    r = load_robot(write(tmp_path, text))
    h = r.humanoid
    data = r.new_data()
    pin.framesForwardKinematics(r.model, data, r.q_standing)
    soles = [data.oMf[r.frame_id(leg.foot_frame)] * leg.T_foot_sole for leg in h.legs.values()]
    for T in soles:
        assert abs(T.translation[2]) < 1e-7
        assert T.rotation == pytest.approx(np.eye(3), abs=1e-6)
    mid = (soles[0].translation + soles[1].translation) / 2
    com = pin.centerOfMass(r.model, data, r.q_standing)
    assert abs(com[0] - mid[0]) < 1e-3
    assert h.standing["l_knee"] > 0.1 and h.standing["r_knee"] > 0.1
    assert h.foot_separation == pytest.approx(2 * hip_y, abs=1e-6)
    assert h.leg_length == pytest.approx(thigh + shin + 0.03, abs=1e-6)
