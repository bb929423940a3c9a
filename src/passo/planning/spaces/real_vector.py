"""Bounded real vector spaces (OMPL's RealVectorStateSpace), Euclidean metric."""

from __future__ import annotations

import numpy as np

from passo.errors import InvalidArgument
from passo.planning.spaces.base import StateSpace


def random_linear_projection(dim: int, k: int, seed: int = 0) -> np.ndarray:
    """A ``(k, dim)`` matrix of orthonormal random rows (OMPL's RealVectorRandomLinearProjection).

    Seeded so that the same space always gets the same projection.
    """
    rng = np.random.default_rng(seed)
    m = rng.standard_normal((dim, k))
    q, _ = np.linalg.qr(m)
    return q[:, :k].T


class RealVectorSpace(StateSpace):
    """``R^n`` inside the box ``[low, high]``.

    Args:
        low: ``(n,)`` lower bounds.
        high: ``(n,)`` upper bounds, each strictly above its lower bound.
    """

    def __init__(self, low: object, high: object) -> None:
        self.low = np.asarray(low, dtype=float).reshape(-1)
        self.high = np.asarray(high, dtype=float).reshape(-1)
        if self.low.shape != self.high.shape or self.low.size == 0:
            raise InvalidArgument("low and high bounds must be non-empty and of equal length")
        if not (np.all(np.isfinite(self.low)) and np.all(np.isfinite(self.high))):
            raise InvalidArgument("real vector bounds must be finite")
        if np.any(self.high <= self.low):
            raise InvalidArgument("every upper bound must be above its lower bound")
        self.dim = int(self.low.size)
        if self.dim > 2:
            k = max(2, int(np.ceil(np.log(self.dim))))
            self._proj: np.ndarray | None = random_linear_projection(self.dim, k)
        else:
            self._proj = None

    @property
    def max_extent(self) -> float:
        """``sqrt(sum((high - low)^2))``."""
        return float(np.linalg.norm(self.high - self.low))

    def distance(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        d = np.asarray(a, dtype=float) - np.asarray(b, dtype=float)
        return np.sqrt(np.einsum("...i,...i->...", d, d))

    def interpolate(self, a: np.ndarray, b: np.ndarray, t: np.ndarray | float) -> np.ndarray:
        a = np.asarray(a, dtype=float)
        t = np.asarray(t, dtype=float)[..., None]
        return a + t * (np.asarray(b, dtype=float) - a)

    def sample_uniform(self, rng: np.random.Generator, n: int) -> np.ndarray:
        return rng.uniform(self.low, self.high, size=(n, self.dim))

    def sample_uniform_near(
        self, rng: np.random.Generator, centers: np.ndarray, distance: float
    ) -> np.ndarray:
        c = np.atleast_2d(centers)
        x = c + rng.uniform(-distance, distance, size=c.shape)
        return np.clip(x, self.low, self.high)

    def sample_gaussian(
        self, rng: np.random.Generator, centers: np.ndarray, std: float
    ) -> np.ndarray:
        c = np.atleast_2d(centers)
        return np.clip(c + rng.normal(0.0, std, size=c.shape), self.low, self.high)

    def enforce_bounds(self, x: np.ndarray) -> np.ndarray:
        return np.clip(x, self.low, self.high)

    def satisfies_bounds(self, x: np.ndarray, tol: float = 1e-9) -> np.ndarray:
        x = np.asarray(x, dtype=float)
        return np.all((x >= self.low - tol) & (x <= self.high + tol), axis=-1)

    def project(self, x: np.ndarray) -> np.ndarray:
        """Identity for up to 2 dimensions, else a random linear map to ``max(2, ceil(ln n))``."""
        x = np.asarray(x, dtype=float)
        if self._proj is None:
            return x
        return x @ self._proj.T
