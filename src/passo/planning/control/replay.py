"""Open-loop replay of a control plan and its verification.

:func:`replay` applies the plan's controls, each for its duration, from the start state:
for a MuJoCo propagator on one ``MjData`` stepped by ``mj_step`` (as ``passo simulate`` steps
its model: one simulation from start to end, nothing reset between controls), otherwise
through the propagator. :func:`verify_plan` checks what a plan promises on the replayed
states: within the position and velocity limits at every step (every MuJoCo step), valid
(collision-free) at every propagated step, inside the goal region at the end, controls within
their bounds, and the same states as the planner's.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from passo.planning.control.mujoco_propagator import _FULL, MuJoCoPropagator
from passo.planning.control.problem import ControlProblem
from passo.planning.control.propagator import StatePropagator
from passo.planning.control.result import ControlPlanResult
from passo.planning.validity import ValidityFn


@dataclass
class Replay:
    """Replayed states: ``steps (T, dim)`` after each propagation step, ``fine (F, dim)`` after
    each integrator step (MuJoCo's; the same as ``steps`` for an ODE), ``knots (K, dim)`` at
    the end of each control."""

    steps: np.ndarray
    fine: np.ndarray
    knots: np.ndarray


def replay(propagator: StatePropagator, start: np.ndarray, controls: np.ndarray,
           durations: np.ndarray) -> Replay:
    """The plan applied open loop from ``start``."""
    x = np.asarray(start, float)
    if isinstance(propagator, MuJoCoPropagator) and propagator.kind == "torque":
        return _replay_mujoco(propagator, x, controls, durations)
    steps, fine, knots = [], [], [x]
    for u, n in zip(np.asarray(controls, float), np.asarray(durations, int)):
        traj = propagator.propagate(x[None], u[None], int(n))[0]
        f = getattr(propagator, "fine", None)
        fine.append(f[0] if f is not None else traj)
        steps.append(traj)
        x = traj[-1]
        knots.append(x)
    return Replay(np.concatenate(steps), np.concatenate(fine), np.array(knots))


def _replay_mujoco(p: MuJoCoPropagator, start: np.ndarray, controls: np.ndarray,
                   durations: np.ndarray) -> Replay:
    m = p.model
    d = mujoco.MjData(m)
    mujoco.mj_setState(m, d, p.to_mujoco(start)[0], _FULL)
    buf = np.empty(p.nstate)
    fine, knots = [], [start]
    for u, n in zip(np.asarray(controls, float), np.asarray(durations, int)):
        d.ctrl[:] = u
        for _ in range(int(n) * p.substeps):
            mujoco.mj_step(m, d)
            mujoco.mj_getState(m, d, buf, _FULL)
            fine.append(p.from_mujoco(buf))
        knots.append(p.space.wrap(fine[-1].copy()))
    f = p.space.wrap(np.array(fine))
    return Replay(f[p.substeps - 1 :: p.substeps], f, np.array(knots))


@dataclass
class PlanCheck:
    """What :func:`verify_plan` found."""

    within_limits: bool
    collision_free: bool
    in_goal: bool
    controls_in_bounds: bool
    matches_plan: bool
    final_state: np.ndarray
    goal_distance: float

    @property
    def ok(self) -> bool:
        return (self.within_limits and self.collision_free and self.in_goal
                and self.controls_in_bounds and self.matches_plan)


def verify_plan(problem: ControlProblem, result: ControlPlanResult,
                collision_free: ValidityFn | None = None) -> PlanCheck:
    """Replay ``result`` from the problem's start and check it (``collision_free``: the check
    to use, default the problem's validity function)."""
    assert result.states is not None and result.controls is not None and result.durations is not None
    r = replay(problem.propagator, problem.start, result.controls, result.durations)
    sp = problem.space
    limits = bool(np.all(sp.satisfies_bounds(r.fine)) and np.all(np.isfinite(r.fine)))
    check = collision_free or problem.is_valid
    free = True if check is None else bool(np.all(np.asarray(check(r.steps), bool)))
    final = r.knots[-1]
    return PlanCheck(
        within_limits=limits, collision_free=free,
        in_goal=bool(problem.goal.satisfied(final)[0]),
        controls_in_bounds=bool(np.all(problem.control_space.satisfies_bounds(result.controls))),
        matches_plan=bool(np.allclose(r.knots, result.states, rtol=0, atol=1e-9)),
        final_state=final, goal_distance=float(problem.goal.distance(final)[0]))
