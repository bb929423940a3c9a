"""State spaces with velocities: positions (any passo space) and their bounded velocities.

A state is ``[positions..., velocities...]``: a :class:`PhaseSpace` is the compound (OMPL's
``CompoundStateSpace``) of a position space — a joint group, ``R^n``, SE(2) — and the box of
velocities ``|v_i| <= v_max_i``. Distance is ``d_pos + w · |v_a - v_b|`` (OMPL's weighted
compound metric, ``w = velocity_weight``). Angles (SO(2) parts, continuous joints) wrap, and
:meth:`PhaseSpace.wrap` wraps them without clipping anything else, so that a propagated state
outside the velocity or joint limits stays outside and fails the bounds check.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from passo.errors import InvalidArgument, OutOfBounds
from passo.planning.spaces.base import StateSpace
from passo.planning.spaces.compound import CompoundSpace
from passo.planning.spaces.joint_group import JointGroupSpace
from passo.planning.spaces.real_vector import RealVectorSpace
from passo.planning.spaces.so2 import SO2Space, wrap_angle


def _angle_mask(space: StateSpace) -> np.ndarray:
    """``(dim,)`` bool: which coordinates of ``space`` are angles that wrap."""
    if isinstance(space, SO2Space):
        return np.ones(1, bool)
    if isinstance(space, JointGroupSpace):
        return np.asarray(space.continuous, bool).copy()
    if isinstance(space, CompoundSpace):
        return np.concatenate([_angle_mask(p) for p in space.parts])
    return np.zeros(space.dim, bool)


class PhaseSpace(CompoundSpace):
    """Positions and velocities.

    Args:
        positions: the position space (``n`` coordinates; a velocity per coordinate).
        velocity_limit: ``v_max > 0`` [rad/s, m/s], ``|v_i| <= v_max_i``: a scalar (one
            velocity per position coordinate, same limit) or one per velocity coordinate (a
            rigid body's velocities need not match its pose coordinates: a car's ``v, w``).
        velocity_weight: ``w`` of the velocity part in the metric (default 0.5: a second of
            motion at ``v`` counts half as much as the position it reaches).
        velocity_names: names of the velocity coordinates (default ``v0, v1, …``).
    """

    def __init__(self, positions: StateSpace, velocity_limit: float | Sequence[float] | np.ndarray,
                 *, velocity_weight: float = 0.5,
                 velocity_names: Sequence[str] | None = None) -> None:
        vl = np.asarray(velocity_limit, dtype=float)
        n = positions.dim if vl.ndim == 0 else int(vl.size)
        vmax = np.broadcast_to(vl.reshape(-1) if vl.ndim else vl, (n,)).copy()
        if not np.all(np.isfinite(vmax) & (vmax > 0)):
            raise InvalidArgument(f"velocity limits must be positive numbers, got {vmax.tolist()}")
        if not velocity_weight > 0:
            raise InvalidArgument(f"velocity weight must be > 0, got {velocity_weight}")
        self.positions = positions
        self.velocities = RealVectorSpace(-vmax, vmax)
        super().__init__([positions, self.velocities], [1.0, float(velocity_weight)])
        self.nq = positions.dim
        self.nv = n
        self.velocity_limit = vmax
        self.angles = np.concatenate([_angle_mask(positions), np.zeros(n, bool)])
        names = getattr(positions, "joint_names", None)
        self.position_names = (list(names) if names is not None
                               else [f"x{i}" for i in range(self.nq)])
        self.velocity_names = (list(velocity_names) if velocity_names is not None
                               else [f"v_{p}" for p in self.position_names])

    @property
    def names(self) -> list[str]:
        """The coordinate names, positions then velocities."""
        return self.position_names + self.velocity_names

    def q(self, x: np.ndarray) -> np.ndarray:
        """The position part ``(..., n)``."""
        return np.asarray(x, dtype=float)[..., : self.nq]

    def v(self, x: np.ndarray) -> np.ndarray:
        """The velocity part ``(..., n)``."""
        return np.asarray(x, dtype=float)[..., self.nq :]

    def wrap(self, x: np.ndarray) -> np.ndarray:
        """Angles wrapped into ``[-pi, pi)``; nothing else changed (in place when possible)."""
        x = np.asarray(x, dtype=float)
        if self.angles.any():
            x[..., self.angles] = wrap_angle(x[..., self.angles])
        return x

    def project(self, x: np.ndarray) -> np.ndarray:
        """The position part's projection, with the velocities when there are at most two
        positions (a pendulum's phase plane: KPIECE's and PDST's cells must tell a swinging
        arm from a still one)."""
        x = np.asarray(x, dtype=float)
        p = self.positions.project(x[..., : self.nq])
        if self.nq <= 2 and self.nv == self.nq:
            return np.concatenate([p, x[..., self.nq :]], axis=-1)
        return p

    def check_state(self, x: np.ndarray, what: str = "start") -> np.ndarray:
        """``x`` as one state of the space; raises :class:`OutOfBounds` naming the first
        position or velocity outside its limits."""
        s = self.as_states(x)[0].copy()
        if not np.all(np.isfinite(s)):
            raise InvalidArgument(f"{what} state must be finite, got {s.tolist()}")
        v = self.v(s)
        bad = np.flatnonzero(np.abs(v) > self.velocity_limit + 1e-12)
        if len(bad):
            i = int(bad[0])
            raise OutOfBounds(
                f"{what} velocity {self.velocity_names[i]} = {v[i]:g} exceeds its limit "
                f"±{self.velocity_limit[i]:g}; give a {what} within the velocity limits")
        if not bool(self.positions.satisfies_bounds(self.q(s))):
            raise OutOfBounds(f"{what} position {np.round(self.q(s), 4).tolist()} is outside the "
                              "position bounds; give a state within the limits")
        return s
