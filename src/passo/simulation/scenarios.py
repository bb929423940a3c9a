"""Trajectories that exercise the simulator: standing, leaning over (a fall), a straight walk.

They are what the tests, benchmarks and examples play when no walk directory is at hand.
Standing and leaning are written here directly; the straight walk goes through the walking
API (``passo.walking.generate`` and ``WholeBodyIK``) from a hand-made footstep list, so it is
a real, dynamically planned gait. No joint name is assumed: the ankle pitch joint is the leg
joint nearest the foot that turns the sole about the world y axis.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
import pinocchio as pin

from passo.errors import NotAHumanoid
from passo.trajectory import JointTrajectory


@dataclass
class PlannedWalk:
    """A trajectory with what the simulator compares it against.

    Attributes:
        trajectory: the joint trajectory.
        com_zmp: ``{"time", "com" (N, 3), "zmp" (N, 2)}`` of the plan.
        phases: support phases ``[{"t0", "t1", "support"}]``.
        final_stance: ``(2,)`` planned midpoint of the final feet [m].
    """

    trajectory: JointTrajectory
    com_zmp: dict[str, np.ndarray] | None
    phases: list[dict] | None
    final_stance: np.ndarray


def standing(robot: Any, duration: float, dt: float = 0.01) -> JointTrajectory:
    """Hold ``robot.q_standing`` for ``duration`` seconds."""
    q = robot.q_standing
    t = np.arange(0.0, duration + 1e-9, dt)
    return JointTrajectory(time=t, base=np.tile(q[:7], (len(t), 1)), joint_names=list(robot.joint_names),
                           positions=np.tile(q[7:], (len(t), 1)))


def ankle_pitch_joint(robot: Any, side: str) -> str:
    """The leg joint nearest the foot that turns the sole about the world y axis when standing.

    Raises:
        NotAHumanoid: no such joint in the leg.
    """
    model = robot.model
    data = model.createData()
    leg = robot.humanoid.legs[side]
    J = pin.computeFrameJacobian(model, data, robot.q_standing, model.getFrameId(leg.foot_frame),
                                 pin.LOCAL_WORLD_ALIGNED)
    for name in reversed(list(leg.joints)):
        axis = J[3:, model.joints[model.getJointId(name)].idx_v]
        if abs(axis[1]) > 0.9:
            return name
    raise NotAHumanoid(f"the {side} leg has no ankle pitch joint (none turns the foot about y)")


def leaning(robot: Any, angle: float, *, duration: float = 2.0, ramp: float = 1.0) -> JointTrajectory:
    """Stand, and pitch both ankles by ``angle`` [rad] over ``ramp`` seconds (the base plan stays put)."""
    traj = standing(robot, duration)
    r = np.clip(traj.time / max(ramp, 1e-9), 0.0, 1.0)
    for side in ("left", "right"):
        traj.positions[:, traj.joint_names.index(ankle_pitch_joint(robot, side))] += angle * r
    return traj


def straight_walk(robot: Any, *, n_steps: int = 6, step_length: float = 0.04,
                  walking_params: Any = None) -> PlannedWalk:
    """A straight walk of ``n_steps`` steps of ``step_length`` [m] along +x, then feet together."""
    from passo.footsteps import Footstep
    from passo.walking import WalkingParams, generate
    from passo.walking.whole_body import WholeBodyIK

    half = robot.humanoid.foot_separation / 2
    y = {"left": half, "right": -half}
    steps = [Footstep("left", 0.0, half, 0.0, 0.0), Footstep("right", 0.0, -half, 0.0, 0.0)]
    x = 0.0
    for k in range(n_steps):
        x += step_length
        side = ("left", "right")[k % 2]
        steps.append(Footstep(side, x, y[side], 0.0, 0.0))
    last = "right" if steps[-1].side == "left" else "left"
    steps.append(Footstep(last, x, y[last], 0.0, 0.0))
    params = walking_params or WalkingParams()
    wb = WholeBodyIK(robot, params)
    plan = generate(steps, robot.humanoid, params, com_height=wb.default_com_height())
    traj = wb.solve(plan).trajectory
    return PlannedWalk(trajectory=traj, com_zmp={"time": plan.time, "com": plan.com, "zmp": plan.zmp},
                       phases=list(plan.phases), final_stance=np.array([x, 0.0]))


def demo_walk(robot: Any, world_name: str = "room", *, first_solution: bool = False) -> tuple[PlannedWalk, Any]:
    """The walk ``passo demo`` makes on a built-in world's demo route, and the world.

    Goes through the pipeline's own stages (``plan_footsteps``, ``walk_footsteps``: footsteps,
    pattern, whole body, retiming). ``first_solution`` stops the anytime footstep search at its
    first solution, which makes the walk independent of the machine's speed.
    """
    from passo.pipeline import plan_footsteps, walk_footsteps
    from passo.walking import WalkingParams
    from passo.world import builtin_world_route, load_world

    world = load_world(world_name)
    floor_map = world.floor_map(resolution=0.02)
    start, goal = builtin_world_route(world_name)
    table = {"until_first_solution": True} if first_solution else {}
    footsteps = plan_footsteps(floor_map, robot, start, goal, table)
    outcome = walk_footsteps(robot, footsteps, WalkingParams(), floor_map=floor_map)
    plan = outcome.plan
    last = {side: np.asarray(f[:2], dtype=float) for side, f in zip(plan.sides, plan.footsteps, strict=True)}
    walk = PlannedWalk(trajectory=outcome.body.trajectory,
                       com_zmp={"time": plan.time, "com": plan.com, "zmp": plan.zmp},
                       phases=list(plan.phases), final_stance=0.5 * (last["left"] + last["right"]))
    return walk, world
