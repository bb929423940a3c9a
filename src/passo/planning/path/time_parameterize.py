"""Time parameterization of a joint path under velocity and acceleration limits.

Each segment of the piecewise-linear path is traversed with a trapezoidal (or triangular)
profile of the path parameter ``s ∈ [0, 1]``, at rest at every vertex, so that every joint
``j`` with displacement ``Δ_j`` satisfies ``|q̇_j| = |Δ_j| ṡ ≤ v_j`` and
``|q̈_j| = |Δ_j| |s̈| ≤ a_j``: with ``ṡ_max = min_j v_j / |Δ_j|`` and
``s̈_max = min_j a_j / |Δ_j|`` the segment takes ``T = 1/ṡ_max + ṡ_max/s̈_max`` when the
cruise phase exists and ``T = 2 sqrt(1/s̈_max)`` otherwise (the minimum-time rest-to-rest
profile along a straight line). Stopping at vertices is what keeps a straight-line path
feasible at its corners; shortcut paths have few vertices.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from passo.errors import InvalidArgument
from passo.trajectory import JointTrajectory


def segment_profiles(
    delta: np.ndarray, vmax: np.ndarray, amax: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Per segment ``(M, n)`` displacements: ``(duration, ṡ_max, s̈_max)`` each ``(M,)``."""
    ad = np.abs(delta)
    with np.errstate(divide="ignore"):
        sd = np.min(np.where(ad > 0, vmax / ad, np.inf), axis=1)
        sdd = np.min(np.where(ad > 0, amax / ad, np.inf), axis=1)
    moving = np.isfinite(sd)
    sd = np.where(moving, sd, 1.0)
    sdd = np.where(moving, sdd, 1.0)
    cruise = sd * sd / sdd < 1.0  # distance to reach ṡ_max and stop again, below 1
    t = np.where(cruise, 1.0 / sd + sd / sdd, 2.0 * np.sqrt(1.0 / sdd))
    sd = np.where(cruise, sd, np.sqrt(sdd))
    return np.where(moving, t, 0.0), sd, sdd


def _s_of_t(t: np.ndarray, T: float, sd: float, sdd: float) -> np.ndarray:
    ta = sd / sdd
    s = np.where(
        t < ta,
        0.5 * sdd * t * t,
        np.where(t > T - ta, 1.0 - 0.5 * sdd * (T - t) ** 2, 0.5 * sdd * ta * ta + sd * (t - ta)),
    )
    return np.clip(s, 0.0, 1.0)


def time_parameterize(
    path: np.ndarray,
    velocity_limit: float | Sequence[float] | np.ndarray,
    acceleration_limit: float | Sequence[float] | np.ndarray,
    *,
    dt: float = 0.01,
    difference=None,
) -> tuple[np.ndarray, np.ndarray]:
    """Sample the timed path every ``dt`` [s]; return ``(time (N,), positions (N, n))``.

    Args:
        path: ``(K, n)`` joint positions.
        velocity_limit, acceleration_limit: ``(n,)`` positive limits [unit/s, unit/s²].
        dt: sampling period [s].
        difference: ``f(a, b) -> b - a`` (for wrapping joints); plain subtraction by default.
    """
    p = np.atleast_2d(np.asarray(path, dtype=float))
    n = p.shape[1]
    vmax = np.broadcast_to(np.asarray(velocity_limit, dtype=float), (n,))
    amax = np.broadcast_to(np.asarray(acceleration_limit, dtype=float), (n,))
    if not (np.all(vmax > 0) and np.all(amax > 0) and np.all(np.isfinite(vmax)) and np.all(np.isfinite(amax))):
        raise InvalidArgument("velocity and acceleration limits must be positive and finite")
    if dt <= 0:
        raise InvalidArgument(f"dt must be positive, got {dt}")
    if len(p) == 1:
        return np.zeros(1), p.copy()
    diff = (lambda a, b: b - a) if difference is None else difference
    delta = diff(p[:-1], p[1:])
    T, sd, sdd = segment_profiles(delta, vmax, amax)
    t_knots = np.concatenate([[0.0], np.cumsum(T)])
    total = t_knots[-1]
    times = np.arange(0.0, total, dt)
    times = np.append(times, total) if total - (times[-1] if len(times) else 0) > 1e-9 else times
    if len(times) == 0:
        times = np.zeros(1)
    seg = np.clip(np.searchsorted(t_knots, times, side="right") - 1, 0, len(T) - 1)
    q = np.empty((len(times), n))
    for k in np.unique(seg):
        m = seg == k
        s = _s_of_t(times[m] - t_knots[k], T[k], sd[k], sdd[k]) if T[k] > 0 else np.ones(m.sum())
        q[m] = p[k] + s[:, None] * delta[k]
    return times, q


def to_joint_trajectory(
    times: np.ndarray,
    positions: np.ndarray,
    group_joints: Sequence[str],
    *,
    base: np.ndarray | None = None,
    fixed: dict[str, float] | None = None,
) -> JointTrajectory:
    """A :class:`JointTrajectory` with the group's joints moving and ``fixed`` joints still.

    Args:
        base: ``(7,)`` root pose ``x, y, z, qx, qy, qz, qw`` (identity when omitted).
        fixed: the other actuated joints' positions; they become constant columns.
    """
    n = len(times)
    b = np.tile(np.array([0, 0, 0, 0, 0, 0, 1.0]) if base is None else np.asarray(base, float), (n, 1))
    names = list(group_joints)
    cols = [positions]
    if fixed:
        extra = [j for j in fixed if j not in names]
        names += extra
        cols.append(np.tile([fixed[j] for j in extra], (n, 1)))
    return JointTrajectory(time=times, base=b, joint_names=names, positions=np.hstack(cols))
