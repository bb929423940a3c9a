"""Goal regions with tolerances in position and, optionally, in velocity (OMPL's GoalRegion).

A state ``x`` is in the region when ``d_pos(q, q_goal) <= position_tolerance`` and, when a goal
velocity is given, ``|v - v_goal| <= velocity_tolerance``. Planners steer by
:meth:`GoalRegion.distance`, ``d_pos + (position_tolerance / velocity_tolerance) · |v - v_goal|``,
which is at most twice the position tolerance inside the region.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from passo.errors import InvalidArgument
from passo.planning.control.phase_space import PhaseSpace


class GoalRegion:
    """The states near a goal position (and velocity).

    Args:
        space: the :class:`PhaseSpace`.
        position: ``(n,)`` goal position.
        position_tolerance: ``> 0``, in the position space's metric [rad, m].
        velocity: ``(nv,)`` goal velocity, or ``None`` (any velocity).
        velocity_tolerance: ``> 0`` [rad/s, m/s] (needed with ``velocity``).

    Raises:
        InvalidArgument: a tolerance ``<= 0``, wrong sizes.
    """

    def __init__(self, space: PhaseSpace, position: Sequence[float] | np.ndarray,
                 position_tolerance: float, *, velocity: Sequence[float] | np.ndarray | None = None,
                 velocity_tolerance: float | None = None) -> None:
        self.space = space
        self.position = np.asarray(position, dtype=float).reshape(-1)
        if self.position.shape != (space.nq,):
            raise InvalidArgument(f"goal position needs {space.nq} values, got {self.position.size}")
        if not (np.isfinite(position_tolerance) and position_tolerance > 0):
            raise InvalidArgument(f"goal tolerance must be > 0, got {position_tolerance}")
        self.position_tolerance = float(position_tolerance)
        self.velocity = None if velocity is None else np.asarray(velocity, dtype=float).reshape(-1)
        if self.velocity is not None:
            if self.velocity.shape != (space.nv,):
                raise InvalidArgument(f"goal velocity needs {space.nv} values, got {self.velocity.size}")
            if velocity_tolerance is None or not (np.isfinite(velocity_tolerance) and velocity_tolerance > 0):
                raise InvalidArgument(f"goal velocity tolerance must be > 0, got {velocity_tolerance}")
        self.velocity_tolerance = None if velocity_tolerance is None else float(velocity_tolerance)

    def position_distance(self, x: np.ndarray) -> np.ndarray:
        """``(N,)`` position distance to the goal."""
        return np.asarray(self.space.positions.distance(self.space.q(np.atleast_2d(x)), self.position))

    def velocity_error(self, x: np.ndarray) -> np.ndarray:
        """``(N,)`` ``|v - v_goal|`` (zeros without a goal velocity)."""
        x = np.atleast_2d(x)
        if self.velocity is None:
            return np.zeros(len(x))
        return np.linalg.norm(self.space.v(x) - self.velocity, axis=-1)

    def distance(self, x: np.ndarray) -> np.ndarray:
        """``(N,)`` distance the planners steer by (0 at the goal)."""
        d = self.position_distance(x)
        if self.velocity is not None:
            assert self.velocity_tolerance is not None
            d = d + self.position_tolerance / self.velocity_tolerance * self.velocity_error(x)
        return d

    def satisfied(self, x: np.ndarray) -> np.ndarray:
        """``(N,)`` bool: inside the region."""
        ok = self.position_distance(x) <= self.position_tolerance
        if self.velocity is not None:
            assert self.velocity_tolerance is not None
            ok &= self.velocity_error(x) <= self.velocity_tolerance
        return ok

    def state(self) -> np.ndarray:
        """The goal as one state (the goal velocity, or zero)."""
        v = self.velocity if self.velocity is not None else np.zeros(self.space.nv)
        return np.concatenate([self.position, v])

    def sample(self, rng: np.random.Generator, n: int) -> np.ndarray:
        """``n`` states of the region's core: the goal position, and the goal velocity or a
        velocity drawn uniformly within the limits (goal bias samples)."""
        x = np.repeat(self.state()[None], n, axis=0)
        if self.velocity is None:
            x[:, self.space.nq :] = self.space.velocities.sample_uniform(rng, n)
        return x

    def to_dict(self) -> dict[str, object]:
        """The region as in ``path.json``."""
        return {"position": self.position.tolist(), "position_tolerance": self.position_tolerance,
                "velocity": None if self.velocity is None else self.velocity.tolist(),
                "velocity_tolerance": self.velocity_tolerance}
