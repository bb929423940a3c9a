"""The built-in robots walk in MuJoCo: a straight walk from passo.walking stays up and lands on target.

The walk (``passo.simulation.scenarios.straight_walk``) goes through the walking API of
docs/interfaces.md (``generate`` and ``WholeBodyIK``) from a hand-made footstep list, so it
checks the simulator on a real, dynamically planned gait.
"""

from __future__ import annotations

import pytest

from passo.robot import BUILTIN_ROBOTS, load_robot
from passo.simulation import SimulationParams, simulate_trajectory
from passo.simulation.scenarios import straight_walk


@pytest.mark.parametrize("name", sorted(BUILTIN_ROBOTS))
def test_builtin_robot_walks_straight_and_lands_on_target(name: str) -> None:
    robot = load_robot(name)
    walk = straight_walk(robot)
    goal = walk.final_stance
    res, _ = simulate_trajectory(robot, walk.trajectory, SimulationParams(keyframes=0), com_zmp=walk.com_zmp,
                                 phases=walk.phases, planned_final_stance=goal)
    assert not res.fell
    assert res.goal_error_m < 0.05
    assert res.final_base[0] > 0.8 * goal[0]  # it really went forward
    assert res.cop_zmp_rms_m < 0.03
    assert max(res.foot_slip_m.values()) < 0.01
