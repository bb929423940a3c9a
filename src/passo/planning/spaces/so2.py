"""The rotation group SO(2): an angle in ``[-pi, pi)`` (OMPL's SO2StateSpace)."""

from __future__ import annotations

import numpy as np

from passo.planning.spaces.base import StateSpace


def wrap_angle(x: np.ndarray) -> np.ndarray:
    """Angles wrapped into ``[-pi, pi)``."""
    return (np.asarray(x, dtype=float) + np.pi) % (2.0 * np.pi) - np.pi


class SO2Space(StateSpace):
    """Planar rotations; the distance is the shorter way round, ``|wrap(b - a)|``."""

    dim = 1

    @property
    def max_extent(self) -> float:
        """``pi``: no two angles are further apart."""
        return float(np.pi)

    def distance(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        return np.abs(wrap_angle(np.asarray(b, dtype=float) - np.asarray(a, dtype=float)))[..., 0]

    def interpolate(self, a: np.ndarray, b: np.ndarray, t: np.ndarray | float) -> np.ndarray:
        a = np.asarray(a, dtype=float)
        d = wrap_angle(np.asarray(b, dtype=float) - a)
        return wrap_angle(a + np.asarray(t, dtype=float)[..., None] * d)

    def sample_uniform(self, rng: np.random.Generator, n: int) -> np.ndarray:
        return rng.uniform(-np.pi, np.pi, size=(n, 1))

    def sample_uniform_near(
        self, rng: np.random.Generator, centers: np.ndarray, distance: float
    ) -> np.ndarray:
        c = np.atleast_2d(centers)
        return wrap_angle(c + rng.uniform(-distance, distance, size=c.shape))

    def sample_gaussian(
        self, rng: np.random.Generator, centers: np.ndarray, std: float
    ) -> np.ndarray:
        c = np.atleast_2d(centers)
        return wrap_angle(c + rng.normal(0.0, std, size=c.shape))

    def enforce_bounds(self, x: np.ndarray) -> np.ndarray:
        return wrap_angle(x)

    def satisfies_bounds(self, x: np.ndarray, tol: float = 1e-9) -> np.ndarray:
        x = np.asarray(x, dtype=float)[..., 0]
        return (x >= -np.pi - tol) & (x <= np.pi + tol)

    def project(self, x: np.ndarray) -> np.ndarray:
        return np.asarray(x, dtype=float)
