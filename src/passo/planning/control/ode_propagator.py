"""A generic ODE propagator: ``x' = f(x, u)`` integrated by classical Runge-Kutta (RK4).

One propagation step of ``dt`` is ``substeps`` RK4 steps of ``h = dt / substeps``:

    k1 = f(x, u), k2 = f(x + h/2 k1, u), k3 = f(x + h/2 k2, u), k4 = f(x + h k3, u),
    x ← x + h/6 (k1 + 2 k2 + 2 k3 + k4),

all states of a batch at once (``f`` takes ``(N, dim)`` states and ``(N, m)`` controls).
Angles are wrapped after every step (``f`` is periodic in them).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from passo.errors import InvalidArgument
from passo.planning.control.control_space import RealVectorControlSpace
from passo.planning.control.phase_space import PhaseSpace
from passo.planning.control.propagator import StatePropagator

Dynamics = Callable[[np.ndarray, np.ndarray], np.ndarray]


def rk4_step(f: Dynamics, x: np.ndarray, u: np.ndarray, h: float) -> np.ndarray:
    """One classical Runge-Kutta step of ``x' = f(x, u)`` with step ``h`` (batched)."""
    k1 = f(x, u)
    k2 = f(x + 0.5 * h * k1, u)
    k3 = f(x + 0.5 * h * k2, u)
    k4 = f(x + h * k3, u)
    return x + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4)


class ODEPropagator(StatePropagator):
    """RK4 on user dynamics.

    Args:
        space, control_space: as :class:`StatePropagator`.
        dynamics: ``f(x (N, dim), u (N, m)) -> x' (N, dim)``.
        dt: propagation step [s].
        substeps: RK4 steps per propagation step (``>= 1``).
    """

    def __init__(self, space: PhaseSpace, control_space: RealVectorControlSpace,
                 dynamics: Dynamics, dt: float, *, substeps: int = 1) -> None:
        super().__init__(space, control_space, dt)
        if int(substeps) < 1:
            raise InvalidArgument(f"substeps must be >= 1, got {substeps}")
        self.dynamics = dynamics
        self.substeps = int(substeps)
        self.h = self.dt / self.substeps

    def _propagate(self, x0: np.ndarray, u: np.ndarray, steps: int) -> np.ndarray:
        out = np.empty((len(x0), steps, self.space.dim))
        x = x0.copy()
        for k in range(steps):
            for _ in range(self.substeps):
                x = rk4_step(self.dynamics, x, u, self.h)
            self.space.wrap(x)
            out[:, k] = x
        return out


def double_integrator(nq: int) -> Dynamics:
    """``q'' = u``: the dynamics of acceleration control, state ``[q, v]``, ``u (N, nq)``."""

    def f(x: np.ndarray, u: np.ndarray) -> np.ndarray:
        return np.concatenate([x[:, nq:], u], axis=1)

    return f
