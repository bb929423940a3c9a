"""The kinodynamic problems (``passo bench --list`` shows them as ``kino_*``).

* ``kino_car`` (a): the second-order car around a wall (:mod:`passo.planning.control.car`).
* ``kino_arm_torque`` (b): passo-mini standing, its left shoulder pitch and elbow under
  gravity with motors of 0.07 and 0.03 N m — below the 0.08 N m that holding the straight arm
  level takes, and far below the ~0.10 N m the geometric plan's time-parameterized path asks
  for — from hanging to raised forward above the horizontal (within 0.35 rad, any velocity).
* ``kino_swing`` (c): the left shoulder pitch alone, a pendulum with a 0.05 N m motor, which
  quasi-statically lifts the arm 0.64 rad at most, to be raised to 1.4 rad (within 0.15 rad):
  only momentum gets it there.

The robot problems plan durations of 1 to 20 propagation steps of 0.02 s.
"""

from __future__ import annotations

import functools
from collections.abc import Callable
from typing import Any

from passo.planning.control.car import car_problem
from passo.planning.control.problem import ControlProblem

ARM_GROUP = "l_shoulder_pitch,l_elbow_pitch"
ARM_TORQUE = (0.07, 0.03)
ARM_START = (0.0, 0.0)
ARM_GOAL = (-1.6, -0.5)
ARM_TOLERANCE = 0.35

SWING_GROUP = "l_shoulder_pitch"
SWING_TORQUE = 0.05
SWING_START = (0.0,)
SWING_GOAL = (-1.4,)
SWING_TOLERANCE = 0.15

ROBOT_MAX_STEPS = 20


@functools.lru_cache(maxsize=4)
def limb_setup(robot: str, group: str, torque: tuple[float, ...], control: str = "torque") -> Any:
    """A cached :class:`KinodynamicLimbSetup` of a built-in robot standing at the origin."""
    from passo.planning.control.limb import KinodynamicLimbSetup
    from passo.robot import load_robot

    return KinodynamicLimbSetup(load_robot(robot), None, group, torque_limit=list(torque),
                                control=control)


def arm_torque_problem(robot: str = "passo-mini") -> ControlProblem:
    """Problem (b)."""
    ks = limb_setup(robot, ARM_GROUP, ARM_TORQUE)
    return ks.problem(ARM_START, ARM_GOAL, ARM_TOLERANCE, max_steps=ROBOT_MAX_STEPS,
                      name="kino_arm_torque")


def swing_problem(robot: str = "passo-mini") -> ControlProblem:
    """Problem (c)."""
    ks = limb_setup(robot, SWING_GROUP, (SWING_TORQUE,))
    return ks.problem(SWING_START, SWING_GOAL, SWING_TOLERANCE, max_steps=ROBOT_MAX_STEPS,
                      name="kino_swing")


def _car() -> ControlProblem:
    p = car_problem()
    p.name = "kino_car"
    return p


KINODYNAMIC_PROBLEMS: dict[str, Callable[[], ControlProblem]] = {
    "kino_car": _car,
    "kino_arm_torque": arm_torque_problem,
    "kino_swing": swing_problem,
}

KINODYNAMIC_DESCRIPTIONS = {
    "kino_car": "second-order car in SE(2) around a wall (RK4)",
    "kino_arm_torque": "passo-mini shoulder+elbow in MuJoCo, motors too weak to hold the arm level",
    "kino_swing": "passo-mini shoulder as a pendulum: the goal needs momentum (MuJoCo)",
}
