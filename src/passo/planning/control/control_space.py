"""Control spaces: bounded real vectors (OMPL's ``RealVectorControlSpace``).

A control is a flat ``float`` vector of :attr:`RealVectorControlSpace.dim` values, held
constant over a control duration; a batch of controls is an ``(N, dim)`` array. ``kind`` says
what the values are: joint torques [N m], accelerations [rad/s², m/s²] or velocity commands
[rad/s, m/s] — the propagator decides what it does with them.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from passo.errors import InvalidArgument, UnknownName

#: what a control vector can mean
CONTROL_TYPES = ("torque", "acceleration", "velocity")


def check_control_type(kind: str) -> str:
    """``kind`` lower-cased if it is one of :data:`CONTROL_TYPES`; :class:`UnknownName` otherwise."""
    k = str(kind).strip().lower()
    if k not in CONTROL_TYPES:
        raise UnknownName("control type", kind, CONTROL_TYPES)
    return k


class RealVectorControlSpace:
    """Controls in the box ``[low, high]`` (equal bounds: a fixed value).

    Args:
        low, high: ``(m,)`` bounds.
        kind: ``"torque"``, ``"acceleration"`` or ``"velocity"``.
        names: optional names of the values (joint names), for files.

    Raises:
        InvalidArgument: a lower bound above its upper bound, bounds not finite or of
            different lengths.
        UnknownName: an unknown ``kind``.
    """

    def __init__(self, low: Sequence[float] | np.ndarray, high: Sequence[float] | np.ndarray,
                 kind: str = "torque", names: Sequence[str] | None = None) -> None:
        self.low = np.asarray(low, dtype=float).reshape(-1)
        self.high = np.asarray(high, dtype=float).reshape(-1)
        if self.low.shape != self.high.shape or self.low.size == 0:
            raise InvalidArgument("control bounds low and high must be non-empty and of equal length")
        if not (np.all(np.isfinite(self.low)) and np.all(np.isfinite(self.high))):
            raise InvalidArgument("control bounds must be finite numbers")
        bad = np.flatnonzero(self.low > self.high)
        if len(bad):
            i = int(bad[0])
            raise InvalidArgument(
                f"control bound {i}: lower {self.low[i]:g} > upper {self.high[i]:g}; "
                "give low <= high for every control value")
        self.kind = check_control_type(kind)
        self.dim = int(self.low.size)
        self.names = list(names) if names is not None else [f"u{i}" for i in range(self.dim)]
        if len(self.names) != self.dim:
            raise InvalidArgument(f"{len(self.names)} control names for {self.dim} controls")

    def sample_uniform(self, rng: np.random.Generator, n: int) -> np.ndarray:
        """``n`` controls drawn uniformly in the box, ``(n, dim)``."""
        return rng.uniform(self.low, self.high, size=(n, self.dim))

    def satisfies_bounds(self, u: np.ndarray, tol: float = 1e-12) -> np.ndarray:
        """``(...,)`` bool: each control lies in the box."""
        u = np.asarray(u, dtype=float)
        return np.all((u >= self.low - tol) & (u <= self.high + tol), axis=-1)

    def zero(self) -> np.ndarray:
        """The control nearest zero inside the box."""
        return np.clip(np.zeros(self.dim), self.low, self.high)
