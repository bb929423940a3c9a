"""Problem (b): the geometric plan's timed path needs more torque than the motors have; the
control plan stays within the torque limits and, replayed in MuJoCo, reaches the goal."""

from __future__ import annotations

import numpy as np

from passo.planning.control import ControlProblem, make_control_planner
from passo.planning.control.problems import ARM_GOAL, ARM_START, ARM_TORQUE
from passo.planning.control.replay import replay, verify_plan
from passo.planning.limb import LimbOptions, plan_limb_motion
from passo.planning.problem import Termination


def test_geometric_plan_violates_torque_limits_control_plan_does_not(
        kino_problems: dict[str, ControlProblem]) -> None:
    p = kino_problems["kino_arm_torque"]
    ks = p.meta["setup"]
    limit = np.asarray(ARM_TORQUE)
    # the geometric plan, time-parameterized as passo's limb planner does it
    plan = plan_limb_motion(ks.limb, ARM_START, ARM_GOAL, LimbOptions(time_limit=5.0), rng=0)
    assert plan.trajectory is not None
    tr = plan.trajectory
    cols = [tr.joint_names.index(j) for j in ks.joint_names]
    tau = ks.required_torques(tr.time, tr.positions[:, cols])
    assert np.any(np.abs(tau).max(axis=0) > 1.2 * limit), np.abs(tau).max(axis=0)
    # holding the straight arm level is already beyond the shoulder's motor
    hold = ks.required_torques(np.array([0.0, 1.0, 2.0]), np.tile([-np.pi / 2, 0.0], (3, 1)))
    assert abs(hold[1, 0]) > limit[0]
    # the control plan: torques within the limits at every step, the goal reached by momentum
    r = make_control_planner("RRT", rng=0).solve(p, Termination(30.0))
    assert r.solved and r.controls is not None and r.durations is not None
    assert np.all(np.abs(r.controls) <= limit + 1e-12)
    check = verify_plan(p, r, ks.collision_free_exact)
    assert check.ok
    rep = replay(p.propagator, p.start, r.controls, r.durations)
    assert np.any(np.abs(rep.fine[:, 2]) > 1.0)  # it swings: the shoulder moves fast
