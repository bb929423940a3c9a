"""Legs without ankle roll: the pelvis rolls and turns so that the soles in contact stay flat.

The generated humanoid with hip yaw, roll and pitch, knee and ankle pitch
(:mod:`tests.robot.generated_bipeds`) holds its feet's position, yaw and pitch; the roll
follows the leg. In single support the pelvis rolls about the stance hip to bring the CoM over
the stance foot (:func:`passo.walking.pelvis_trade.trade_pelvis`); in a double support with the
soles a hip width apart no pelvis pose can move the CoM sideways, and the walk says so, once.
"""

from __future__ import annotations

from types import SimpleNamespace
from typing import Any

import numpy as np
import pinocchio as pin
import pytest
from tests.robot.generated_bipeds import write_humanoid

from passo.errors import StepUnreachable
from passo.progress import set_quiet
from passo.robot import load_robot
from passo.walking import WalkingParams
from passo.walking.pelvis_trade import ROLL_MAX, trade_pelvis
from passo.walking.timeline import LEFT
from passo.walking.whole_body import ROLL_TOL, WholeBodyIK


@pytest.fixture(scope="module")
def no_roll(tmp_path_factory: pytest.TempPathFactory) -> Any:
    set_quiet(True)
    return load_robot(write_humanoid(tmp_path_factory.mktemp("gen"), "5_no_ankle_roll", mirrored=True))


def test_single_support_rolls_the_pelvis_to_keep_the_stance_sole_flat(no_roll: Any) -> None:
    wb = WholeBodyIK(no_roll, WalkingParams())
    assert wb.trades_pelvis()
    n = 12
    feet = {s: np.repeat(wb._standing_foot(s), n, axis=0) for s in ("left", "right")}
    feet["right"][:, 2, 3] += 0.03  # the right foot in the air
    com = np.tile(wb.com_standing, (n, 1))
    com[:, 1] += np.linspace(0.0, 0.03, n)  # the CoM over the left (stance) foot
    com[:, 2] -= 0.02
    plan = SimpleNamespace(support=np.full(n, LEFT), com=com)
    J_inv = wb._com_jacobian_inv({s: wb._standing_foot(s) for s in ("left", "right")})
    p, yaw = com + wb.pelvis_minus_com, np.zeros(n)
    for _ in range(4):  # the level pelvis that WholeBodyIK's CoM fixed point gives
        q, _, _ = wb.configurations(p, yaw, feet)
        p = p + (com - wb.com_of(q)) @ J_inv.T
    assert np.abs(wb._last_roll["left"]).max() > 0.01  # its stance sole would roll
    p, yaw, roll = trade_pelvis(wb, plan, feet, p, yaw, J_inv)
    q, _, _ = wb.configurations(p, yaw, feet, roll)
    assert np.abs(wb._last_roll["left"]).max() < ROLL_TOL and wb._last_ok["left"].all()
    assert np.abs(wb.com_of(q) - com).max() < 1e-6
    assert np.all(np.abs(roll) <= ROLL_MAX) and abs(roll[-1]) > 0.05  # it rolled, the more the further
    # independent: the stance sole through pinocchio's FK of the whole robot is flat and in place
    data = no_roll.new_data()
    leg = no_roll.humanoid.legs["left"]
    for i in (0, n - 1):
        pin.framesForwardKinematics(no_roll.model, data, q[i])
        T = data.oMf[no_roll.frame_id(leg.foot_frame)]
        assert T.homogeneous == pytest.approx(feet["left"][i], abs=1e-6)


def test_a_double_support_a_hip_width_apart_fails_once_with_the_reason(no_roll: Any) -> None:
    from passo.pipeline import walk_footsteps

    data = no_roll.new_data()  # the standing pose's soles lie under the hips
    pin.framesForwardKinematics(no_roll.model, data, no_roll.q_standing)
    y = [data.oMf[no_roll.frame_id(no_roll.humanoid.legs[s].foot_frame)].translation[1] for s in ("left", "right")]
    sep = y[0] - y[1]
    assert sep > no_roll.humanoid.foot_separation + 1e-3  # which is why it walks narrower
    steps = [{"side": "right", "x": 0.0, "y": -sep / 2, "yaw": 0.0}, {"side": "left", "x": 0.0, "y": sep / 2, "yaw": 0.0},
             {"side": "right", "x": 0.1, "y": -sep / 2, "yaw": 0.0}, {"side": "left", "x": 0.1, "y": sep / 2, "yaw": 0.0}]
    with pytest.raises(StepUnreachable) as e:
        walk_footsteps(no_roll, steps, WalkingParams())
    text = str(e.value)
    assert e.value.cause == "foot_roll" and "\n" not in text
    assert "no ankle roll" in text and "a lower CoM cannot help" in text and "lower walking.com_height" not in text


@pytest.mark.slow
def test_a_straight_walk_at_its_own_separation_keeps_the_multibody_zmp_in(no_roll: Any) -> None:
    """Soles ``foot_separation`` apart (narrower than the hips): the pelvis turns and rolls in
    double support, rolls about the stance hip in single support, and the walk passes the
    multibody ZMP check within the joint limits with every contact sole flat; in MuJoCo it
    stays up and ends where it was planned to."""
    from passo.pipeline import walk_footsteps
    from passo.walking.timeline import RIGHT

    half = no_roll.humanoid.foot_separation / 2
    y = {"left": half, "right": -half}
    steps = [{"side": "right", "x": 0.0, "y": -half, "yaw": 0.0}, {"side": "left", "x": 0.0, "y": half, "yaw": 0.0}]
    for k in range(6):
        side = ("right", "left")[k % 2]
        steps.append({"side": side, "x": 0.12 * (k + 1), "y": y[side], "yaw": 0.0})
    steps.append({"side": "right", "x": 0.72, "y": -half, "yaw": 0.0})
    out = walk_footsteps(no_roll, steps, WalkingParams())
    assert out.zmp.ok and out.zmp.min_margin >= out.params.check_margin, out.zmp.to_json()
    assert out.limits.ok, out.limits.to_json()
    plan, q = out.plan, out.body.q
    data = no_roll.new_data()
    rolled = 0.0
    for side, bit in (("left", LEFT), ("right", RIGHT)):
        leg = no_roll.humanoid.legs[side]
        for i in np.flatnonzero(plan.support & bit)[::10]:
            pin.framesForwardKinematics(no_roll.model, data, q[i])
            T = data.oMf[no_roll.frame_id(leg.foot_frame)] * leg.T_foot_sole
            assert np.linalg.norm(pin.log3(pin.rpy.rpyToMatrix(0.0, 0.0, plan.feet[side][i, 3]).T @ T.rotation)) < 1e-4
            assert np.linalg.norm(T.translation - plan.feet[side][i, :3]) < 1e-4
            rolled = max(rolled, abs(pin.rpy.matrixToRpy(data.oMf[no_roll.frame_id(no_roll.humanoid.pelvis)].rotation)[0]))
    assert rolled > 0.05  # the pelvis did roll for the legs
    from passo.simulation import SimulationParams, simulate_trajectory

    res, _ = simulate_trajectory(no_roll, out.body.trajectory, SimulationParams(stabilizer="dcm"),
                                 com_zmp={"time": plan.time, "com": plan.com, "zmp": plan.zmp},
                                 phases=list(plan.phases), planned_final_stance=np.array([0.72, 0.0]))
    assert not res.fell and res.goal_error_m < 0.05
