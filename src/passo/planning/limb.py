"""Limb motions of a humanoid: plan joint groups with the rest of the robot fixed in its stance.

:class:`LimbSetup` (build apart from solve) holds the robot standing at a floor pose, the
planned group(s) as a :class:`~passo.planning.spaces.joint_group.JointGroupSpace`, and two
validity functions over group states: the batched conservative sphere check
(:class:`passo.collision.SphereCollisionChecker`, many states per call) and the exact one
(:class:`passo.collision.RobotCollisionChecker`: coal, self-collision under the matrix and the
world octree). :func:`plan_limb_motion` plans with the sphere check (passo's default), simplifies,
re-checks the final path exactly at a 2× finer resolution (replanning with the exact check if
it fails) and time-parameterizes it into a :class:`~passo.trajectory.JointTrajectory`.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from passo.errors import (
    GoalInCollision,
    InvalidArgument,
    OutOfBounds,
    StartInCollision,
    UnknownName,
)
from passo.planning.path import simplify, time_parameterize, to_joint_trajectory
from passo.planning.path.joint_limits import load_joint_limits
from passo.planning.planner import make_planner, planner_class
from passo.planning.problem import MotionProblem, Termination
from passo.planning.result import PlannerStatus, PlanResult
from passo.planning.spaces.joint_group import JointGroupSpace
from passo.planning.validity import MotionValidator
from passo.trajectory import JointTrajectory

VALIDITY_MODES = ("spheres", "exact")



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


def group_joints(robot: Any, group: str) -> list[str]:
    """The joints of ``group`` — a planning group name, several joined by ``+`` or ``,``."""
    from passo.robot.srdf import planning_groups

    groups = planning_groups(robot)
    joints: list[str] = []
    for g in (s.strip() for s in group.replace("+", ",").split(",")):
        if g not in groups:
            raise UnknownName("group", g, groups)
        joints += [j for j in groups[g].joints if j not in joints]
    if not joints:
        raise InvalidArgument(f"group {group!r} has no joints")
    return joints


def group_space(robot: Any, joint_names: Sequence[str]) -> JointGroupSpace:
    """The joint space of ``joint_names`` with the robot's limits (continuous joints wrap)."""
    ji = [robot.joint_names.index(j) for j in joint_names]
    cont = [robot.joint_types.get(j) == "continuous" for j in joint_names]
    return JointGroupSpace(joint_names, robot.lower[ji], robot.upper[ji], cont)


def check_group_values(space: JointGroupSpace, values: Sequence[float] | np.ndarray,
                       what: str) -> np.ndarray:
    """``values`` as a state of ``space``; raises on a wrong count or values outside limits."""
    x = np.asarray(values, float).reshape(-1)
    k = space.dim
    if x.shape != (k,):
        raise InvalidArgument(
            f"{what} needs {k} joint values ({', '.join(space.joint_names)}), got {x.size}"
        )
    if not bool(space.satisfies_bounds(x)):
        bad = [f"{j}={v:.3f} not in [{lo:.3f}, {hi:.3f}]"
               for j, v, lo, hi, c in zip(space.joint_names, x, space.low, space.high, space.continuous)
               if not c and not lo <= v <= hi]
        raise OutOfBounds(f"{what} is outside the joint limits: {'; '.join(bad)}")
    return x


def reduced_robot(robot: Any, joints: Sequence[str], q_fixed: np.ndarray) -> Any:
    """The robot with every joint but ``joints`` (and the floating base) locked at
    ``q_fixed``: pinocchio's ``buildReducedModel``; its configuration is the group state."""
    from types import SimpleNamespace

    import pinocchio as pin

    model = robot.model
    keep = {model.getJointId(j) for j in joints}
    lock = [j for j in range(1, model.njoints) if j not in keep]
    rm, rg = pin.buildReducedModel(model, robot.collision_model, lock, q_fixed)
    return SimpleNamespace(model=rm, collision_model=rg, self_collision_matrix=None,
                           name=getattr(robot, "name", "robot"))


def moving_links(robot: Any, joints: Sequence[str]) -> set[str]:
    """The links that move when any of ``joints`` moves (those below them in the tree)."""
    model = robot.model
    ids = {model.getJointId(j) for j in joints}
    out = set()
    for f in model.frames:
        if ids & set(model.supports[f.parentJoint]):
            out.add(f.name)
    return out


def planning_acm(robot: Any, acm: Any, joints: Sequence[str]) -> list[tuple[str, str]]:
    """The matrix's disabled pairs plus every pair of links that both stay still."""
    from passo.collision.acm import disabled_link_pairs

    disabled = {tuple(sorted(p)) for p in disabled_link_pairs(acm, robot.model, robot.collision_model)}
    moving = moving_links(robot, joints)
    links = sorted(set(robot.geometry_link()))
    still = [lk for lk in links if lk not in moving]
    for i, a in enumerate(still):
        for b in still[i + 1 :]:
            disabled.add((a, b))
    return sorted(p for p in disabled if len(p) == 2)  # type: ignore[misc]


class LimbSetup:
    """A robot standing at ``base_pose`` in ``world``, ready to plan ``group``.

    Args:
        robot: a :class:`passo.robot.Robot`.
        world: a :class:`passo.world.World`, a :class:`passo.collision.WorldGeometry` or ``None``.
        group: planning group(s), e.g. ``"left_arm"`` or ``"left_arm+head"``.
        base_pose: ``(x, y, yaw)`` stance on the floor.
        fixed: values of other joints (default: the standing configuration).
        acm: allowed-collision matrix (default: the robot's computed matrix).
        floor_z: world voxels with centres below this height are the floor, not obstacles.
        margin: clearance [m] the planning checks demand of the exact geometry, so that the
            motions between checked states are collision-free too (the final path is
            re-checked exactly with no margin at a 2× finer resolution).
        sphere_min_batch: calls with fewer states than this go to the exact check directly:
            the sphere check has a fixed cost per call (about a millisecond), the exact one a
            cost per state, so very small batches are cheaper exactly (a constant, not a
            timing, so that the same seed gives the same path).
    """

    def __init__(
        self,
        robot: Any,
        world: Any,
        group: str,
        *,
        base_pose: Sequence[float] = (0.0, 0.0, 0.0),
        fixed: Mapping[str, float] | None = None,
        acm: Any = None,
        floor_z: float | None = 0.0,
        margin: float = 0.005,
        sphere_min_batch: int = 32,
    ) -> None:
        from passo.collision import RobotCollisionChecker, SphereCollisionChecker

        self.robot = robot
        self.group = group
        self.joint_names = group_joints(robot, group)
        self.base_pose = [float(v) for v in base_pose]
        self.q_fixed = robot.q_from(self.base_pose, dict(fixed) if fixed else None)
        self.q_index = np.array([robot.joint_q_index(j) for j in self.joint_names])
        ji = [robot.joint_names.index(j) for j in self.joint_names]
        self.space = group_space(robot, self.joint_names)
        vel = np.asarray(robot.velocity_limit, float)[ji]
        self.velocity_limit = np.where(np.isfinite(vel) & (vel > 0), vel, np.nan)
        self.acm = acm if acm is not None else robot.self_collision_matrix()
        # start and goal are checked with the full matrix; while the group moves, pairs of
        # links that all stay still cannot change, so the planning checks skip them
        self.full = RobotCollisionChecker(robot, world, self.acm, floor_z=floor_z)
        self.plan_acm = planning_acm(robot, self.acm, self.joint_names)
        self.exact = RobotCollisionChecker(robot, world, self.plan_acm, floor_z=floor_z)
        self.margin = float(margin)
        self.sphere_min_batch = int(sphere_min_batch)
        self.exact_margin = (
            RobotCollisionChecker(robot, world, self.plan_acm, floor_z=floor_z,
                                  security_margin=margin)
            if margin > 0 else self.exact
        )
        # the batched check works on the robot reduced to the group: every other joint (and
        # the floating base) locked at its stance value, so its forward kinematics and the
        # per-call cost shrink to the group's; the distance field covers what it can reach
        reach = float(getattr(robot.humanoid, "height", 2.0) or 2.0) * 1.2
        p = self.q_fixed[:3]
        self.reduced = reduced_robot(robot, self.joint_names, self.q_fixed)
        self.spheres = SphereCollisionChecker(self.reduced, world, self.plan_acm, floor_z=floor_z,
                                              region=(p - reach, p + reach))

    # --- configurations ----------------------------------------------------------------------

    def to_q(self, states: np.ndarray) -> np.ndarray:
        """Full configurations ``(N, nq)`` for group states ``(N, k)``."""
        s = np.atleast_2d(states)
        q = np.repeat(self.q_fixed[None], len(s), axis=0)
        q[:, self.q_index] = s
        return q

    def group_state(self, q: np.ndarray) -> np.ndarray:
        """The group's joint values of a full configuration."""
        return np.asarray(q, float)[self.q_index]

    def fixed_joints(self) -> dict[str, float]:
        """Every actuated joint outside the group, at its fixed value."""
        return {
            j: float(self.q_fixed[self.robot.joint_q_index(j)])
            for j in self.robot.joint_names
            if j not in self.joint_names
        }

    # --- validity ---------------------------------------------------------------------------

    def valid_spheres(self, states: np.ndarray) -> np.ndarray:
        """passo's planning check: the batched sphere check, and the exact check (with the
        margin) only for the states the spheres flag. Spheres cover the links, so a state they
        call free is free; the flagged ones may be false alarms, which the exact check settles."""
        x = np.atleast_2d(states)
        q = self.to_q(x)
        if len(q) < self.sphere_min_batch:
            return np.fromiter((self.exact_margin.is_free(c) for c in q), dtype=bool, count=len(q))
        free = ~self.spheres.check_batch(x)
        for i in np.nonzero(~free)[0]:
            free[i] = self.exact_margin.is_free(q[i])
        return free

    def valid_exact_one(self, state: np.ndarray) -> bool:
        """Exact check (with the planning margin) of one group state."""
        return bool(self.exact_margin.is_free(self.to_q(state)[0]))

    def valid_exact(self, states: np.ndarray) -> np.ndarray:
        """Exact check with the planning margin, one configuration at a time (coal)."""
        q = self.to_q(states)
        return np.fromiter((self.exact_margin.is_free(x) for x in q), dtype=bool, count=len(q))

    def valid_exact_no_margin(self, states: np.ndarray) -> np.ndarray:
        """Exact check without margin (the final re-check)."""
        q = self.to_q(states)
        return np.fromiter((self.exact.is_free(x) for x in q), dtype=bool, count=len(q))

    def validity(self, mode: str) -> Any:
        if mode not in VALIDITY_MODES:
            raise UnknownName("validity mode", mode, VALIDITY_MODES)
        return self.valid_spheres if mode == "spheres" else self.valid_exact

    def problem(self, start: Sequence[float] | np.ndarray, goal: Sequence[float] | np.ndarray,
                mode: str = "spheres") -> MotionProblem:
        """The :class:`MotionProblem`; raises when start or goal is outside the limits or collides."""
        s = check_group_values(self.space, start, "start")
        g = check_group_values(self.space, goal, "goal")
        for what, x, err in (("start", s, StartInCollision), ("goal", g, GoalInCollision)):
            rep = self.full.check(self.to_q(x)[0])
            if rep.in_collision:
                raise err(f"{what} configuration of {self.group}", [f"{a}-{b}" for a, b in rep.pairs])
        if not np.all(self.valid_exact(np.stack([s, g]))):
            raise StartInCollision(
                f"start or goal of {self.group} is closer than the planning margin "
                f"({self.margin} m) to an obstacle or another link",
            ) if not self.valid_exact(s[None])[0] else GoalInCollision(
                f"goal of {self.group} is closer than the planning margin ({self.margin} m) "
                "to an obstacle or another link"
            )
        return MotionProblem(self.space, self.validity(mode), s, g, cost_threshold=np.inf,
                             name=f"{self.robot.name}:{self.group}")


@dataclass
class LimbPlan:
    """A planned limb motion.

    Attributes:
        setup: the :class:`LimbSetup`; result: the planner's :class:`PlanResult`;
        path: the final (simplified) path ``(K, k)`` or ``None``; exact_valid: the final path
        passed the exact re-check; trajectory: the timed :class:`JointTrajectory` or ``None``;
        time_s: total time (planning, simplification, re-check) [s].
    """

    setup: LimbSetup
    result: PlanResult
    path: np.ndarray | None
    exact_valid: bool
    trajectory: JointTrajectory | None
    time_s: float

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
    """The exact check of every state of ``path`` at ``resolution`` (fraction of the extent)."""
    v = MotionValidator(setup.space, setup.valid_exact_no_margin, resolution=resolution)
    return v.path_valid(path)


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
    problem = setup.problem(start, goal, mode)
    result = make_planner(o.planner, rng=gen).solve(problem, Termination(o.time_limit))
    path, ok = None, False
    for attempt in range(2):
        if result.path is None or result.status is not PlannerStatus.EXACT:
            break
        v = MotionValidator(setup.space, problem.is_valid, resolution=problem.resolution)
        path = simplify(result.path, v, gen) if o.simplify else result.path
        ok = exact_recheck(setup, path, problem.resolution / 2)
        if ok or attempt == 1 or mode == "exact":
            break
        # the sphere-planned path failed the exact re-check: plan again with the exact check
        mode = "exact"
        problem = setup.problem(start, goal, mode)
        left = max(1e-3, o.time_limit - (time.perf_counter() - t0))
        result = make_planner(o.planner, rng=gen).solve(problem, Termination(left))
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
    return LimbPlan(setup, result, path if ok else None, ok, traj, time.perf_counter() - t0)
