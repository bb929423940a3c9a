"""The set-up of a limb motion: a robot standing at a pose, one or more joint groups free.

:class:`LimbSetup` (build apart from solve) holds the robot standing at a floor pose, the
planned group(s) as a :class:`~passo.planning.spaces.joint_group.JointGroupSpace`, and the
validity functions over group states: the batched conservative sphere check
(:class:`passo.collision.SphereCollisionChecker`, on the robot reduced to the group with
pinocchio's ``buildReducedModel``) with the exact check for the states it flags, and the exact
one (:class:`passo.collision.RobotCollisionChecker`: coal, self-collision under the matrix and
the world octree). Pairs of links that all stay still while the group moves are skipped.
"""

from __future__ import annotations

import os
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from passo.errors import (
    GoalInCollision,
    InvalidArgument,
    OutOfBounds,
    StartInCollision,
    UnknownName,
)
from passo.planning.pair_grid import PairDistanceGrid
from passo.planning.problem import MotionProblem
from passo.planning.spaces.joint_group import JointGroupSpace

VALIDITY_MODES = ("spheres", "exact")

#: The limb's sphere model: spheres per geometry at most and grid cells along a mesh (finer
#: than :class:`~passo.collision.SphereModelOptions`' defaults: on Talos' mesh forearm against
#: its torso, 32 spheres instead of 12 halve the pairs the spheres send to coal — coal's test
#: is cheap, the Python around it is not — while the compiled sphere tests stay a small part).
LIMB_MAX_SPHERES = 32
LIMB_MESH_CELLS = 16

#: ``certificate_cache``'s default: :func:`default_cache_dir`, read when a set-up is made.
DEFAULT_CACHE = "<default>"


def default_cache_dir() -> str | None:
    """Where :class:`LimbSetup` keeps its pair certificates unless told otherwise.

    ``$PASSO_CACHE_DIR`` if set (empty: nowhere), else ``$XDG_CACHE_HOME/passo`` or
    ``~/.cache/passo`` — like numba's cache, a set-up of the same robot, group and sphere
    model then reads its certificates (seconds of coal on a mesh humanoid) instead of
    tabulating them again.
    """
    env = os.environ.get("PASSO_CACHE_DIR")
    if env is not None:
        return env or None
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return os.path.join(base, "passo")

#: States :attr:`LimbSetup.known_free` holds at most (then it starts again).
KNOWN_FREE_MAX = 200_000


def group_joints(robot: Any, group: str) -> list[str]:
    """The joints of ``group`` — planning group names or joint names of the robot, several
    joined by ``+`` or ``,`` (e.g. ``"left_arm"``, ``"left_arm+head"``, ``"j1,j2,j3,j4"``)."""
    from passo.robot.srdf import planning_groups

    groups = planning_groups(robot)
    joints: list[str] = []
    for g in (s.strip() for s in group.replace("+", ",").split(",")):
        if g in groups:
            joints += [j for j in groups[g].joints if j not in joints]
        elif g in robot.joint_names:
            joints += [g] if g not in joints else []
        else:
            raise UnknownName("group", g, groups)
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
    """The matrix's disabled pairs plus every pair of links whose relative pose cannot change
    while ``joints`` move: both links moved by the same joints of the group (both still, or
    both carried rigidly by the same group joint — e.g. a locked wrist and its hand). Such a
    pair keeps the contact state it has at the start, which the full exact check settles."""
    from passo.collision.acm import disabled_link_pairs

    disabled = {tuple(sorted(p)) for p in disabled_link_pairs(acm, robot.model, robot.collision_model)}
    model = robot.model
    ids = {model.getJointId(j) for j in joints}
    movers = {f.name: frozenset(ids & set(model.supports[f.parentJoint])) for f in model.frames}
    links = sorted(set(robot.geometry_link()))
    for i, a in enumerate(links):
        for b in links[i + 1 :]:
            if movers.get(a) == movers.get(b):
                disabled.add((a, b))
    return sorted(p for p in disabled if len(p) == 2)  # type: ignore[misc]


def static_pairs_free(full: Any, q: np.ndarray, plan_acm: Sequence[tuple[str, str]],
                      moving: set[str]) -> bool:
    """True when the pairs of the exact checker ``full`` (the robot's whole matrix and the
    world) that no group joint moves are free at ``q``: its self pairs that ``plan_acm``
    disables (their relative pose cannot change) and its world pairs of links outside
    ``moving``. Those pairs are the same at every group state, so they are checked once, here
    (the other pairs deactivated for the call)."""
    from passo.collision.report import WORLD

    skip = {frozenset(p) for p in plan_acm}
    off = [k for k, (a, b) in enumerate(full._pair_links)
           if not (a not in moving if b == WORLD else frozenset((a, b)) in skip)]
    for k in off:
        full.geom_data.deactivateCollisionPair(k)
    try:
        return bool(full.is_free(q))
    finally:
        for k in off:
            full.geom_data.activateCollisionPair(k)


def group_region(model: Any, spheres: Any) -> tuple[np.ndarray, np.ndarray] | None:
    """A box [m] that the spheres of the robot reduced to a group (``model``, every joint a
    group joint; ``spheres`` its :class:`~passo.collision.SphereModel`) cannot leave: around
    the group's root joints, the sum of the joint-to-joint offsets along each chain plus the
    farthest sphere (centre offset + radius) on each joint. Rotations keep every offset's
    length, so this holds for revolute joints; ``None`` when a joint translates."""
    roots = [i for i in range(1, model.njoints) if int(model.parents[i]) == 0]
    if not all(model.joints[i].shortname().startswith("JointModelR") for i in range(1, model.njoints)):
        return None
    base = np.array([model.jointPlacements[r].translation for r in roots])
    centre = base.mean(axis=0)
    spread = float(np.max(np.linalg.norm(base - centre, axis=1)))
    reach = 0.0
    for j in np.unique(spheres.joint).tolist():
        chain = [int(k) for k in model.supports[j] if k != 0]
        if j == 0:
            continue
        arm = sum(float(np.linalg.norm(model.jointPlacements[k].translation)) for k in chain[1:])
        sel = spheres.joint == j
        far = float(np.max(np.linalg.norm(spheres.center_joint[sel], axis=1) + spheres.radius[sel]))
        reach = max(reach, arm + far)
    r = spread + reach + 0.05
    return centre - r, centre + r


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
            on the robot reduced to the group the sphere check's fixed cost per call is a few
            tenths of a millisecond, so by default every call goes through it (a constant,
            not a timing, so that the same seed gives the same path).
        certificate_cache: directory where the pair certificates are saved and looked up
            (:mod:`passo.planning.pair_grid_cache`, keyed by a hash of the reduced robot, its
            geometry, sphere model and margin); default: :func:`default_cache_dir`
            (``$PASSO_CACHE_DIR``, else ``~/.cache/passo``); ``None``: tabulated at every
            set-up. A cache that cannot be written is skipped, not an error.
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
        sphere_min_batch: int = 1,
        certificate_cache: str | os.PathLike[str] | None = DEFAULT_CACHE,
    ) -> None:
        import time

        from passo.collision import (
            RobotCollisionChecker,
            SphereCollisionChecker,
            SphereModel,
            SphereModelOptions,
        )

        t_wall, t_cpu = time.perf_counter(), time.process_time()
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
        #: the pairs no group joint moves (the matrix's pairs the planning checks skip, the
        #: still links against the world) are free at the stance: then a start or goal the
        #: planning check finds free is free under the full check too
        self.static_free = static_pairs_free(self.full, self.q_fixed, self.plan_acm,
                                             moving_links(robot, self.joint_names))
        self.exact = RobotCollisionChecker(robot, world, self.plan_acm, floor_z=floor_z)
        self.margin = float(margin)
        self.sphere_min_batch = int(sphere_min_batch)
        #: bytes of the group states :meth:`valid_spheres` found free (with the margin) since
        #: :meth:`forget` — the re-check of a planned path does not ask them again
        self.known_free: set[bytes] = set()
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
        # spheres grown by the margin, coal asked for the margin: the planning check demands
        # the clearance the exact one with the margin demands
        model = SphereModel.from_robot(self.reduced, SphereModelOptions(
            margin=self.margin, max_spheres=LIMB_MAX_SPHERES, mesh_cells=LIMB_MESH_CELLS))
        region = group_region(self.reduced.model, model) or (p - reach, p + reach)
        # links that stay still cannot meet the world while the group moves (the start is
        # checked exactly), so only the moving ones are tested against it
        moving = moving_links(robot, self.joint_names)
        # pairs whose relative pose depends on at most three group joints (a shoulder against
        # the torso): distances tabulated once, certificates instead of coal for most states
        disabled = {frozenset(p) for p in self.plan_acm}
        names = model.link_names
        candidates = [(a, b) for i, a in enumerate(names) for b in names[i + 1:]
                      if frozenset((a, b)) not in disabled]
        t_grid = time.perf_counter()
        self.pair_grid = PairDistanceGrid(self.reduced.model, self.reduced.collision_model, model,
                                          candidates, margin=self.margin,
                                          cache_dir=default_cache_dir() if certificate_cache == DEFAULT_CACHE
                                          else certificate_cache)
        t_grid = time.perf_counter() - t_grid
        sphere_acm = self.plan_acm + [tuple(p) for p in self.pair_grid.pairs]
        self.spheres = SphereCollisionChecker(self.reduced, world, sphere_acm, spheres=model,
                                              floor_z=floor_z, region=region,
                                              world_links=moving, refine_exact=True,
                                              refine_margin=self.margin)
        #: the set-up's cost (a one-off query pays it): wall and CPU seconds of this
        #: constructor, and the wall seconds of the pair certificates among them
        self.setup_time = {"wall_s": time.perf_counter() - t_wall,
                           "cpu_s": time.process_time() - t_cpu, "certificates_s": t_grid,
                           "certificates_from_cache": bool(self.pair_grid.from_cache)}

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

    def forget(self) -> None:
        """Empty :attr:`known_free` (each plan starts with it empty)."""
        self.known_free.clear()

    def check_batch_touching(self, states: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``(maybe, touching)`` of group states: the sphere check of every planning pair
        but the tabulated ones (:class:`~passo.planning.pair_grid.PairDistanceGrid`), and
        those through their distance certificates (coal where a certificate falls short).
        ``maybe`` False: free of every planning pair with the margin; ``touching``: found
        within the margin exactly (coal, a voxel or two boxes; the tabulated pairs are not asked
        about a state already found touching)."""
        maybe, touching = self.spheres.check_batch_touching(states)
        # coal found a tabulated pair within the margin; not asked where the spheres (coal or
        # a voxel) have already found two geometries touching
        rest = ~touching
        if rest.all():
            near = self.pair_grid.check(states)
        else:
            near = np.zeros(len(rest), dtype=bool)
            if rest.any():
                near[rest] = self.pair_grid.check(np.asarray(states)[rest])
        return maybe | near, touching | near

    def valid_spheres(self, states: np.ndarray) -> np.ndarray:
        """passo's planning check: the batched sphere check, and the exact check (with the
        margin) only for the states the spheres flag and do not find touching. Spheres cover
        the links, so a state they call free is free; the flagged ones may be false alarms,
        which the exact check settles; two geometries found within the margin of each other (coal on
        the pair, or two boxes) already fail the margin."""
        x = np.atleast_2d(np.asarray(states, dtype=float))
        if len(x) < self.sphere_min_batch:
            q = self.to_q(x)
            return np.fromiter((self.exact_margin.is_free(c) for c in q), dtype=bool, count=len(q))
        maybe, touching = self.check_batch_touching(x)
        free = ~maybe
        if self.margin >= self.spheres.touch_distance:  # touching fails the margin
            maybe &= ~touching
        for i in np.flatnonzero(maybe).tolist():
            free[i] = self.exact_margin.is_free(self.to_q(x[i])[0])
        if len(self.known_free) > KNOWN_FREE_MAX:
            self.known_free.clear()
        self.known_free.update(r.tobytes() for r in x[free])
        return free

    def valid_exact_one(self, state: np.ndarray) -> bool:
        """Exact check (with the planning margin) of one group state."""
        return bool(self.exact_margin.is_free(self.to_q(state)[0]))

    def valid_exact(self, states: np.ndarray) -> np.ndarray:
        """Exact check with the planning margin, one configuration at a time (coal)."""
        q = self.to_q(states)
        return np.fromiter((self.exact_margin.is_free(x) for x in q), dtype=bool, count=len(q))

    def valid_exact_no_margin(self, states: np.ndarray) -> np.ndarray:
        """Exact check without margin, every state through coal."""
        q = self.to_q(states)
        return np.fromiter((self.exact.is_free(x) for x in q), dtype=bool, count=len(q))

    def valid_recheck(self, states: np.ndarray) -> np.ndarray:
        """The exact check without margin, answered faster: a state the spheres call free is
        free under the exact check (they cover the geometry, and the pairs whose spheres
        overlap were settled by coal), so only the flagged states go through the whole exact
        check. States the planning check has already found free (:attr:`known_free`: free
        with the margin, by spheres, certificates or coal — exact answers) are not asked again.
        Same answer as :meth:`valid_exact_no_margin` for every state. When the pair
        certificates were read from the disk cache, nothing the planning check found is
        reused: every state goes through the exact check (the final answer never rests on a
        file)."""
        x = np.atleast_2d(np.asarray(states, dtype=float))
        if self.pair_grid.from_cache:
            return self.valid_exact_no_margin(x)
        free = np.fromiter((r.tobytes() in self.known_free for r in x), dtype=bool, count=len(x))
        ask = np.flatnonzero(~free)
        if len(ask):
            free[ask] = ~self.check_batch_touching(x[ask])[0]
        flagged = np.flatnonzero(~free)
        if len(flagged):
            free[flagged] = self.valid_exact_no_margin(x[flagged])
        return free

    def validity(self, mode: str) -> Any:
        if mode not in VALIDITY_MODES:
            raise UnknownName("validity mode", mode, VALIDITY_MODES)
        return self.valid_spheres if mode == "spheres" else self.valid_exact

    def problem(self, start: Sequence[float] | np.ndarray, goal: Sequence[float] | np.ndarray,
                mode: str = "spheres") -> MotionProblem:
        """The :class:`MotionProblem`; raises when start or goal is outside the limits or collides."""
        s = check_group_values(self.space, start, "start")
        g = check_group_values(self.space, goal, "goal")
        # the fast question: the pairs no group joint moves were free at set-up, and the
        # planning check (the others, with the margin: stricter than both checks below) finds
        # start and goal free; only otherwise the checks that name what is wrong
        # (not when the certificates came from the disk cache: the ends' answer rests on coal)
        if self.pair_grid.from_cache or not (
                self.static_free and bool(np.all(self.valid_spheres(np.stack([s, g]))))):
            self._check_ends(s, g)
        return MotionProblem(self.space, self.validity(mode), s, g, cost_threshold=np.inf,
                             name=f"{self.robot.name}:{self.group}")

    def _check_ends(self, s: np.ndarray, g: np.ndarray) -> None:
        """Raise when start or goal collides under the full check, or is within the margin."""
        for what, x, err in (("start", s, StartInCollision), ("goal", g, GoalInCollision)):
            q = self.to_q(x)[0]
            if self.full.is_free(q):  # the fast question; the report only to name the pairs
                continue
            rep = self.full.check(q)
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


