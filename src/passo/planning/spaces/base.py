"""The state space interface every planner works on: batched, in numpy.

A state is a flat ``float`` vector of :attr:`StateSpace.dim` coordinates; a batch of states is
an ``(N, dim)`` array. Every operation takes batches (leading dimensions broadcast), so a
planner can measure, interpolate and sample hundreds of states per numpy call. This follows
OMPL's ``ompl::base::StateSpace`` (Şucan, Moll & Kavraki, "The Open Motion Planning Library",
IEEE RAM 2012) — distance, interpolate, bounds, maximum extent, a default projection — but
vectorized, which OMPL's one-state-at-a-time C++ API is not; that is why it is written here.
"""

from __future__ import annotations

import abc

import numpy as np

#: OMPL's ``magic::PROJECTION_DIMENSION_SPLITS``: cells per projected dimension.
PROJECTION_DIMENSION_SPLITS = 20.0


class StateSpace(abc.ABC):
    """A metric space of states stored as flat coordinate vectors.

    Attributes:
        dim: number of coordinates of a state (a quaternion counts 4).
    """

    dim: int

    @property
    @abc.abstractmethod
    def max_extent(self) -> float:
        """The largest distance between two states of the space (OMPL's getMaximumExtent)."""

    @abc.abstractmethod
    def distance(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        """Distances between broadcast batches ``a (..., dim)`` and ``b (..., dim)``."""

    @abc.abstractmethod
    def interpolate(self, a: np.ndarray, b: np.ndarray, t: np.ndarray | float) -> np.ndarray:
        """The state a fraction ``t`` of the way from ``a`` to ``b`` along the geodesic.

        ``t`` broadcasts against the leading dimensions of ``a`` and ``b``.
        """

    @abc.abstractmethod
    def sample_uniform(self, rng: np.random.Generator, n: int) -> np.ndarray:
        """``n`` states drawn uniformly, ``(n, dim)``."""

    @abc.abstractmethod
    def sample_uniform_near(
        self, rng: np.random.Generator, centers: np.ndarray, distance: float
    ) -> np.ndarray:
        """One state near each centre ``(n, dim)``, at most about ``distance`` away."""

    @abc.abstractmethod
    def sample_gaussian(
        self, rng: np.random.Generator, centers: np.ndarray, std: float
    ) -> np.ndarray:
        """One state per centre, displaced by a Gaussian of standard deviation ``std``."""

    @abc.abstractmethod
    def enforce_bounds(self, x: np.ndarray) -> np.ndarray:
        """States clipped/wrapped into the space (a copy)."""

    @abc.abstractmethod
    def satisfies_bounds(self, x: np.ndarray, tol: float = 1e-9) -> np.ndarray:
        """``(...,)`` bool: each state lies within the bounds."""

    @abc.abstractmethod
    def project(self, x: np.ndarray) -> np.ndarray:
        """The default projection (OMPL's default ProjectionEvaluator), ``(..., k)``."""

    # --- derived ------------------------------------------------------------------------------

    def projection_cell_sizes(self) -> np.ndarray:
        """Cell sizes of the default projection: projected range / 20 (OMPL's default)."""
        rng = np.random.default_rng(0)
        p = self.project(self.sample_uniform(rng, 2000))
        span = p.max(axis=0) - p.min(axis=0)
        span[span <= 0] = 1.0
        return span / PROJECTION_DIMENSION_SPLITS

    def as_states(self, x: object) -> np.ndarray:
        """``x`` as a float ``(N, dim)`` array (one state becomes ``(1, dim)``)."""
        a = np.asarray(x, dtype=float)
        if a.ndim == 1:
            a = a[None, :]
        if a.ndim != 2 or a.shape[1] != self.dim:
            from passo.errors import InvalidArgument

            raise InvalidArgument(
                f"states must have {self.dim} coordinates, got shape {a.shape}"
            )
        return a

    def path_length(self, path: np.ndarray) -> float:
        """The sum of distances between consecutive states of ``path (N, dim)``."""
        if len(path) < 2:
            return 0.0
        return float(np.sum(self.distance(path[:-1], path[1:])))
