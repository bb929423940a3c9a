"""The rotation group SO(3) as unit quaternions ``qx, qy, qz, qw`` (OMPL's SO3StateSpace).

Distance is the angle ``acos(|<q1, q2>|)`` (half the rotation angle between the two, at most
``pi/2``, as OMPL measures it); interpolation is spherical linear interpolation on the shorter
arc; uniform sampling is Shoemake's (Graphics Gems III, 1992).
"""

from __future__ import annotations

import numpy as np

from passo.planning.spaces.base import StateSpace


def quat_normalize(q: np.ndarray) -> np.ndarray:
    """Unit quaternions (xyzw) of the same direction."""
    q = np.asarray(q, dtype=float)
    return q / np.linalg.norm(q, axis=-1, keepdims=True)


def quat_multiply(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Hamilton product ``a * b`` of xyzw quaternions (broadcast)."""
    ax, ay, az, aw = np.moveaxis(np.asarray(a, dtype=float), -1, 0)
    bx, by, bz, bw = np.moveaxis(np.asarray(b, dtype=float), -1, 0)
    return np.stack(
        [
            aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw,
            aw * bw - ax * bx - ay * by - az * bz,
        ],
        axis=-1,
    )


def quat_from_axis_angle(axis: np.ndarray, angle: np.ndarray | float) -> np.ndarray:
    """xyzw quaternions of rotations by ``angle`` [rad] about unit ``axis``."""
    half = 0.5 * np.asarray(angle, dtype=float)[..., None]
    return np.concatenate([np.asarray(axis) * np.sin(half), np.cos(half)], axis=-1)


def quat_random(rng: np.random.Generator, n: int) -> np.ndarray:
    """``n`` uniformly distributed unit quaternions (Shoemake)."""
    u1, u2, u3 = rng.random((3, n))
    a, b = np.sqrt(1.0 - u1), np.sqrt(u1)
    t2, t3 = 2.0 * np.pi * u2, 2.0 * np.pi * u3
    return np.stack([a * np.sin(t2), a * np.cos(t2), b * np.sin(t3), b * np.cos(t3)], axis=-1)


def _random_axes(rng: np.random.Generator, n: int) -> np.ndarray:
    v = rng.standard_normal((n, 3))
    return v / np.linalg.norm(v, axis=1, keepdims=True)


class SO3Space(StateSpace):
    """3D rotations, states are unit quaternions ``qx, qy, qz, qw``."""

    dim = 4

    @property
    def max_extent(self) -> float:
        """``pi / 2`` (the largest ``acos(|<q1,q2>|)``)."""
        return float(0.5 * np.pi)

    def distance(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        dq = np.abs(np.einsum("...i,...i->...", np.asarray(a, float), np.asarray(b, float)))
        return np.arccos(np.clip(dq, 0.0, 1.0))

    def interpolate(self, a: np.ndarray, b: np.ndarray, t: np.ndarray | float) -> np.ndarray:
        a = np.asarray(a, dtype=float)
        b = np.asarray(b, dtype=float)
        a, b = np.broadcast_arrays(a, b)
        dot = np.einsum("...i,...i->...", a, b)
        b = np.where((dot < 0)[..., None], -b, b)
        dot = np.abs(dot)
        theta = np.arccos(np.clip(dot, 0.0, 1.0))
        t = np.asarray(t, dtype=float)
        s = np.sin(theta)
        small = s < 1e-9
        safe = np.where(small, 1.0, s)
        wa = np.where(small, 1.0 - t, np.sin((1.0 - t) * theta) / safe)
        wb = np.where(small, t, np.sin(t * theta) / safe)
        return quat_normalize(wa[..., None] * a + wb[..., None] * b)

    def sample_uniform(self, rng: np.random.Generator, n: int) -> np.ndarray:
        return quat_random(rng, n)

    def sample_uniform_near(
        self, rng: np.random.Generator, centers: np.ndarray, distance: float
    ) -> np.ndarray:
        """A rotation by up to ``2 * distance`` about a random axis (uniform beyond ``pi/4``)."""
        c = np.atleast_2d(centers)
        n = len(c)
        if distance >= 0.25 * np.pi:
            return quat_random(rng, n)
        angle = 2.0 * distance * np.cbrt(rng.random(n))
        dq = quat_from_axis_angle(_random_axes(rng, n), angle)
        return quat_normalize(quat_multiply(c, dq))

    def sample_gaussian(
        self, rng: np.random.Generator, centers: np.ndarray, std: float
    ) -> np.ndarray:
        c = np.atleast_2d(centers)
        n = len(c)
        rotvec = rng.normal(0.0, 2.0 * std, size=(n, 3))
        angle = np.linalg.norm(rotvec, axis=1)
        axis = np.where(angle[:, None] > 1e-12, rotvec / np.maximum(angle, 1e-12)[:, None], [1.0, 0, 0])
        return quat_normalize(quat_multiply(c, quat_from_axis_angle(axis, angle)))

    def enforce_bounds(self, x: np.ndarray) -> np.ndarray:
        return quat_normalize(x)

    def satisfies_bounds(self, x: np.ndarray, tol: float = 1e-6) -> np.ndarray:
        return np.abs(np.linalg.norm(np.asarray(x, float), axis=-1) - 1.0) <= tol

    def project(self, x: np.ndarray) -> np.ndarray:
        """The vector part of the shorter-hemisphere quaternion."""
        x = np.asarray(x, dtype=float)
        sign = np.where(x[..., 3:4] < 0, -1.0, 1.0)
        return (x * sign)[..., :3]
