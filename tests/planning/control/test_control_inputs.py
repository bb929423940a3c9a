"""Bad inputs of the kinodynamic API: each a one-line PassoError saying what to fix."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import pytest

from passo.errors import PassoError
from passo.planning.control import (
    GoalRegion,
    ODEPropagator,
    PhaseSpace,
    RealVectorControlSpace,
    double_integrator,
)
from passo.planning.control.car import car_setup
from passo.planning.control.problem import ControlProblem
from passo.planning.spaces import RealVectorSpace


def _space() -> PhaseSpace:
    return PhaseSpace(RealVectorSpace([-1.0], [1.0]), 2.0)


def _controls() -> RealVectorControlSpace:
    return RealVectorControlSpace([-1.0], [1.0], "acceleration")


def _bound_lower_above_upper() -> None:
    RealVectorControlSpace([0.0, 1.0], [1.0, 0.5])


def _zero_step() -> None:
    ODEPropagator(_space(), _controls(), double_integrator(1), 0.0)


def _negative_step() -> None:
    ODEPropagator(_space(), _controls(), double_integrator(1), -0.1)


def _goal_tolerance_zero() -> None:
    GoalRegion(_space(), [0.5], 0.0)


def _goal_tolerance_negative() -> None:
    GoalRegion(_space(), [0.5], -1.0)


def _start_too_fast() -> None:
    sp = _space()
    prop = ODEPropagator(sp, _controls(), double_integrator(1), 0.1)
    ControlProblem(prop, None, [0.0, 3.0], GoalRegion(sp, [0.5], 0.1))


def _unknown_control_type() -> None:
    RealVectorControlSpace([-1.0], [1.0], "jerk")


def _car_start_too_fast() -> None:
    car_setup().problem([0.6, 0.6, 0.0, 5.0, 0.0], [3.4, 0.8, 0.0])


@pytest.mark.parametrize(("make", "words"), [
    (_bound_lower_above_upper, "lower 1 > upper 0.5"),
    (_zero_step, "propagation step must be > 0"),
    (_negative_step, "propagation step must be > 0"),
    (_goal_tolerance_zero, "goal tolerance must be > 0"),
    (_goal_tolerance_negative, "goal tolerance must be > 0"),
    (_start_too_fast, "exceeds its limit"),
    (_car_start_too_fast, "start velocity v = 5 exceeds its limit ±1"),
    (_unknown_control_type, "known: acceleration, torque, velocity"),
])
def test_bad_input_is_one_line_error(make: Callable[[], None], words: str) -> None:
    with pytest.raises(PassoError) as e:
        make()
    msg = str(e.value)
    assert words in msg and "\n" not in msg


def test_equal_bounds_are_a_fixed_control() -> None:
    cs = RealVectorControlSpace([0.5], [0.5])
    assert np.all(cs.sample_uniform(np.random.default_rng(0), 4) == 0.5)
