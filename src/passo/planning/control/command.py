"""``passo motion … --kinodynamic``: plan controls for a limb in MuJoCo, write path.json.

The limb set-up is :class:`~passo.planning.control.limb.KinodynamicLimbSetup`; the plan is
replayed open loop (:func:`~passo.planning.control.replay.verify_plan`, coal's exact check
without margin) before anything is written, and ``path.json`` says what the replay found.
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

import numpy as np


def kinodynamic_dict(setup: Any, problem: Any, result: Any, check: Any) -> dict[str, Any]:
    """``path.json`` of a kinodynamic limb plan (docs/planning_control.md)."""
    d = result.to_dict()
    limb = setup.limb
    has = result.states is not None
    d.update({
        "group": limb.group,
        "joint_names": list(setup.joint_names),
        "control": setup.control,
        "state_names": setup.space.names,
        "path": np.round(setup.space.q(result.states), 12).tolist() if has else [],
        "base_pose": list(limb.base_pose),
        "fixed_joints": limb.fixed_joints(),
        "length": float(limb.space.path_length(setup.space.q(result.states))) if has else 0.0,
        "control_bounds": [setup.control_space.low.tolist(), setup.control_space.high.tolist()],
        "velocity_limit": setup.space.velocity_limit.tolist(),
        "min_steps": problem.min_steps, "max_steps": problem.max_steps,
        "goal": problem.goal.to_dict(),
        "replay": None if check is None else {
            "in_goal": check.in_goal, "within_limits": check.within_limits,
            "collision_free": check.collision_free, "matches_plan": check.matches_plan,
            "goal_distance": check.goal_distance,
            "final_state": np.round(check.final_state, 12).tolist()},
    })
    return d


def check_kinodynamic_args(args: argparse.Namespace) -> None:
    """Raise the one-line error of a bad kinodynamic option of ``passo motion``."""
    from passo.commands._common import parse_floats
    from passo.errors import InvalidArgument
    from passo.planning.control.control_space import check_control_type
    from passo.planning.control.planner import control_planner_class
    from passo.planning.problem import Termination

    check_control_type(args.control)
    control_planner_class(args.planner or "SST")
    Termination(args.time_limit)
    tol = float(args.goal_tolerance)
    if not (np.isfinite(tol) and tol > 0):
        raise InvalidArgument(f"goal tolerance must be > 0, got {args.goal_tolerance}")
    if args.torque_limit:
        tau = np.asarray(parse_floats(args.torque_limit, None, "--torque-limit"), float)
        if not np.all(np.isfinite(tau) & (tau > 0)):
            raise InvalidArgument(f"torque limits must be positive numbers, got {args.torque_limit}")
    if args.max_steps < 1:
        raise InvalidArgument(f"--max-steps must be >= 1, got {args.max_steps}")


def run_kinodynamic(args: argparse.Namespace, robot: Any, world: Any, pose: Any,
                    start: list[float], goal: list[float]) -> int:
    """The kinodynamic branch of ``passo motion`` (inputs parsed and checked by the caller)."""
    from passo._io import write_json
    from passo.planning.control.limb import KinodynamicLimbSetup
    from passo.planning.control.planner import make_control_planner
    from passo.planning.control.plot import plot_control_plan
    from passo.planning.control.replay import replay, verify_plan
    from passo.planning.problem import Termination

    check_kinodynamic_args(args)
    planner = args.planner or "SST"
    term = Termination(args.time_limit)
    tol = float(args.goal_tolerance)
    torque: float | list[float] | None = None
    if args.torque_limit:
        from passo.commands._common import parse_floats

        values = list(parse_floats(args.torque_limit, None, "--torque-limit"))
        torque = values[0] if len(values) == 1 else values
    setup = KinodynamicLimbSetup(robot, world, args.group, base_pose=pose, control=args.control,
                                 torque_limit=torque)
    problem = setup.problem(start, goal, tol, max_steps=args.max_steps)
    problem.cost_threshold = np.inf if not args.optimize else 0.0
    result = make_control_planner(planner, rng=args.seed).solve(problem, term)
    check = None
    if result.states is not None:
        check = verify_plan(problem, result, setup.collision_free_exact)
    out = Path(args.output)
    if not args.no_png and result.controls is not None and result.durations is not None:
        rep = replay(problem.propagator, problem.start, result.controls, result.durations)
        plot_control_plan(problem, rep, result.controls, result.durations, out.with_suffix(".png"),
                          f"{result.planner} ({setup.control}) — {setup.limb.group}")
    write_json(out, kinodynamic_dict(setup, problem, result, check))
    ok = result.solved and check is not None and check.ok
    n = 0 if result.durations is None else len(result.durations)
    print(f"{result.status.value}: {n} controls, {result.duration:.2f} s of motion, replay "
          f"{'in the goal' if ok else 'NOT in the goal' if check else 'none'}, "
          f"{result.stats.time_s:.2f} s planning → {out}")
    return 0 if ok else 1
