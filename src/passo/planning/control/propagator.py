"""State propagators (OMPL's ``StatePropagator``), batched: many states, one control each.

A propagator advances ``N`` states by ``steps`` propagation steps of :attr:`StatePropagator.dt`
seconds each, the control of each row held constant, and returns every intermediate state —
``(N, steps, dim)``, row ``i`` step ``k`` the state after ``k + 1`` steps — so that validity can
be checked at every propagated step (OMPL's ``propagateWhileValid``) without propagating again.
Since the control is constant, a row's first ``k`` states are those of a ``k``-step
propagation: rows of different durations are propagated together and cut afterwards.
"""

from __future__ import annotations

import abc

import numpy as np

from passo.errors import InvalidArgument
from passo.planning.control.control_space import RealVectorControlSpace
from passo.planning.control.phase_space import PhaseSpace


def check_step(dt: float, what: str = "propagation step") -> float:
    """``dt`` as a positive finite float; :class:`InvalidArgument` otherwise."""
    try:
        v = float(dt)
    except (TypeError, ValueError):
        raise InvalidArgument(f"{what} must be a number of seconds, got {dt!r}") from None
    if not (np.isfinite(v) and v > 0):
        raise InvalidArgument(f"{what} must be > 0 s, got {dt}")
    return v


class StatePropagator(abc.ABC):
    """Base of the propagators.

    Attributes:
        space: the :class:`PhaseSpace` of the states.
        control_space: the :class:`RealVectorControlSpace` of the controls.
        dt: one propagation step [s] (OMPL's propagation step size).
        calls, steps: counters (batched calls, state-steps propagated).
    """

    space: PhaseSpace
    control_space: RealVectorControlSpace
    dt: float

    def __init__(self, space: PhaseSpace, control_space: RealVectorControlSpace, dt: float) -> None:
        self.space = space
        self.control_space = control_space
        self.dt = check_step(dt)
        self.calls = 0
        self.steps = 0

    def propagate(self, x0: np.ndarray, u: np.ndarray, steps: int) -> np.ndarray:
        """Every state of ``steps`` propagation steps from ``x0 (N, dim)`` under ``u (N, m)``:
        ``(N, steps, dim)``."""
        x0 = np.atleast_2d(np.asarray(x0, dtype=float))
        u = np.atleast_2d(np.asarray(u, dtype=float))
        if len(u) == 1 and len(x0) > 1:
            u = np.repeat(u, len(x0), axis=0)
        if u.shape != (len(x0), self.control_space.dim):
            raise InvalidArgument(f"controls must be ({len(x0)}, {self.control_space.dim}), got {u.shape}")
        steps = int(steps)
        if steps < 1:
            raise InvalidArgument(f"a propagation needs at least one step, got {steps}")
        self.calls += 1
        self.steps += len(x0) * steps
        return self._propagate(x0, u, steps)

    @abc.abstractmethod
    def _propagate(self, x0: np.ndarray, u: np.ndarray, steps: int) -> np.ndarray:
        """``(N, steps, dim)`` states after each step (inputs checked)."""

    def propagate_one(self, x0: np.ndarray, u: np.ndarray, steps: int) -> np.ndarray:
        """The state after ``steps`` steps from one state (OMPL's callback signature)."""
        return self.propagate(np.asarray(x0)[None], np.asarray(u)[None], steps)[0, -1]
