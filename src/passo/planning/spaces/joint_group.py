"""The configuration space of a robot joint group: bounded joints plus wrapping ones.

Revolute and prismatic joints are bounded intervals; continuous joints are angles in
``[-pi, pi)`` that wrap. The metric is Euclidean with the continuous coordinates' differences
taken the short way round (a flat torus factor), so nearest neighbours and interpolation are
correct across the ``±pi`` seam. This is OMPL's compound of a RealVectorStateSpace and SO(2)s,
kept in one class so that distance, interpolation and sampling stay single numpy calls.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from passo.errors import InvalidArgument
from passo.planning.spaces.base import StateSpace
from passo.planning.spaces.real_vector import random_linear_projection
from passo.planning.spaces.so2 import wrap_angle


class JointGroupSpace(StateSpace):
    """Joint positions of a group, in the group's joint order.

    Args:
        joint_names: the group's joints.
        lower, upper: per-joint bounds [rad or m]; ignored for continuous joints.
        continuous: per joint, whether it is continuous (wraps at ``±pi``).
    """

    def __init__(
        self,
        joint_names: Sequence[str],
        lower: object,
        upper: object,
        continuous: object = None,
    ) -> None:
        self.joint_names = list(joint_names)
        n = len(self.joint_names)
        if n == 0:
            raise InvalidArgument("a joint group space needs at least one joint")
        self.continuous = (
            np.zeros(n, bool) if continuous is None else np.asarray(continuous, bool).reshape(n)
        )
        lo = np.asarray(lower, dtype=float).reshape(n).copy()
        hi = np.asarray(upper, dtype=float).reshape(n).copy()
        lo[self.continuous] = -np.pi
        hi[self.continuous] = np.pi
        bad = ~(np.isfinite(lo) & np.isfinite(hi) & (hi > lo))
        if np.any(bad):
            names = ", ".join(np.asarray(self.joint_names)[bad])
            raise InvalidArgument(
                f"joints without finite limits (upper > lower): {names}; give them limits in "
                "the URDF or mark them continuous"
            )
        self.low, self.high = lo, hi
        self.dim = n
        self._wraps = bool(self.continuous.any())  # else no wrapping at all (the common arm)
        self._lo_tol, self._hi_tol = lo - 1e-9, hi + 1e-9  # satisfies_bounds' default tol
        k = max(2, int(np.ceil(np.log(n)))) if n > 2 else n
        self._proj = random_linear_projection(n, k) if n > 2 else None

    @property
    def max_extent(self) -> float:
        span = np.where(self.continuous, np.pi, self.high - self.low)
        return float(np.linalg.norm(span))

    def difference(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        """``b - a`` with continuous joints the short way round."""
        d = np.asarray(b, dtype=float) - np.asarray(a, dtype=float)
        return np.where(self.continuous, wrap_angle(d), d) if self._wraps else d

    def distance(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        d = self.difference(a, b)
        return np.sqrt(np.einsum("...i,...i->...", d, d))

    def interpolate(self, a: np.ndarray, b: np.ndarray, t: np.ndarray | float) -> np.ndarray:
        a = np.asarray(a, dtype=float)
        x = a + np.asarray(t, dtype=float)[..., None] * self.difference(a, b)
        return np.where(self.continuous, wrap_angle(x), x) if self._wraps else x

    def sample_uniform(self, rng: np.random.Generator, n: int) -> np.ndarray:
        return rng.uniform(self.low, self.high, size=(n, self.dim))

    def sample_uniform_near(
        self, rng: np.random.Generator, centers: np.ndarray, distance: float
    ) -> np.ndarray:
        c = np.atleast_2d(centers)
        return self.enforce_bounds(c + rng.uniform(-distance, distance, size=c.shape))

    def sample_gaussian(
        self, rng: np.random.Generator, centers: np.ndarray, std: float
    ) -> np.ndarray:
        c = np.atleast_2d(centers)
        return self.enforce_bounds(c + rng.normal(0.0, std, size=c.shape))

    def enforce_bounds(self, x: np.ndarray) -> np.ndarray:
        x = np.asarray(x, dtype=float)
        if not self._wraps:
            return np.clip(x, self.low, self.high)
        return np.where(self.continuous, wrap_angle(x), np.clip(x, self.low, self.high))

    def satisfies_bounds(self, x: np.ndarray, tol: float = 1e-9) -> np.ndarray:
        x = np.asarray(x, dtype=float)
        if tol == 1e-9:
            ok = (x >= self._lo_tol) & (x <= self._hi_tol)
        else:
            ok = (x >= self.low - tol) & (x <= self.high + tol)
        return (ok | self.continuous if self._wraps else ok).all(axis=-1)

    def project(self, x: np.ndarray) -> np.ndarray:
        x = np.asarray(x, dtype=float)
        if self._proj is None:
            return x
        return x @ self._proj.T
