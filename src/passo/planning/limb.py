"""Limb motions of a humanoid: plan joint groups with the rest of the robot fixed in its stance.

The set-up (:class:`~passo.planning.limb_setup.LimbSetup`: robot at its stance, the group's
space, the batched sphere check and the exact check) lives in :mod:`passo.planning.limb_setup`;
this module holds the options and the chain. :func:`plan_limb_motion` plans with the sphere check (passo's default), simplifies,
re-checks the final path exactly at a 2× finer resolution (replanning with the exact check if
it fails) and time-parameterizes it into a :class:`~passo.trajectory.JointTrajectory`.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from passo.errors import (
    InvalidArgument,
    UnknownName,
)
from passo.planning.limb_setup import (
    VALIDITY_MODES,
    LimbSetup,
    check_group_values,
    group_joints,
    group_space,
    moving_links,
    planning_acm,
    reduced_robot,
)
from passo.planning.path import simplify, time_parameterize, to_joint_trajectory
from passo.planning.path.joint_limits import load_joint_limits
from passo.planning.planner import make_planner, planner_class
from passo.planning.problem import Termination
from passo.planning.result import PlannerStatus, PlanResult
from passo.planning.validity import MotionValidator
from passo.trajectory import JointTrajectory


@dataclass(frozen=True)
class LimbOptions:
    """How a limb motion is planned.

    Attributes:
        planner: OMPL name of the planner.
        time_limit: planning time [s].
        validity: ``"spheres"`` (batched, conservative; passo's default) or ``"exact"``.
        simplify: shortcut and reduce the path.
        acceleration_limit: joint acceleration limit [rad/s²] (URDFs carry none; MoveIt's
            joint_limits.yaml role).
        velocity_scale: fraction of the URDF velocity limits used.
        default_velocity: velocity limit [rad/s] for joints whose URDF gives none.
        dt: trajectory sampling period [s].
        joint_limits: a ``joint_limits.yaml`` (arm_navigation/MoveIt) whose velocity and
            acceleration limits replace the URDF's and ``acceleration_limit`` per joint.
    """

    planner: str = "RRTConnect"
    time_limit: float = 5.0
    validity: str = "spheres"
    simplify: bool = True
    acceleration_limit: float = 3.0
    velocity_scale: float = 1.0
    default_velocity: float = 1.0
    dt: float = 0.01
    joint_limits: str | None = None

    def __post_init__(self) -> None:
        planner_class(self.planner)
        Termination(self.time_limit)
        if self.validity not in VALIDITY_MODES:
            raise UnknownName("validity mode", self.validity, VALIDITY_MODES)
        for name in ("acceleration_limit", "velocity_scale", "default_velocity", "dt"):
            v = getattr(self, name)
            if not (np.isfinite(v) and v > 0):
                raise InvalidArgument(f"{name} must be a positive number, got {v}")


@dataclass
class LimbPlan:
    """A planned limb motion.

    Attributes:
        setup: the :class:`LimbSetup`; result: the planner's :class:`PlanResult`;
        path: the final (simplified) path ``(K, k)`` or ``None``; exact_valid: the final path
        passed the exact re-check; trajectory: the timed :class:`JointTrajectory` or ``None``;
        time_s: total time (planning, simplification, re-check, time parameterization) [s];
        path_time_s: the time to the re-checked path, before time parameterization [s] (what
        compares with an OMPL solve).
    """

    setup: LimbSetup
    result: PlanResult
    path: np.ndarray | None
    exact_valid: bool
    trajectory: JointTrajectory | None
    time_s: float
    path_time_s: float = 0.0

    @property
    def status(self) -> PlannerStatus:
        return self.result.status if self.exact_valid or self.path is None else PlannerStatus.TIMEOUT

    def to_dict(self) -> dict[str, Any]:
        """``path.json`` as DESIGN.md gives it."""
        st = self.setup
        return {
            "status": self.status.value,
            "planner": self.result.planner,
            "group": st.group,
            "joint_names": list(st.joint_names),
            "path": [] if self.path is None else np.round(self.path, 9).tolist(),
            "base_pose": list(st.base_pose),
            "fixed_joints": st.fixed_joints(),
            "time_s": float(self.time_s),
            "length": float(st.space.path_length(self.path)) if self.path is not None else 0.0,
        }


def exact_recheck(setup: LimbSetup, path: np.ndarray, resolution: float) -> bool:
    """The exact check (no margin) of every state of ``path`` at twice the planning
    ``resolution`` (fraction of the extent), in one batch: each motion cut into ``2·n``
    segments where planning cut it into ``n = ceil(d / (resolution · extent))`` — at least 2×
    finer, and every other state is then bit for bit one the planner checked (the recheck
    does not ask those again: :attr:`LimbSetup.known_free`). The answer is the exact check's
    for every state (:meth:`LimbSetup.valid_recheck`)."""
    sp = setup.space
    path = np.atleast_2d(np.asarray(path, dtype=float))
    if len(path) < 2:
        return bool(np.all(sp.satisfies_bounds(path) & setup.valid_recheck(path)))
    a, b = path[:-1], path[1:]
    n1 = np.maximum(1, np.ceil(sp.distance(a, b) / (resolution * sp.max_extent) - 1e-12))
    n = 2 * n1.astype(int)
    rows = np.repeat(np.arange(len(a)), n)
    j = np.concatenate([np.arange(1, k + 1) for k in n.tolist()])
    # (2i)/(2n₁) rounds to the same double as i/n₁: the planner's own interpolation parameter
    x = np.concatenate([path[:1], sp.interpolate(a[rows], b[rows], j / np.repeat(n, n))])
    return bool(np.all(sp.satisfies_bounds(x) & setup.valid_recheck(x)))


def plan_limb_motion(
    setup: LimbSetup,
    start: Sequence[float] | np.ndarray,
    goal: Sequence[float] | np.ndarray,
    options: LimbOptions | None = None,
    *,
    rng: np.random.Generator | int | None = None,
) -> LimbPlan:
    """Plan, simplify, re-check exactly and time-parameterize a limb motion."""
    import time

    o = options or LimbOptions()
    gen = rng if isinstance(rng, np.random.Generator) else np.random.default_rng(rng or 0)
    t0 = time.perf_counter()
    mode = o.validity
    setup.forget()
    problem = setup.problem(start, goal, mode)
    result = make_planner(o.planner, rng=gen).solve(problem, Termination(o.time_limit))
    path, ok = None, False
    for attempt in range(2):
        if result.path is None or result.status is not PlannerStatus.EXACT:
            break
        v = MotionValidator(setup.space, problem.is_valid, resolution=problem.resolution)
        path = simplify(result.path, v, gen) if o.simplify else result.path
        ok = exact_recheck(setup, path, problem.resolution)
        if ok or attempt == 1 or mode == "exact":
            break
        # the sphere-planned path failed the exact re-check: plan again with the exact check
        mode = "exact"
        problem = setup.problem(start, goal, mode)
        left = max(1e-3, o.time_limit - (time.perf_counter() - t0))
        result = make_planner(o.planner, rng=gen).solve(problem, Termination(left))
    t_path = time.perf_counter() - t0
    traj = None
    if path is not None and ok:
        vel = np.where(np.isnan(setup.velocity_limit), o.default_velocity, setup.velocity_limit)
        acc: np.ndarray | float = o.acceleration_limit
        if o.joint_limits is not None:
            vel, acc = load_joint_limits(o.joint_limits).arrays(
                setup.joint_names, vel, o.acceleration_limit)
        t, q = time_parameterize(path, vel * o.velocity_scale, acc, dt=o.dt,
                                 difference=setup.space.difference)
        traj = to_joint_trajectory(t, setup.space.enforce_bounds(q), setup.joint_names,
                                   base=setup.q_fixed[:7], fixed=setup.fixed_joints())
    return LimbPlan(setup, result, path if ok else None, ok, traj, time.perf_counter() - t0,
                    t_path)


__all__ = [
    "VALIDITY_MODES",
    "LimbOptions",
    "LimbPlan",
    "LimbSetup",
    "check_group_values",
    "exact_recheck",
    "group_joints",
    "group_space",
    "moving_links",
    "plan_limb_motion",
    "planning_acm",
    "reduced_robot",
]
