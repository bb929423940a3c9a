"""The built-in robots walk in MuJoCo: a straight walk from passo.walking stays up and lands on target.

The walk is built through the walking API of docs/interfaces.md (``generate`` and
``WholeBodyIK``) from a hand-made footstep list, so it checks the simulator on a real,
dynamically planned gait.
"""

from __future__ import annotations

import numpy as np
import pytest

from passo.footsteps import Footstep
from passo.robot import BUILTIN_ROBOTS, load_robot
from passo.simulation import SimulationParams, simulate_trajectory
from passo.walking import WalkingParams, generate
from passo.walking.whole_body import WholeBodyIK


def straight_walk(robot, n_steps: int = 6, length: float = 0.04):
    half = robot.humanoid.foot_separation / 2
    steps = [Footstep("left", 0.0, half, 0.0, 0.0), Footstep("right", 0.0, -half, 0.0, 0.0)]
    x = 0.0
    for k in range(n_steps):
        x += length
        side = ("left", "right")[k % 2]
        steps.append(Footstep(side, x, half if side == "left" else -half, 0.0, 0.0))
    last = "right" if steps[-1].side == "left" else "left"
    steps.append(Footstep(last, x, half if last == "left" else -half, 0.0, 0.0))
    params = WalkingParams()
    wb = WholeBodyIK(robot, params)
    plan = generate(steps, robot.humanoid, params, com_height=wb.default_com_height())
    traj = wb.solve(plan).trajectory
    return traj, plan, np.array([x, 0.0])


@pytest.mark.parametrize("name", sorted(BUILTIN_ROBOTS))
def test_builtin_robot_walks_straight_and_lands_on_target(name: str) -> None:
    robot = load_robot(name)
    traj, plan, goal = straight_walk(robot)
    res, _ = simulate_trajectory(robot, traj, SimulationParams(keyframes=0),
                                 com_zmp={"time": plan.time, "com": plan.com, "zmp": plan.zmp},
                                 phases=plan.phases, planned_final_stance=goal)
    assert not res.fell
    assert res.goal_error_m < 0.05
    assert res.final_base[0] > 0.8 * goal[0]  # it really went forward
    assert res.cop_zmp_rms_m < 0.03
    assert max(res.foot_slip_m.values()) < 0.01
