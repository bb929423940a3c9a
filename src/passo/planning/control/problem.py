"""A kinodynamic planning problem: phase space, controls, propagator, validity, start, goal.

Built apart from solving (STYLE.md §9). :meth:`ControlProblem.propagate_while_valid` is
OMPL's ``propagateWhileValid``, batched: each row propagates its control for its number of
steps and is cut before its first invalid state — outside the position or velocity limits
(at every propagated step and, with MuJoCo, every MuJoCo step in between) or rejected by
the validity function (collision, at every propagated step).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from passo.errors import InvalidArgument, StartInCollision
from passo.planning.control.goal import GoalRegion
from passo.planning.control.propagator import StatePropagator
from passo.planning.validity import ValidityFn

#: OMPL's control SpaceInformation defaults when no durations are set: 1 to 10 steps
DEFAULT_MIN_STEPS = 1
DEFAULT_MAX_STEPS = 10


@dataclass
class ControlProblem:
    """Plan controls that take ``start`` into ``goal`` through valid states.

    Attributes:
        propagator: the :class:`StatePropagator` (its ``space``, ``control_space``, ``dt``).
        is_valid: batch validity of full states ``(N, dim) -> (N,)`` (collisions; the limits
            are checked here), or ``None`` (every state within the limits is valid).
        start: ``(dim,)`` start state (positions and velocities).
        goal: the :class:`GoalRegion`.
        min_steps, max_steps: control durations in propagation steps (OMPL's
            ``setMinMaxControlDuration``; its defaults 1 and 10).
        cost_threshold: SST stops once a plan takes at most this long [s]; ``0`` runs until
            the termination condition (OMPL's default), ``inf`` stops at the first plan.
        name: for logs and benchmarks.
        meta: what problem builders keep for later (set-ups, models).
    """

    propagator: StatePropagator
    is_valid: ValidityFn | None
    start: Any
    goal: GoalRegion
    min_steps: int = DEFAULT_MIN_STEPS
    max_steps: int = DEFAULT_MAX_STEPS
    cost_threshold: float = 0.0
    name: str = "control_problem"
    meta: dict[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        self.space = self.propagator.space
        self.control_space = self.propagator.control_space
        self.start = self.space.check_state(self.start, "start")
        if not (int(self.min_steps) >= 1 and int(self.max_steps) >= int(self.min_steps)):
            raise InvalidArgument(f"control durations need 1 <= min <= max steps, got "
                                  f"{self.min_steps}..{self.max_steps}")
        self.min_steps, self.max_steps = int(self.min_steps), int(self.max_steps)
        if self.goal.space is not self.space and self.goal.space.dim != self.space.dim:
            raise InvalidArgument("the goal region is on another state space")
        self.state_checks = 0

    @property
    def dt(self) -> float:
        """The propagation step [s]."""
        return self.propagator.dt

    def states_valid(self, x: np.ndarray) -> np.ndarray:
        """``(N,)`` bool: within the limits and accepted by the validity function."""
        x = np.atleast_2d(x)
        ok = self.space.satisfies_bounds(x) & np.all(np.isfinite(x), axis=-1)
        if self.is_valid is not None and ok.any():
            self.state_checks += int(ok.sum())
            ok = ok.copy()
            ok[ok] = np.asarray(self.is_valid(x[ok]), bool).reshape(-1)
        return ok

    def check(self) -> None:
        """Raise :class:`StartInCollision` when the start is invalid (the limits were checked
        when the problem was made)."""
        if self.is_valid is not None and not bool(np.asarray(self.is_valid(self.start[None]))[0]):
            raise StartInCollision("the start state is invalid (in collision)")

    def propagate_while_valid(self, x0: np.ndarray, u: np.ndarray,
                              steps: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Propagate each row for its ``steps`` and cut it before its first invalid state.

        Returns:
            ``(states (N, max(steps), dim), valid (N,) int)``: the propagated states and how
            many of each row's first states are valid (``0..steps[i]``).
        """
        steps = np.asarray(steps, int).reshape(-1)
        n = int(steps.max())
        traj = self.propagator.propagate(x0, u, n)
        fine = getattr(self.propagator, "fine", None)
        ok_steps = self._limits_fine(fine, len(traj), n) if fine is not None else None
        inside = np.arange(n)[None, :] < steps[:, None]
        ok = np.zeros(inside.shape, bool)
        flat = traj[inside]
        ok[inside] = self.states_valid(flat)
        if ok_steps is not None:
            ok &= ok_steps
        valid = np.where(ok.all(axis=1), n, np.argmin(ok, axis=1))
        return traj, np.minimum(valid, steps)

    def _limits_fine(self, fine: np.ndarray, rows: int, n: int) -> np.ndarray:
        """``(rows, n)`` bool: every MuJoCo step up to each propagated step within the limits."""
        sub = fine.shape[1] // n
        ok = self.space.satisfies_bounds(fine) & np.all(np.isfinite(fine), axis=-1)
        per = ok.reshape(rows, n, sub).all(axis=2)
        return np.logical_and.accumulate(per, axis=1)
