"""The footstep planner: from two robot poses to a sequence of alternating footsteps.

Hornung, Dornbush, Likhachev & Bennewitz (2012), "Anytime search-based footstep planning with
suboptimality bounds": ARA* on a lattice of footholds with a footstep set, sole collision
checks on a distance map (Sprunk et al.'s recursive split), and heuristics from the Euclidean
distance or a 2D path. Defaults are the anchor's (``footstep_planner``'s planning_params:
backward search, ε₀ = 8, 7 s, path-cost heuristic, recursive check, 0.01 m cells, 64 angle
bins, step cost 0.05); ``heuristic="heading_lattice"`` is passo's admissible alternative (ARA*'s
ε bounds hold with it; see docs/footsteps.md for why it is not the default). 2D searches run in the compiled kernel
(:mod:`~passo.footsteps.compiled_search`), 3D ones in the Python loop of
:mod:`~passo.footsteps.ara_star`.

Replanning (:meth:`FootstepPlanner.replan`) keeps the lattice, the step tables and the
sole-check cache; when only the search's target stance moved (the start under the default
backward search) it resumes the previous search tree, AD*-style; the heuristic is kept whenever
its own target and the map are unchanged; after a map change it recomputes the sole distances,
the cache and the heuristic and searches afresh, so the new plan avoids what appeared.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from passo.errors import (
    GoalInCollision,
    InvalidArgument,
    OutOfBounds,
    StartInCollision,
    Unreachable,
)
from passo.footsteps.ara_star import DEFAULT_MAX_EXPANSIONS, ARAStarOptions, SearchResult, ara_star
from passo.footsteps.compiled_search import CompiledTree, compiled_ara_star, warm_up
from passo.footsteps.cut_bound import CutBound
from passo.footsteps.environment import FootstepGraph, Pose, foot_poses
from passo.footsteps.foot_spec import SIDES, FootSpec
from passo.footsteps.footstep_plan import Footstep, FootstepPlan, SolutionRecord
from passo.footsteps.footstep_set import FootstepSet, footstep_set_from_limits
from passo.footsteps.heading_bound import heading_factors
from passo.footsteps.heading_lattice import HeadingLattice, relaxed_edges
from passo.footsteps.heuristics import (
    HEURISTICS,
    STANCE_HEURISTICS,
    Heuristic,
    stance_factor,
    stance_offsets,
)
from passo.footsteps.lattice import Lattice, StepTable, wrap_angle
from passo.footsteps.slack_field import SlackField
from passo.footsteps.sole_check import COLLISION_MODES, SoleChecker
from passo.poses import pose2d
from passo.validate import NON_NEGATIVE, Range, check_fields, check_type

#: What each numeric field of :class:`FootstepPlannerParams` must be (:mod:`passo.validate`).
_RANGES = {
    "cell_size": Range(lo=1e-4, unit="m"), "heuristic_cell": Range(lo=0.0, lo_open=True, none_ok=True, unit="m"),
    "flat_tolerance": Range(lo=0.0, lo_open=True, unit="m"), "slack_cell": Range(lo=0.0, lo_open=True, unit="m"),
    "step_cost": NON_NEGATIVE, "turn_cost": NON_NEGATIVE, "clearance": Range(lo=0.0, unit="m"),
    "num_angle_bins": Range(lo=4, hi=4096, integer=True, even=True),
}


@dataclass(frozen=True)
class FootstepPlannerParams:
    """Footstep planner settings; defaults from the anchor (see the module docstring).

    Attributes:
        cell_size: Lattice cell [m].
        num_angle_bins: Heading bins.
        collision_check: ``"recursive"``, ``"circumcircle"`` or ``"incircle"``.
        heuristic: ``"path_cost"`` (default, the anchor's), ``"heading_lattice"`` (the
            stance-centre bound on the 2D path raised by the heading-lattice bound,
            :mod:`~passo.footsteps.heading_lattice`: admissible, the best ε within a second),
            ``"euclidean"``, ``"euclidean_step"``, ``"stance"``, ``"stance_path"`` or
            ``"stance_heading"`` (the stance-centre bounds, see :mod:`~passo.footsteps.heuristics`).
        cuts: With ``"heading_lattice"``, raise the bound through the path field's bottlenecks
            (doorways; :mod:`~passo.footsteps.cut_bound`), still admissible.
        slack: With the stance kinds on a 2D path grid (``"stance_path"``, ``"stance_heading"``,
            ``"heading_lattice"``), add the step slack every path must still spend — turns,
            side steps, the bend round a wall — from a Dijkstra on a coarse (cell, heading,
            side) abstraction (:mod:`~passo.footsteps.slack_field`); admissible and consistent.
        slack_cell: Coarse cell of that abstraction [m].
        heuristic_cell: Grid cell of the path-cost Dijkstra [m]; ``None``: the finest multiple
            of the map resolution with at most 250 000 cells.
        step_cost: Cost added per step [m-equivalent].
        turn_cost: Cost per radian of swing-foot turn.
        initial_epsilon, epsilon_decrease, final_epsilon: ARA* inflation schedule.
        time_limit: Wall-clock limit of the search [s], or ``None`` (default): none — the
            search stops on ``max_expansions``, so the plan does not depend on the machine.
        max_expansions: Work budget of the anytime search (states expanded over all its ε
            iterations; ``None``: unlimited).
        until_first_solution: Stop at the first solution (weighted A*).
        forward_search: Search from the start (default: backward, from the goal).
        three_d: Plan on the height map (flat soles, step up/down limits).
        flat_tolerance: 3D: largest height spread under a sole [m].
        clearance: Distance every sole keeps from obstacles [m], for a body or swing foot that
            reaches beyond the soles (0: the anchor's check of the sole alone).
    """

    cell_size: float = 0.01
    num_angle_bins: int = 64
    collision_check: str = "recursive"
    heuristic: str = "path_cost"
    heuristic_cell: float | None = None
    step_cost: float = 0.05
    turn_cost: float = 0.0
    initial_epsilon: float = 8.0
    epsilon_decrease: float = 0.2
    final_epsilon: float = 1.0
    time_limit: float | None = None
    until_first_solution: bool = False
    max_expansions: int | None = DEFAULT_MAX_EXPANSIONS
    forward_search: bool = False
    three_d: bool = False
    flat_tolerance: float = 0.01
    clearance: float = 0.0
    cuts: bool = False
    slack: bool = True
    slack_cell: float = 0.12

    def __post_init__(self) -> None:
        if self.collision_check not in COLLISION_MODES:
            raise InvalidArgument(f"collision_check must be one of {', '.join(COLLISION_MODES)}, "
                                  f"got {self.collision_check!r}")
        if self.heuristic not in HEURISTICS:
            raise InvalidArgument(f"heuristic must be one of {', '.join(HEURISTICS)}, got {self.heuristic!r}")
        check_fields(self, _RANGES)
        for name in ("until_first_solution", "forward_search", "three_d", "cuts", "slack"):
            check_type(getattr(self, name), name, bool, "true or false")
        if not isinstance(self.num_angle_bins, int):
            raise InvalidArgument(f"num_angle_bins must be an even integer, got {self.num_angle_bins!r}")
        self.search_options()  # validates the ARA* fields

    def search_options(self) -> ARAStarOptions:
        """The ARA* options these parameters imply."""
        return ARAStarOptions(self.initial_epsilon, self.epsilon_decrease, self.final_epsilon,
                              self.time_limit, self.until_first_solution, self.max_expansions)


class FootstepPlanner:
    """Plans footsteps on a floor map for one robot.

    Args:
        floor_map: A :class:`~passo.world.floor_map.FloorMap`.
        robot: A :class:`~passo.robot.HumanoidSpec` or a :class:`FootSpec`.
        params: Planner settings.
        footstep_set: Steps to use; default derived from the robot's step limits.

    Raises:
        Unreachable: A step of the footstep set lies outside the robot's limits.
        InvalidArgument: Bad parameters, or an empty footstep set.
    """

    def __init__(self, floor_map: Any, robot: Any, params: FootstepPlannerParams | None = None, *,
                 footstep_set: FootstepSet | None = None) -> None:
        self.params = params or FootstepPlannerParams()
        self.spec = robot if isinstance(robot, FootSpec) else FootSpec.from_humanoid(robot)
        self.footstep_set = (footstep_set or footstep_set_from_limits(self.spec)).validate(self.spec)
        p = self.params
        self.floor_map = floor_map
        self.lattice = Lattice.over_map(floor_map, p.cell_size, p.num_angle_bins)
        self.table = StepTable(self.lattice, self.spec, self.footstep_set,
                               step_cost_m=p.step_cost, turn_cost=p.turn_cost)
        self.checker = SoleChecker(floor_map, self.spec, mode=p.collision_check,
                                   flat_tolerance=p.flat_tolerance, clearance=p.clearance)
        self._heuristic_cache: dict[tuple[Any, ...], Heuristic] = {}
        self.last_graph: FootstepGraph | None = None
        self.last_result: SearchResult | None = None
        self._last_poses: tuple[Any, Any] | None = None
        self.last_build_time_s = 0.0
        self.last_resumed = False
        self._tree: Any = None
        self._tree_root: Any = None
        # 2D searches run in the compiled kernel (passo.footsteps.search_kernel); False: the
        # Python reference loop of passo.footsteps.ara_star (same graph, same results)
        self.compiled = True
        # compiled search: the slack field's Dijkstra in a thread, taken in before the last ε
        # (False: before the search starts, as the Python loop does — same expansions)
        self.slack_thread = True
        self._stance: Any = None
        if p.heuristic in STANCE_HEURISTICS:
            self._stance_factors()
        if not p.three_d:
            warm_up()

    # --- inputs ------------------------------------------------------------------------------

    def feet_of(self, pose: tuple[float, float, float], what: str) -> list[Pose]:
        """``[left, right]`` sole poses ``(x, y, yaw, z)`` of a robot pose, checked.

        Raises:
            OutOfBounds: a foot is off the map.
            StartInCollision / GoalInCollision: a foot's sole touches an obstacle (named).
        """
        feet = foot_poses(pose, self.spec.separation)
        xs = np.array([f[0] for f in feet])
        ys = np.array([f[1] for f in feet])
        yaws = np.array([f[2] for f in feet])
        inside = self.floor_map.in_bounds(np.stack([xs, ys], -1))
        lo, hi = self.floor_map.bounds
        for k, side in enumerate(SIDES):
            if not inside[k]:
                raise OutOfBounds(
                    f"{what} {side} foot at ({xs[k]:.3f}, {ys[k]:.3f}) is off the map (x ∈ [{lo[0]:.2f}, "
                    f"{hi[0]:.2f}], y ∈ [{lo[1]:.2f}, {hi[1]:.2f}]); choose a {what} on the map")
        free = self.checker.free(xs, ys, yaws)
        z = np.zeros(2)
        flat = np.ones(2, dtype=bool)
        if self.params.three_d:
            z, flat = self.checker.sole_height(xs, ys, yaws)
        err = StartInCollision if what == "start" else GoalInCollision
        for k, side in enumerate(SIDES):
            if not free[k]:
                raise err(f"{side} foot at ({xs[k]:.3f}, {ys[k]:.3f}, yaw {yaws[k]:.2f})", [f"{side} sole"])
            if not flat[k]:
                raise err(f"{side} foot at ({xs[k]:.3f}, {ys[k]:.3f}) does not rest flat on the floor",
                          [f"{side} sole"])
        zz = np.where(np.isfinite(z), z, 0.0)
        return [(float(xs[k]), float(ys[k]), float(yaws[k]), float(zz[k])) for k in range(2)]

    def _heuristic(self, targets: list[Pose], root: list[Pose]) -> Heuristic:
        p = self.params
        key = (p.heuristic, *[round(v, 6) for t in targets for v in t[:3]])
        h = self._heuristic_cache.get(key)
        root_xy = np.mean([r[:2] for r in root], axis=0)
        if h is None or not h.covers(root_xy):
            stance = None
            heading = None
            pts = np.array([t[:2] for t in targets])
            if p.heuristic in STANCE_HEURISTICS:
                stance, heading = self._stance_factors()
                ox, oy = stance_offsets(np.array([t[2] for t in targets]), np.arange(len(targets)), stance[1])
                pts = pts + np.stack([ox, oy], -1)  # the target feet's stance centres
            h = Heuristic(p.heuristic, pts, step_cost=p.step_cost, stance=stance, heading=heading,
                          max_step=max(self.table.max_step, self.spec.max_step_length),
                          floor_map=self.floor_map, inradius=self.spec.inradius + p.clearance, cell=p.heuristic_cell,
                          root=root_xy, target_yaw=targets[0][2],
                          max_turn=max(self.spec.max_turn_in, self.spec.max_turn_out) if self.spec.has_yaw else 0.0,
                          min_step_cost=max(0.0, self.spec.max_inward - 1e-6) + p.step_cost)
            if p.slack and stance is not None and h.grid is not None:
                h.slack = SlackField(self.table, p.forward_search, stance[0], stance[1], cell=p.slack_cell)
            if p.heuristic == "heading_lattice" and self.spec.has_yaw:  # without turns it adds nothing
                assert stance is not None
                h.abstract = HeadingLattice(relaxed_edges(self.table, p.forward_search, stance[1]), stance[0],
                                            2 * self.lattice.bins)
                if p.cuts:
                    h.cuts = CutBound(self.lattice, self.table, self.checker, p.forward_search)
            self._heuristic_cache = {key: h}
        return h

    def _stance_factors(self) -> tuple[tuple[float, float], list[tuple[float, float]] | None]:
        """``(α, w)`` and the heading terms of the stance bounds: properties of the step table,
        computed once per planner (the first call; :meth:`__init__` makes it for the stance kinds)."""
        if self._stance is None:
            stance = stance_factor(self.table, self.spec.separation)
            heading = heading_factors(self.table, stance[1]) if self.spec.has_yaw else None
            self._stance = (stance, heading)
        st, hd = self._stance
        return st, (hd if self.params.heuristic == "stance_heading" else None)

    # --- planning ----------------------------------------------------------------------------

    def build(self, start_pose: Any, goal_pose: Any) -> FootstepGraph:
        """The search graph between two robot poses (inspect it before solving)."""
        s3 = pose2d(start_pose, "start")
        g3 = pose2d(goal_pose, "goal")
        if not self.spec.has_yaw:
            turn = float(wrap_angle(g3[2] - s3[2]))
            if abs(turn) > 1e-6:
                raise Unreachable(
                    f"{self.spec.name} has no hip yaw and cannot turn, but the goal heading differs from "
                    f"the start heading by {turn:.3f} rad; give the goal the start's yaw ({s3[2]:.3f})")
        start = self.feet_of(s3, "start")
        goal = self.feet_of(g3, "goal")
        fwd = self.params.forward_search
        h = self._heuristic(goal if fwd else start, start if fwd else goal)
        # the compiled 2D search computes the slack field in a thread while it starts (see
        # compiled_ara_star); the Python loop and the 3D mode need it before they start
        h.defer_slack = self.compiled and self.slack_thread and not self.params.three_d
        p = self.params
        return FootstepGraph(self.lattice, self.table, self.checker, self.spec, self.footstep_set,
                             start, goal, h, forward=p.forward_search, step_cost_m=p.step_cost,
                             turn_cost=p.turn_cost, three_d=p.three_d)

    def plan(self, start_pose: Any, goal_pose: Any, *,
             on_solution: Any = None) -> FootstepPlan:
        """Plan from robot pose ``start_pose`` to ``goal_pose`` (each ``(x, y, yaw)``).

        Args:
            start_pose, goal_pose: Robot poses; the feet stand ``± separation / 2`` beside them.
            on_solution: Called with each improved :class:`~passo.footsteps.ara_star.Solution`
                (its ``time_s`` counts from the start of the search proper).

        Returns:
            A :class:`FootstepPlan`; its status is ``"exact"``, ``"timeout"`` or ``"infeasible"``.
            Its times (``planning_time_s``, each solution's ``time_s``) count from this call,
            heuristic set-up included; the search stops once ``time_limit`` has passed since the
            call (a set-up that alone takes longer is not interrupted).

        Raises:
            InvalidArgument, OutOfBounds, StartInCollision, GoalInCollision, Unreachable.
        """
        return self._plan(start_pose, goal_pose, on_solution, resume=False)

    def _plan(self, start_pose: Any, goal_pose: Any, on_solution: Any, *, resume: bool) -> FootstepPlan:
        t0 = time.perf_counter()
        graph = self.build(start_pose, goal_pose)
        root_feet = graph.start if self.params.forward_search else graph.goal
        tree = self._tree if resume and self._tree is not None and self._tree_root == root_feet else None
        self.last_resumed = tree is not None
        if tree is not None and self.last_graph is not None:
            graph.z.update(self.last_graph.z)  # 3D: standing heights of the states in the tree
        self._last_poses = (start_pose, goal_pose)
        t_build = time.perf_counter() - t0
        opts = self.params.search_options()
        if opts.time_limit is not None:
            opts = replace(opts, time_limit=max(1e-3, opts.time_limit - t_build))
        callback = None
        if on_solution is not None:
            def callback(sol: Any) -> None:
                # each improvement carries its footsteps, for live displays (the viewer)
                steps = [f.to_dict() for f in self._footsteps(graph, sol.path)]
                object.__setattr__(sol, "footsteps", steps)  # Solution is frozen; this is extra
                on_solution(sol)
        search = ara_star if self.params.three_d or not self.compiled else compiled_ara_star
        if tree is not None and isinstance(tree, CompiledTree) != (search is compiled_ara_star):
            tree = None  # `compiled` was switched since: the other loop's tree cannot be resumed
            self.last_resumed = False
        if tree is None:  # a fresh search: the old tree's buffers can serve it (compiled_search's pool)
            self._tree = None
            if self.last_result is not None:
                self.last_result.tree = None
        result = search(graph, opts, callback, resume=tree)
        self._tree, self._tree_root = result.tree, root_feet
        # Times count from the call: the heuristic's Dijkstra and the graph set-up are included.
        result.time_s += t_build
        result.solutions = [replace(s, time_s=s.time_s + t_build) for s in result.solutions]
        self.last_graph, self.last_result = graph, result
        self.last_build_time_s = t_build
        return self._to_plan(graph, result)

    def replan(self, *, start_pose: Any = None, goal_pose: Any = None, floor_map: Any = None,
               on_solution: Any = None) -> FootstepPlan:
        """Plan again after the start/goal moved or the map changed (same extent and cells).

        When the map is unchanged and only the search's target stance moved (the start under
        the default backward search, the goal under a forward one), the previous search tree
        is resumed (AD*-style): every cost-to-root found so far stays, the new target is linked
        to the states already reached, and the search continues from OPEN with the new
        heuristic. ``last_resumed`` says whether that happened. After a map change the sole
        distances, cache and heuristic are rebuilt and the search starts afresh.

        Raises:
            InvalidArgument: Without a previous plan, or with a map of another shape.
        """
        if self._last_poses is None:
            raise InvalidArgument("replan needs a previous plan; call plan(start, goal) first")
        resume = floor_map is None
        if floor_map is not None:
            same = (tuple(floor_map.shape) == tuple(self.floor_map.shape)
                    and float(floor_map.resolution) == float(self.floor_map.resolution)
                    and np.allclose(floor_map.origin, self.floor_map.origin))
            if not same:
                raise InvalidArgument("replan with a map of the same shape, resolution and origin; "
                                      "build a new FootstepPlanner for a different map")
            self.floor_map = floor_map
            self.checker.set_distance(np.asarray(floor_map.distance, dtype=float))
            self.checker.height = np.asarray(floor_map.height, dtype=float)
            self._heuristic_cache = {}
            self._tree = None
        s, g = self._last_poses
        return self._plan(start_pose if start_pose is not None else s,
                          goal_pose if goal_pose is not None else g, on_solution, resume=resume)

    def _to_plan(self, graph: FootstepGraph, result: SearchResult) -> FootstepPlan:
        feet = {side: {"frame": self.spec.frames[side], "sole": self.spec.sole_polygon.tolist()}
                for side in SIDES}
        sols = [SolutionRecord(s.epsilon, s.cost, s.time_s, s.expansions) for s in result.solutions]
        p = self.params
        budget: dict[str, Any] = {"stopped_by": result.stopped_by, "max_expansions": p.max_expansions,
                                  "time_limit_s": p.time_limit}
        if result.status != "exact":
            if result.status == "infeasible":
                msg = "no footstep sequence exists: every reachable foothold was expanded"
            elif result.stopped_by == "max_expansions":
                msg = (f"no plan within the work budget of {p.max_expansions} expansions; raise "
                       "max_expansions (--max-expansions)")
            else:
                msg = f"no plan within the time limit of {p.time_limit:g} s; raise it"
            return FootstepPlan(result.status, [], feet, math.inf, result.epsilon, result.expansions,
                                result.time_s, sols, msg, **budget)
        steps = self._footsteps(graph, result.path)
        return FootstepPlan("exact", steps, feet, graph.path_cost(graph.footholds(result.path)),
                            result.epsilon, result.expansions, result.time_s, sols, **budget)

    def _footsteps(self, graph: FootstepGraph, path: list[int]) -> list[Footstep]:
        """The footsteps along a search path (start feet first), standing on the floor map."""
        holds = graph.footholds(path)
        z = [p[3] for _, p in holds]
        if not self.params.three_d:
            floor = self.floor_map.height_at(np.array([[p[0], p[1]] for _, p in holds]))
            z = np.where(np.isfinite(floor), floor, 0.0).tolist()
        return [Footstep(SIDES[side], p[0], p[1], float(zk), float(wrap_angle(p[2])))
                for (side, p), zk in zip(holds, z)]
