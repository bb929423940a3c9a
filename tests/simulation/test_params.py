"""SimulationParams: the scenario's [simulation] table, validated."""

from __future__ import annotations

import pytest

from passo.errors import ScenarioError
from passo.simulation import JointGains, SimulationParams


def test_defaults_are_valid_and_round_trip() -> None:
    p = SimulationParams()
    assert SimulationParams.from_dict(p.to_dict()) == p


def test_unknown_key_names_it_and_the_known_ones() -> None:
    with pytest.raises(ScenarioError, match=r"stabiliser.*known keys:.*stabilizer"):
        SimulationParams.from_dict({"stabiliser": "dcm"})


@pytest.mark.parametrize("table", [
    {"stabilizer": "lqr"}, {"feedforward": "maybe"}, {"timestep": 0.05}, {"timestep": -1.0},
    {"kp": float("nan")}, {"solref": [0.001, 1.0]}, {"fall_height_fraction": 1.5},
    {"joints": {"knee": {"kp": 1.0, "ki": 2.0}}}, {"joints": {"knee": {"kp": -1.0}}},
    {"scale_gains": "yes"}, {"render": 1},
])
def test_bad_values_raise_scenario_error(table: dict) -> None:
    with pytest.raises(ScenarioError):
        SimulationParams.from_dict(table)


def test_per_joint_overrides_win_over_defaults_and_urdf_effort() -> None:
    p = SimulationParams.from_dict({"kp": 3.0, "kd": 0.1, "joints": {"knee": {"kp": 9.0, "effort": 0.5}}})
    assert isinstance(p.joints["knee"], JointGains)
    assert p.gains_for("knee", 2.0) == (9.0, 0.1, 0.5)
    assert p.gains_for("hip", 2.0) == (3.0, 0.1, 2.0)
    assert SimulationParams(torque_limit=1.0).gains_for("hip", 2.0)[2] == 1.0


def test_joint_without_any_torque_limit_is_an_error() -> None:
    with pytest.raises(ScenarioError, match="torque limit"):
        SimulationParams().gains_for("hip", 0.0)


def test_default_gains_scale_with_the_weight_torque_only_above_the_reference() -> None:
    from passo.simulation.params import GAIN_REFERENCE_NM

    p = SimulationParams(joints={"knee": {"kp": 5.0}})
    assert p.gain_scale(0.5 * GAIN_REFERENCE_NM) == 1.0  # the built-in robots' servos as tuned
    s = p.gain_scale(100.0 * GAIN_REFERENCE_NM)
    assert s == pytest.approx(100.0)
    assert p.gains_for("hip", 10.0, s)[:2] == pytest.approx((100.0 * p.kp, 100.0 * p.kd))
    assert p.gains_for("knee", 10.0, s)[0] == 5.0  # an override is the user's number
    assert SimulationParams(scale_gains=False).gain_scale(1e4) == 1.0
