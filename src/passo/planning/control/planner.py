"""The base of the control planners and their registry by OMPL name.

:class:`ControlPlanner` is a :class:`passo.planning.planner.Planner` (the same options
handling, random generator, settings and statistics) whose :meth:`ControlPlanner.solve` takes a
:class:`~passo.planning.control.problem.ControlProblem`: it checks the start (``invalid_start``)
and the goal (``invalid_goal``: its position outside the bounds), runs the termination clock and
turns the planner's tree node into states, controls and durations. The control planners keep a
registry of their own (:data:`CONTROL_PLANNERS`): ``RRT`` names the geometric planner in
:func:`passo.planning.make_planner` and the control one in :func:`make_control_planner`.

:class:`ControlContext` brings what every control planner shares: OMPL's
``SimpleDirectedControlSampler`` (``k`` random controls of random durations from each state,
the one ending nearest its target kept), ``propagateWhileValid`` for whole batches, and the goal
test on *every* propagated state — a motion that passes through the goal region is cut there.
"""

from __future__ import annotations

import abc
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np

from passo.errors import InvalidArgument, UnknownName
from passo.planning.control.problem import ControlProblem
from passo.planning.control.result import ControlPlanResult
from passo.planning.control.tree import ControlTree
from passo.planning.planner import Planner, PlannerOptions
from passo.planning.problem import Termination
from passo.planning.result import PlannerStats, PlannerStatus

CONTROL_PLANNERS: dict[str, type[ControlPlanner]] = {}

#: OMPL's control planners, in the order of its documentation
CONTROL_ORDER = ("RRT", "KPIECE1", "EST", "PDST", "SST")


def register_control_planner(cls: type[ControlPlanner]) -> type[ControlPlanner]:
    """Class decorator: make ``cls`` available to :func:`make_control_planner`."""
    CONTROL_PLANNERS[cls.name.lower()] = cls
    return cls


def _load_all() -> None:
    import passo.planning.control.planners  # noqa: F401  (registers them)


def control_planner_names() -> list[str]:
    """The OMPL names of the control planners."""
    _load_all()
    return [n for n in CONTROL_ORDER if n.lower() in CONTROL_PLANNERS]


def control_planner_class(name: str) -> type[ControlPlanner]:
    """The control planner class of an OMPL name (case-insensitive)."""
    _load_all()
    try:
        return CONTROL_PLANNERS[str(name).lower()]
    except KeyError:
        raise UnknownName("control planner", name, control_planner_names()) from None


def make_control_planner(name: str, rng: np.random.Generator | int | None = None,
                         **options: Any) -> ControlPlanner:
    """A control planner by OMPL name: RRT, KPIECE1, EST, PDST, SST."""
    return control_planner_class(name)(rng=rng, **options)


@dataclass(frozen=True)
class ControlPlannerOptions(PlannerOptions):
    """Options of every control planner: OMPL's goal bias 0.05, ``range`` (0: 0.2 × the
    extent, where a planner uses it), ``control_samples`` (OMPL's
    SimpleDirectedControlSampler: 1) and ``batch``, the expansions propagated together."""

    control_samples: int = 1
    batch: int = 8

    def __post_init__(self) -> None:
        super().__post_init__()
        if self.control_samples < 1:
            raise InvalidArgument(f"control_samples must be >= 1, got {self.control_samples}")
        if self.batch < 1:
            raise InvalidArgument(f"batch must be >= 1, got {self.batch}")


@dataclass
class Motions:
    """A batch of propagated motions: per row the parent, control, valid steps, end state,
    the propagated states and whether (and at which step) it entered the goal region."""

    parent: np.ndarray
    control: np.ndarray
    steps: np.ndarray
    end: np.ndarray
    traj: np.ndarray
    in_goal: np.ndarray

    def segment(self, i: int) -> np.ndarray:
        return self.traj[i, : self.steps[i]]


class ControlContext:
    """What a control planner's ``_solve`` works with.

    Attributes:
        problem, space, control_space, goal, rng, termination, range.
        tree: the planner's :class:`ControlTree` (set by the planner).
        iterations, graph_states, extra: statistics.
        best: ``(node, goal distance)`` of the node nearest the goal.
        solutions: ``[(time_s, duration_s)]`` each better exact plan (SST).
    """

    def __init__(self, problem: ControlProblem, termination: Termination,
                 rng: np.random.Generator, range_: float, control_samples: int) -> None:
        self.problem = problem
        self.space = problem.space
        self.control_space = problem.control_space
        self.goal = problem.goal
        self.termination = termination
        self.rng = rng
        self.range = range_
        self.k = int(control_samples)
        self.iterations = 0
        self.graph_states = 0
        self.extra: dict[str, float] = {}
        self.solutions: list[tuple[float, float]] = []
        self.best = (0, float(self.goal.distance(problem.start)[0]))

    def done(self) -> bool:
        return self.termination.done(self.iterations)

    def new_tree(self) -> ControlTree:
        return ControlTree(self.space, self.problem.start, self.control_space.dim, self.problem.dt)

    def sample_states(self, n: int, goal_bias: float) -> np.ndarray:
        """``n`` uniform states, each a goal sample with probability ``goal_bias``."""
        x = self.space.sample_uniform(self.rng, n)
        pick = self.rng.random(n) < goal_bias
        if pick.any():
            x[pick] = self.goal.sample(self.rng, int(pick.sum()))
        return x

    def random_steps(self, n: int) -> np.ndarray:
        p = self.problem
        return self.rng.integers(p.min_steps, p.max_steps + 1, size=n)

    def propagate(self, parents: np.ndarray, x0: np.ndarray, u: np.ndarray,
                  steps: np.ndarray) -> Motions:
        """``propagateWhileValid`` of a batch, each motion cut at its first goal state."""
        traj, valid = self.problem.propagate_while_valid(x0, u, steps)
        n = traj.shape[1]
        inside = np.arange(n)[None, :] < valid[:, None]
        g = np.zeros(inside.shape, bool)
        if inside.any():
            g[inside] = self.goal.satisfied(traj[inside])
        hit = np.asarray(g.any(axis=1))
        valid = np.where(hit, np.argmax(g, axis=1) + 1, valid)
        end = traj[np.arange(len(traj)), np.maximum(valid, 1) - 1]
        return Motions(np.asarray(parents, int), u, valid, end, traj, hit)

    def sample_to(self, tree: ControlTree, parents: np.ndarray, targets: np.ndarray | None) -> Motions:
        """OMPL's SimpleDirectedControlSampler for each parent: ``k`` random controls and
        durations, propagated while valid; the motion ending nearest its target is kept (any
        of them when ``targets`` is ``None`` or ``k = 1``), a motion into the goal first."""
        parents = np.asarray(parents, int)
        k = self.k
        rows = np.repeat(parents, k)
        u = self.control_space.sample_uniform(self.rng, len(rows))
        m = self.propagate(rows, tree.x[rows], u, self.random_steps(len(rows)))
        if k == 1:
            return m
        d = (self.space.distance(m.end, np.repeat(targets, k, axis=0)) if targets is not None
             else np.zeros(len(rows)))
        d = np.where(m.steps >= self.problem.min_steps, d, np.inf) - 1e9 * m.in_goal
        pick = np.argmin(d.reshape(len(parents), k), axis=1) + np.arange(len(parents)) * k
        return Motions(m.parent[pick], m.control[pick], m.steps[pick], m.end[pick],
                       m.traj[pick], m.in_goal[pick])

    def add(self, tree: ControlTree, m: Motions, i: int) -> int | None:
        """Add motion ``i`` of ``m`` when it lasts the minimum duration (or reaches the goal);
        track the node nearest the goal; return the new node or ``None``."""
        if m.steps[i] < self.problem.min_steps and not (m.in_goal[i] and m.steps[i] >= 1):
            return None
        j = tree.add(m.end[i], int(m.parent[i]), m.control[i], int(m.steps[i]), m.segment(i))
        d = float(self.goal.distance(m.end[i])[0])
        if m.in_goal[i]:
            d = 0.0
        if d < self.best[1] or (d == 0.0 and self.best[1] == 0.0 and tree.cost[j] < tree.cost[self.best[0]]):
            self.best = (j, d)
        return j


@dataclass
class ControlOutcome:
    """What ``_solve`` returns: the node of an exact plan, or of the best approximate one."""

    node: int | None = None
    approximate: int | None = None


class ControlPlanner(Planner):
    """Base of the control planners (a :class:`~passo.planning.planner.Planner`)."""

    Options: ClassVar[type[PlannerOptions]] = ControlPlannerOptions

    def solve(self, problem: ControlProblem, termination: Termination | float = 1.0  # type: ignore[override]
              ) -> ControlPlanResult:
        """Plan; never raises for a problem without solution (the status says it)."""
        term = termination if isinstance(termination, Termination) else Termination(float(termination))
        term.start()
        o = self.options
        assert isinstance(o, ControlPlannerOptions)
        rng_ = o.range or 0.2 * problem.space.max_extent
        ctx = ControlContext(problem, term, self.rng, rng_, o.control_samples)
        calls0 = problem.propagator.calls
        checks0 = problem.state_checks
        states = controls = durations = None
        tree: ControlTree | None = None
        gp = problem.goal.position
        if not bool(problem.states_valid(problem.start[None])[0]):
            status = PlannerStatus.INVALID_START
        elif not bool(problem.space.positions.satisfies_bounds(gp)):
            status = PlannerStatus.INVALID_GOAL
        else:
            out, tree = self._solve(ctx)
            if out.node is not None:
                status = PlannerStatus.EXACT
                states, controls, durations = tree.plan(out.node)
            elif out.approximate is not None and problem.meta.get("allow_approximate"):
                status = PlannerStatus.APPROXIMATE
                states, controls, durations = tree.plan(out.approximate)
            else:
                status = PlannerStatus.TIMEOUT
        ctx.extra["propagations"] = float(problem.propagator.calls - calls0)
        stats = PlannerStats(time_s=term.elapsed(), iterations=ctx.iterations,
                             graph_states=int(tree.alive[: len(tree)].sum()) if tree else 0,
                             state_checks=problem.state_checks - checks0,
                             validity_calls=problem.propagator.calls - calls0, extra=ctx.extra)
        return ControlPlanResult(status, states, controls, durations, problem.dt, stats,
                                 self.name, solutions=ctx.solutions)

    @abc.abstractmethod
    def _solve(self, ctx: ControlContext) -> tuple[ControlOutcome, ControlTree]:  # type: ignore[override]
        """Grow a tree until the goal is reached or ``ctx.done()``."""
