"""Compound spaces (OMPL's CompoundStateSpace) and the rigid-body spaces SE(2), SE(3).

A compound state is the concatenation of its parts' coordinates; the distance is the weighted
sum of the parts' distances and the extent the weighted sum of their extents, as in OMPL.
SE(2) is ``R^2 x SO(2)`` (``x, y, yaw``) and SE(3) is ``R^3 x SO(3)``
(``x, y, z, qx, qy, qz, qw``), both with weights 1 and the position as default projection.
"""

from __future__ import annotations

import itertools
from collections.abc import Sequence

import numpy as np

from passo.errors import InvalidArgument
from passo.planning.spaces.base import StateSpace
from passo.planning.spaces.real_vector import RealVectorSpace
from passo.planning.spaces.so2 import SO2Space
from passo.planning.spaces.so3 import SO3Space


class CompoundSpace(StateSpace):
    """The product of several spaces.

    Args:
        parts: the component spaces, in coordinate order.
        weights: one positive weight per part (default 1 each).
        projection_part: the part whose default projection is the compound's (OMPL uses
            the first).
    """

    def __init__(
        self,
        parts: Sequence[StateSpace],
        weights: Sequence[float] | None = None,
        *,
        projection_part: int = 0,
    ) -> None:
        if not parts:
            raise InvalidArgument("a compound space needs at least one part")
        self.parts = list(parts)
        w = [1.0] * len(self.parts) if weights is None else [float(x) for x in weights]
        if len(w) != len(self.parts) or any(x <= 0 for x in w):
            raise InvalidArgument("a compound space needs one positive weight per part")
        self.weights = np.asarray(w)
        edges = np.cumsum([0] + [p.dim for p in self.parts])
        self.slices = [slice(int(a), int(b)) for a, b in itertools.pairwise(edges)]
        self.dim = int(edges[-1])
        self.projection_part = projection_part

    @property
    def max_extent(self) -> float:
        return float(sum(w * p.max_extent for w, p in zip(self.weights, self.parts)))

    def _split(self, x: np.ndarray) -> list[np.ndarray]:
        x = np.asarray(x, dtype=float)
        return [x[..., s] for s in self.slices]

    def distance(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        return sum(
            w * p.distance(pa, pb)
            for w, p, pa, pb in zip(self.weights, self.parts, self._split(a), self._split(b))
        )

    def interpolate(self, a: np.ndarray, b: np.ndarray, t: np.ndarray | float) -> np.ndarray:
        return np.concatenate(
            [p.interpolate(pa, pb, t) for p, pa, pb in zip(self.parts, self._split(a), self._split(b))],
            axis=-1,
        )

    def sample_uniform(self, rng: np.random.Generator, n: int) -> np.ndarray:
        return np.concatenate([p.sample_uniform(rng, n) for p in self.parts], axis=1)

    def sample_uniform_near(
        self, rng: np.random.Generator, centers: np.ndarray, distance: float
    ) -> np.ndarray:
        c = np.atleast_2d(centers)
        return np.concatenate(
            [p.sample_uniform_near(rng, c[:, s], distance) for p, s in zip(self.parts, self.slices)],
            axis=1,
        )

    def sample_gaussian(
        self, rng: np.random.Generator, centers: np.ndarray, std: float
    ) -> np.ndarray:
        c = np.atleast_2d(centers)
        return np.concatenate(
            [p.sample_gaussian(rng, c[:, s], std) for p, s in zip(self.parts, self.slices)], axis=1
        )

    def enforce_bounds(self, x: np.ndarray) -> np.ndarray:
        return np.concatenate(
            [p.enforce_bounds(xp) for p, xp in zip(self.parts, self._split(x))], axis=-1
        )

    def satisfies_bounds(self, x: np.ndarray, tol: float = 1e-9) -> np.ndarray:
        ok = [p.satisfies_bounds(xp, max(tol, 1e-6)) for p, xp in zip(self.parts, self._split(x))]
        return np.logical_and.reduce(ok)

    def project(self, x: np.ndarray) -> np.ndarray:
        i = self.projection_part
        return self.parts[i].project(np.asarray(x, dtype=float)[..., self.slices[i]])


class SE2Space(CompoundSpace):
    """Planar rigid-body poses ``x, y, yaw`` within position bounds ``low``, ``high`` (2,)."""

    def __init__(self, low: object, high: object) -> None:
        super().__init__([RealVectorSpace(low, high), SO2Space()])


class SE3Space(CompoundSpace):
    """Rigid-body poses ``x, y, z, qx, qy, qz, qw`` within position bounds (3,)."""

    def __init__(self, low: object, high: object) -> None:
        super().__init__([RealVectorSpace(low, high), SO3Space()])
