"""A motion planning problem: space, validity, start, goal; and how long to try.

Built apart from solving (STYLE.md §9): :class:`MotionProblem` can be inspected and checked
(:meth:`MotionProblem.check` raises the :mod:`passo.errors` a user caused) before any planner
sees it.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from passo.errors import GoalInCollision, InvalidArgument, OutOfBounds, StartInCollision
from passo.planning.spaces.base import StateSpace
from passo.planning.validity import LONGEST_VALID_SEGMENT_FRACTION, ValidityFn


@dataclass
class MotionProblem:
    """Plan from ``start`` to ``goal`` in ``space`` through states ``is_valid`` accepts.

    Attributes:
        space: the state space.
        is_valid: batch validity ``(N, dim) -> (N,)`` bool.
        start: ``(dim,)`` start state.
        goal: ``(dim,)`` goal state.
        goal_tolerance: a state within this distance of the goal reaches it (OMPL's
            GoalState threshold; default 1e-6 of the extent — the goal state itself).
        resolution: longest valid segment fraction (OMPL's default 0.01).
        allow_approximate: report the path to the state nearest the goal as
            ``approximate`` when no exact path is found (OMPL does); off by default, so a
            problem without solution ends without a path.
        cost_threshold: optimizing planners (RRT*, PRM*) stop as soon as a path is at most
            this long; ``inf`` stops at the first solution, ``0`` (OMPL's default) runs until
            the termination condition.
        name: for logs and benchmarks.
        first_chunk: states per motion in the first validity call (later chunks grow by
            ``chunk_growth``; a one-state-at-a-time check loses nothing with ``1`` and ``2``);
            ``None`` checks every state of a motion in one call (for checks whose cost is
            mostly per call, like the sphere check).
    """

    space: StateSpace
    is_valid: ValidityFn
    start: Any
    goal: Any
    goal_tolerance: float | None = None
    resolution: float = LONGEST_VALID_SEGMENT_FRACTION
    allow_approximate: bool = False
    cost_threshold: float = 0.0
    name: str = "problem"
    first_chunk: int | None = 4
    chunk_growth: int = 4
    meta: dict[str, object] = field(default_factory=dict)

    def __post_init__(self) -> None:
        self.start = self.space.as_states(self.start)[0].copy()
        self.goal = self.space.as_states(self.goal)[0].copy()
        if not (np.all(np.isfinite(self.start)) and np.all(np.isfinite(self.goal))):
            raise InvalidArgument("start and goal must be finite")
        if self.goal_tolerance is None:
            self.goal_tolerance = 1e-6 * self.space.max_extent
        if self.goal_tolerance < 0:
            raise InvalidArgument("goal tolerance must be >= 0")

    def bounds_error(self) -> str | None:
        """Which of start/goal lies outside the space bounds, or ``None``."""
        for what, x in (("start", self.start), ("goal", self.goal)):
            if not bool(self.space.satisfies_bounds(x)):
                return what
        return None

    def check(self) -> None:
        """Raise :class:`OutOfBounds`, :class:`StartInCollision` or :class:`GoalInCollision`."""
        where = self.bounds_error()
        if where is not None:
            x = self.start if where == "start" else self.goal
            raise OutOfBounds(
                f"{where} {np.round(x, 4).tolist()} is outside the state space bounds; "
                "give a state within the joint limits"
            )
        ok = np.asarray(self.is_valid(np.stack([self.start, self.goal])), bool)
        if not ok[0]:
            raise StartInCollision("the start state is invalid")
        if not ok[1]:
            raise GoalInCollision("the goal state is invalid")


@dataclass
class Termination:
    """When a planner must stop: a time limit [s], an iteration limit, or both.

    Call :meth:`start` when planning begins, then :meth:`done` as often as needed.
    """

    time_limit: float | None = 1.0
    max_iterations: int | None = None
    _t0: float = field(default=0.0, repr=False)

    def __post_init__(self) -> None:
        if self.time_limit is None and self.max_iterations is None:
            raise InvalidArgument("a termination needs a time limit or an iteration limit")
        if self.time_limit is not None and not (
            math.isfinite(self.time_limit) and self.time_limit > 0
        ):
            raise InvalidArgument(
                f"time limit must be a positive number of seconds, got {self.time_limit}"
            )
        if self.max_iterations is not None and self.max_iterations <= 0:
            raise InvalidArgument(f"iteration limit must be positive, got {self.max_iterations}")

    def start(self) -> Termination:
        """Start the clock; returns self."""
        self._t0 = time.perf_counter()
        return self

    def elapsed(self) -> float:
        """Seconds since :meth:`start`."""
        return time.perf_counter() - self._t0

    def done(self, iterations: int = 0) -> bool:
        """Whether time or iterations are used up."""
        if self.max_iterations is not None and iterations >= self.max_iterations:
            return True
        return self.time_limit is not None and self.elapsed() >= self.time_limit
