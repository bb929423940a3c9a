"""Generated humanoids of each leg-structure class: described, solved and standing from the geometry.

Each class (:mod:`tests.robot.generated_bipeds`) must give the same plausible description as the
real humanoids of ``tests/integration/test_real_humanoids.py`` — whatever its joint names, the
root frame's axes or the mirroring of the right leg's axes — its leg IK the solver its structure
has (and the reason when numerical), and a standing pose on flat soles. Bad robots fail with one
line that says what is wrong.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pinocchio as pin
import pytest
from tests.robot.generated_bipeds import FOOT, NARROW, humanoid_urdf, write_humanoid
from tests.robot.humanoid_checks import check_description

from passo.balance import signed_distance, sole_polygons_world, support_polygon
from passo.errors import InvalidArgument, NotAHumanoid
from passo.kinematics import LegIK
from passo.progress import set_quiet
from passo.robot import load_robot
from passo.robot.humanoid import step_limits_for

# class → (leg structure, generator options, the leg IK kind)
CLASSES: dict[str, tuple[str, dict[str, Any], str]] = {
    "no_ankle_roll": ("5_no_ankle_roll", {}, "analytic5_yaw"),
    "no_ankle_roll_mirrored": ("5_no_ankle_roll", {"mirrored": True}, "analytic5_yaw"),
    "no_hip_yaw": ("5_no_hip_yaw", {}, "analytic5"),
    "seven": ("7", {}, "numerical"),
    "facing_y": ("6", {"facing": "+y"}, "analytic6"),
    "facing_minus_y_mirrored": ("6", {"facing": "-y", "mirrored": True}, "analytic6"),
    "mirrored": ("6", {"mirrored": True}, "analytic6"),
}
NAMES = list(CLASSES)


@pytest.fixture(scope="module")
def robots(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Any]:
    set_quiet(True)
    return {"dir": tmp_path_factory.mktemp("generated")}


def _robot(robots: dict[str, Any], name: str) -> Any:
    if name not in robots:
        leg, kw, _ = CLASSES[name]
        robots[name] = load_robot(write_humanoid(robots["dir"], leg, **kw))
    return robots[name]


@pytest.mark.parametrize("name", NAMES)
def test_humanoid_description_is_plausible(robots: dict[str, Any], name: str) -> None:
    robot = _robot(robots, name)
    h = robot.humanoid
    check_description(h)
    box = (FOOT[0], NARROW.get(CLASSES[name][0], (0.0, FOOT[1]))[1])  # the foot boxes' own size
    for leg in h.legs.values():
        assert leg.sole_size == pytest.approx(box, abs=1e-6)
    up = robot.q_standing[3:7]  # the root is only turned about the vertical (to face +x)
    assert up[:2] == pytest.approx([0.0, 0.0], abs=1e-9)
    lim = h.step_limits
    assert lim.max_inward <= h.foot_separation <= lim.max_outward
    # arms and head found whichever way the root faces, on their own sides
    assert len(h.arms["left"]) == len(h.arms["right"]) == 3 and len(h.head) == 2
    data = robot.new_data()
    pin.framesForwardKinematics(robot.model, data, robot.q_standing)
    for side, sign in (("left", 1.0), ("right", -1.0)):
        hand = data.oMi[robot.model.getJointId(h.arms[side][-1])].translation
        assert sign * hand[1] > 0.1, f"{side} arm at y = {hand[1]:.3f}"
        foot = data.oMf[robot.frame_id(h.legs[side].foot_frame)].translation
        assert sign * foot[1] > 0.03
    head = data.oMi[robot.model.getJointId(h.head[0])].translation
    assert abs(head[1]) < 1e-6 and head[2] > 0.9 * h.leg_length


@pytest.mark.parametrize("name", NAMES)
def test_standing_on_flat_soles_with_the_com_over_the_feet(robots: dict[str, Any], name: str) -> None:
    robot = _robot(robots, name)
    q = robot.q_standing
    data = robot.new_data()
    pin.framesForwardKinematics(robot.model, data, q)
    soles = {}
    for side, leg in robot.humanoid.legs.items():
        T = data.oMf[robot.frame_id(leg.foot_frame)] * leg.T_foot_sole
        assert abs(T.translation[2]) < 1e-6
        assert T.rotation == pytest.approx(np.eye(3), abs=1e-5)  # flat, facing +x
        soles[side] = T.translation
        # the foot box's long side is the sole's x: the geometry, not the root's axes, says so
        gm = robot.collision_model
        gdata = pin.GeometryData(gm)
        pin.updateGeometryPlacements(robot.model, data, gm, gdata, q)
        fid = robot.frame_id(leg.foot_frame)
        k = next(i for i, g in enumerate(gm.geometryObjects) if g.parentFrame == fid)
        long_axis = gdata.oMg[k].rotation[:, int(np.argmax(gm.geometryObjects[k].geometry.halfSide))]
        assert abs(long_axis[0]) == pytest.approx(1.0, abs=1e-6)
    assert soles["left"][1] > soles["right"][1]
    poly = support_polygon(sole_polygons_world(robot, q))
    com = pin.centerOfMass(robot.model, data, q)
    assert signed_distance(com[:2], poly) > 0.025


@pytest.mark.parametrize("name", NAMES)
def test_leg_ik_round_trip(robots: dict[str, Any], name: str) -> None:
    robot = _robot(robots, name)
    rng = np.random.default_rng(3)
    for side in ("left", "right"):
        ik = LegIK.for_leg(robot, side)
        assert ik.kind == CLASSES[name][2], ik.reason
        assert (ik.reason == "") == ik.kind.startswith("analytic")
        idx = [robot.joint_names.index(j) for j in ik.joints]
        lo, hi = robot.lower[idx], robot.upper[idx]
        stand = np.array([robot.humanoid.standing[j] for j in ik.joints])
        n = 64 if ik.kind.startswith("analytic") else 8
        q = np.clip(stand + rng.uniform(-0.3, 0.3, (n, len(idx))), lo, hi)
        T = ik.fk(q)
        sol = ik.solve_detailed(T)
        assert np.mean(sol.ok) >= 0.9
        assert np.max(np.abs(ik.fk(sol.q[sol.ok]) - T[sol.ok])) < 1e-6
        assert np.all((sol.q[sol.ok] >= lo - 1e-9) & (sol.q[sol.ok] <= hi + 1e-9))
        # the same frame through pinocchio's FK of the whole robot
        k = int(np.flatnonzero(sol.ok)[0])
        qf = robot.q_standing.copy()
        qf[[robot.joint_q_index(j) for j in ik.joints]] = sol.q[k]
        data = robot.new_data()
        pin.framesForwardKinematics(robot.model, data, qf)
        leg = robot.humanoid.legs[side]
        T_pf = data.oMf[robot.frame_id(robot.humanoid.pelvis)].actInv(data.oMf[robot.frame_id(leg.foot_frame)])
        assert T_pf.homogeneous == pytest.approx(T[k], abs=1e-6)
        if ik.kind == "analytic5_yaw":
            assert sol.roll is not None and np.max(np.abs(sol.roll[sol.ok])) < 1e-9


@pytest.mark.parametrize("name", ["no_ankle_roll", "no_ankle_roll_mirrored"])
def test_a_leg_without_ankle_roll_holds_position_yaw_and_pitch_and_reports_the_roll(
        robots: dict[str, Any], name: str) -> None:
    robot = _robot(robots, name)
    for side in ("left", "right"):
        ik = LegIK.for_leg(robot, side)
        assert "roll follows" in ik.holds
        stand = np.array([robot.humanoid.standing[j] for j in ik.joints])
        T = ik.fk(stand[None])[0]
        for roll in (-0.08, 0.05):  # the target's roll turned about the foot's forward axis
            Tr = T.copy()
            Tr[:3, :3] = T[:3, :3] @ pin.rpy.rpyToMatrix(roll, 0.0, 0.0)
            sol = ik.solve_detailed(Tr)
            assert sol.ok[0] and sol.position_error[0] < 1e-9 and sol.rotation_error[0] < 1e-9
            assert sol.roll is not None and abs(sol.roll[0]) == pytest.approx(abs(roll), rel=0.2)
            R = ik.fk(sol.q)[0, :3, :3]
            x_t, x = Tr[:3, :3][:, 0], R[:, 0]  # yaw and pitch held: the forward axis is the target's
            assert x == pytest.approx(x_t, abs=1e-9)


def test_step_limits_know_what_the_legs_can_lean(robots: dict[str, Any]) -> None:
    six = _robot(robots, "mirrored").humanoid
    no_roll = _robot(robots, "no_ankle_roll").humanoid
    # a leg without ankle roll cannot lean with a flat sole: the soles stay about a hip width apart
    lim = no_roll.step_limits
    assert lim.max_outward * 0.9 < lim.max_inward < no_roll.foot_separation < lim.max_outward < 0.115
    # and it stands and walks a little narrower than its hips (the pelvis turns for it)
    data = _robot(robots, "no_ankle_roll").new_data()
    r = _robot(robots, "no_ankle_roll")
    pin.framesForwardKinematics(r.model, data, r.q_standing)
    y = [data.oMf[r.frame_id(no_roll.legs[s].foot_frame)].translation[1] for s in ("left", "right")]
    assert no_roll.foot_separation == pytest.approx((y[0] - y[1]) * np.cos(0.2), abs=1e-9)
    # a leg leans by the smaller range of its hip and ankle roll: the far leg at that lean when
    # the CoM is over the other foot bounds the widest step
    lim = six.step_limits
    assert six.foot_separation + 0.1 < lim.max_outward <= six.foot_separation + 0.3 * six.leg_length
    s, L = 0.14, 0.66
    narrow = step_limits_for(L, s, 0.1, (-0.3, 0.5), lateral_tilt=(0.2, 0.15))
    assert narrow.max_outward == pytest.approx(s / 2 + L * np.sin(0.15))
    assert narrow.max_inward <= s <= narrow.max_outward
    stiff = step_limits_for(L, s, 0.1, (-0.3, 0.5), lateral_tilt=(0.0, 0.0))
    assert (stiff.max_inward, stiff.max_outward) == pytest.approx((s * np.cos(0.35), s))


def test_the_forward_override(robots: dict[str, Any]) -> None:
    path = write_humanoid(robots["dir"], "6", facing="+y")
    auto = _robot(robots, "facing_y").humanoid
    given = load_robot(path, overrides={"forward": "+y"}).humanoid
    assert given.legs["left"].joints == auto.legs["left"].joints
    assert given.legs["left"].sole_size == pytest.approx(auto.legs["left"].sole_size)
    with pytest.raises(InvalidArgument, match="forward"):
        load_robot(path, overrides={"forward": "up"})


def _one_line(e: pytest.ExceptionInfo[BaseException]) -> str:
    text = str(e.value)
    assert "\n" not in text and len(text) < 400
    return text


def test_a_leg_of_two_joints_is_named(tmp_path: Path) -> None:
    path = tmp_path / "two.urdf"
    path.write_text(humanoid_urdf("6", leg_joints=2))
    with pytest.raises(NotAHumanoid) as e:
        load_robot(path)
    assert "2 actuated joint" in _one_line(e) and "at least 3" in str(e.value)


def test_feet_that_cannot_both_touch_the_ground(tmp_path: Path) -> None:
    path = tmp_path / "short.urdf"
    path.write_text(humanoid_urdf("6", right_shank=0.15))
    with pytest.raises(NotAHumanoid) as e:
        load_robot(path)
    assert "cannot both touch the ground at any configuration" in _one_line(e)
