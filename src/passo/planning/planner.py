"""The one small base class of every planner, and the registry of planners by OMPL name.

A planner subclass sets :attr:`Planner.name` (OMPL's name), an ``Options`` frozen dataclass
of its parameters with OMPL's defaults, and implements :meth:`Planner._solve` on a
:class:`SolveContext`. The base class checks the start and goal (statuses ``invalid_start``,
``invalid_goal``), builds the batched :class:`~passo.planning.validity.MotionValidator`, runs
the termination clock and fills in the statistics.
"""

from __future__ import annotations

import abc
import dataclasses
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np

from passo.errors import InvalidArgument, UnknownName
from passo.planning.problem import MotionProblem, Termination
from passo.planning.result import PlannerStats, PlannerStatus, PlanResult
from passo.planning.spaces.base import StateSpace
from passo.planning.validity import MotionValidator, ValidityFn

#: OMPL's ``magic::MAX_MOTION_LENGTH_AS_SPACE_EXTENT_FRACTION``: default range.
RANGE_AS_EXTENT_FRACTION = 0.2

PLANNERS: dict[str, type[Planner]] = {}


def register_planner(cls: type[Planner]) -> type[Planner]:
    """Class decorator: make ``cls`` available to :func:`make_planner` by its name."""
    PLANNERS[cls.name.lower()] = cls
    return cls


def planner_names() -> list[str]:
    """The OMPL names of every registered planner."""
    _load_all()
    from passo.planning.planners import ORDER

    return [n for n in ORDER if n.lower() in PLANNERS] + sorted(
        c.name for k, c in PLANNERS.items() if k not in {o.lower() for o in ORDER}
    )


def _load_all() -> None:
    import passo.planning.planners  # noqa: F401  (registers the planners)


def planner_class(name: str) -> type[Planner]:
    """The planner class for an OMPL name (case-insensitive); :class:`UnknownName` otherwise."""
    _load_all()
    try:
        return PLANNERS[name.lower()]
    except KeyError:
        raise UnknownName("planner", name, [c.name for c in PLANNERS.values()]) from None


def make_planner(
    name: str,
    space: StateSpace | None = None,
    validity: ValidityFn | None = None,
    rng: np.random.Generator | int | None = None,
    **options: Any,
) -> Planner:
    """A planner by OMPL name, e.g. ``make_planner("RRTConnect", rng=1, range=0.5)``.

    Args:
        name: PRM, RRT, RRTConnect, pRRT, LazyRRT, KPIECE1, BKPIECE1, LBKPIECE1, EST, SBL,
            RRTstar, PRMstar (case-insensitive).
        space, validity: defaults for problems built with :meth:`Planner.problem`.
        rng: a ``numpy.random.Generator`` or a seed.
        **options: fields of the planner's ``Options``.
    """
    cls = planner_class(name)
    return cls(space=space, validity=validity, rng=rng, **options)


@dataclass(frozen=True)
class PlannerOptions:
    """Options every planner has. ``range = 0`` means 0.2 × the space's extent (OMPL)."""

    range: float = 0.0
    goal_bias: float = 0.05

    def __post_init__(self) -> None:
        if self.range < 0:
            raise InvalidArgument(f"range must be >= 0 (0: automatic), got {self.range}")
        if not 0.0 <= self.goal_bias <= 1.0:
            raise InvalidArgument(f"goal bias must be in [0, 1], got {self.goal_bias}")


class SolveContext:
    """What a planner's :meth:`Planner._solve` works with.

    Attributes:
        problem, space, validator, termination, rng, range, start, goal.
        iterations: increment once per planner iteration (for termination and statistics).
        graph_states: the planner sets the size of its graph (statistics).
    """

    def __init__(
        self,
        problem: MotionProblem,
        validator: MotionValidator,
        termination: Termination,
        rng: np.random.Generator,
        range_: float,
    ) -> None:
        self.problem = problem
        self.space = problem.space
        self.validator = validator
        self.termination = termination
        self.rng = rng
        self.range = range_
        self.start = problem.start
        self.goal = problem.goal
        self.goal_tolerance = float(problem.goal_tolerance or 0.0)
        self.iterations = 0
        self.graph_states = 0
        self.extra: dict[str, float] = {}

    def done(self) -> bool:
        """The termination condition holds."""
        return self.termination.done(self.iterations)

    def reaches_goal(self, states: np.ndarray) -> np.ndarray:
        """``(N,)`` bool: within the goal tolerance."""
        return self.space.distance(np.atleast_2d(states), self.goal) <= self.goal_tolerance

    def goal_distance(self, states: np.ndarray) -> np.ndarray:
        """Distance of each state to the goal."""
        return self.space.distance(np.atleast_2d(states), self.goal)

    def sample_targets(self, n: int, goal_bias: float) -> np.ndarray:
        """``n`` uniform samples, each replaced by the goal with probability ``goal_bias``."""
        x = self.space.sample_uniform(self.rng, n)
        pick = self.rng.random(n) < goal_bias
        x[pick] = self.goal
        return x

    def steer(self, a: np.ndarray, b: np.ndarray, max_d: float) -> np.ndarray:
        """From ``a`` towards ``b``, at most ``max_d`` away (row-wise)."""
        d = self.space.distance(a, b)
        t = np.where(d > max_d, max_d / np.maximum(d, 1e-300), 1.0)
        return self.space.interpolate(a, b, t)


@dataclass
class Outcome:
    """What :meth:`Planner._solve` returns: an exact path, or the best approximate one."""

    path: np.ndarray | None = None
    approximate: np.ndarray | None = None


class Planner(abc.ABC):
    """Base of every sampling-based planner.

    Args:
        space, validity: optional defaults (for :meth:`problem`).
        rng: a ``numpy.random.Generator`` or an int seed (default seed 0).
        **options: the fields of the subclass's ``Options``.
    """

    name: ClassVar[str] = ""
    Options: ClassVar[type[PlannerOptions]] = PlannerOptions
    #: whether the planner keeps improving after its first solution (RRT*, PRM*)
    optimizing: ClassVar[bool] = False

    def __init__(
        self,
        *,
        space: StateSpace | None = None,
        validity: ValidityFn | None = None,
        rng: np.random.Generator | int | None = None,
        **options: Any,
    ) -> None:
        fields = {f.name for f in dataclasses.fields(self.Options)}
        unknown = sorted(set(options) - fields)
        if unknown:
            raise InvalidArgument(
                f"{self.name} has no option {', '.join(unknown)}; it has: {', '.join(sorted(fields))}"
            )
        self.options = self.Options(**options)
        self.space = space
        self.validity = validity
        self.rng = rng if isinstance(rng, np.random.Generator) else np.random.default_rng(rng or 0)

    def problem(self, start: object, goal: object, **kw: Any) -> MotionProblem:
        """A :class:`MotionProblem` on the planner's default space and validity."""
        if self.space is None or self.validity is None:
            raise InvalidArgument("this planner was made without a space and validity function")
        return MotionProblem(self.space, self.validity, np.asarray(start), np.asarray(goal), **kw)

    def settings(self) -> dict[str, object]:
        """The options as a dict (benchmark logs list them)."""
        return dataclasses.asdict(self.options)

    def solve(
        self, problem: MotionProblem, termination: Termination | float = 1.0
    ) -> PlanResult:
        """Plan; never raises for a problem without solution (the status says it)."""
        term = termination if isinstance(termination, Termination) else Termination(float(termination))
        term.start()
        validator = MotionValidator(problem.space, problem.is_valid, resolution=problem.resolution,
                                    first_chunk=problem.first_chunk,
                                    chunk_growth=problem.chunk_growth)
        rng_ = self.options.range or RANGE_AS_EXTENT_FRACTION * problem.space.max_extent
        ctx = SolveContext(problem, validator, term, self.rng, rng_)
        status: PlannerStatus
        path = None
        where = problem.bounds_error()
        ends = validator.states_valid(np.stack([problem.start, problem.goal]))
        if where == "start" or not ends[0]:
            status = PlannerStatus.INVALID_START
        elif where == "goal" or not ends[1]:
            status = PlannerStatus.INVALID_GOAL
        else:
            out = self._solve(ctx)
            if out.path is not None:
                status, path = PlannerStatus.EXACT, np.asarray(out.path, dtype=float)
            elif out.approximate is not None and problem.allow_approximate:
                status, path = PlannerStatus.APPROXIMATE, np.asarray(out.approximate, dtype=float)
            else:
                status = PlannerStatus.TIMEOUT
        stats = PlannerStats(
            time_s=term.elapsed(),
            iterations=ctx.iterations,
            graph_states=ctx.graph_states,
            state_checks=validator.state_checks,
            validity_calls=validator.calls,
            extra=ctx.extra,
        )
        length = problem.space.path_length(path) if path is not None else float("nan")
        return PlanResult(status=status, path=path, stats=stats, planner=self.name, length=length)

    @abc.abstractmethod
    def _solve(self, ctx: SolveContext) -> Outcome:
        """Search until a path is found or ``ctx.done()``; start and goal are valid."""


PlannerFactory = Callable[..., Planner]
