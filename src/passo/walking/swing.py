"""Swing foot trajectories: lift, clear what is under the path, land flat.

The sole stays flat (roll = pitch = 0) and its yaw and horizontal position follow a quintic
smoothstep ``σ(u) = 10u³ − 15u⁴ + 6u⁵`` (zero velocity and acceleration at both ends, so the
foot leaves and lands without a jerk in position). The horizontal motion runs over the middle
``[r, 1 − r]`` of the phase while the foot rises during the first half and descends during
the second (``h σ(2τ)`` then ``h σ(2 − 2τ)``), so it is already off the floor when it starts
moving and lands vertically. The apex ``h`` is the step height, raised where the floor map's
height under the sole footprint along the path (plus a clearance) asks for more.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from passo.walking.timeline import wrap_angle

LIFT_FRACTION = 0.1
"""Fraction ``r`` of the swing spent lifting (landing) before (after) moving horizontally."""


def smoothstep(u: np.ndarray) -> np.ndarray:
    """Quintic smoothstep on ``[0, 1]`` (clipped outside)."""
    u = np.clip(u, 0.0, 1.0)
    return u**3 * (10.0 - 15.0 * u + 6.0 * u**2)


def swing_profile(tau: np.ndarray, r: float = LIFT_FRACTION) -> tuple[np.ndarray, np.ndarray]:
    """Horizontal progress ``σ_h(τ)`` and normalized lift ``λ(τ) ∈ [0, 1]`` over ``τ ∈ [0, 1]``."""
    tau = np.asarray(tau, dtype=float)
    horizontal = smoothstep((tau - r) / (1.0 - 2.0 * r))
    lift = np.where(tau <= 0.5, smoothstep(2.0 * tau), smoothstep(2.0 - 2.0 * tau))
    return horizontal, lift


def obstacle_height_along(floor_map: Any, p_from: np.ndarray, p_to: np.ndarray, sole: np.ndarray,
                          samples: int = 24) -> np.ndarray:
    """Highest floor-map height under the sole footprint at ``samples`` points of the straight path.

    Returns ``(samples,)`` heights [m] (``-inf`` where the map has no height); the path is the
    horizontal interpolation used by :func:`swing_trajectory`.
    """
    u = np.linspace(0.0, 1.0, samples)
    xy = p_from[:2] + u[:, None] * (p_to[:2] - p_from[:2])
    yaw = p_from[3] + u * wrap_angle(p_to[3] - p_from[3])
    # The sole's corners, edge midpoints and centre, placed at each sample.
    sole = np.asarray(sole, dtype=float)
    probe = np.vstack([sole, 0.5 * (sole + np.roll(sole, -1, axis=0)), [[0.0, 0.0]]])
    c, s = np.cos(yaw), np.sin(yaw)
    rot = np.stack([np.stack([c, -s], axis=-1), np.stack([s, c], axis=-1)], axis=-2)  # (samples, 2, 2)
    pts = np.einsum("nij,kj->nki", rot, probe) + xy[:, None, :]
    h = np.asarray(floor_map.height_at(pts.reshape(-1, 2)), dtype=float).reshape(samples, -1)
    inside = np.asarray(floor_map.in_bounds(pts.reshape(-1, 2))).reshape(samples, -1)
    h = np.where(np.isfinite(h) & inside, h, -np.inf)
    return h.max(axis=1)


def apex_height(p_from: np.ndarray, p_to: np.ndarray, step_height: float, *, floor_map: Any = None,
                sole: np.ndarray | None = None, clearance: float = 0.01) -> float:
    """The swing apex above the straight line between the two soles [m] that clears the map."""
    h = float(step_height)
    if floor_map is None or sole is None:
        return h
    samples = 24
    obstacle = obstacle_height_along(floor_map, p_from, p_to, sole, samples)
    tau = np.linspace(0.0, 1.0, 200)
    sig, lift = swing_profile(tau)
    # Where the footprint is at path parameter u, the foot is at the τ with σ_h(τ) = u.
    u_of_tau = sig
    obs_tau = np.interp(u_of_tau, np.linspace(0.0, 1.0, samples), np.where(np.isfinite(obstacle), obstacle, -1e9))
    base = p_from[2] + sig * (p_to[2] - p_from[2])
    need = obs_tau + clearance - base
    # Only what rises above the sole's straight path is an obstacle (not the floor it leaves or
    # lands on); near lift-off and touch-down the sole is above its own step anyway.
    ok = (lift > 0.2) & (obs_tau > base + 1e-3)
    if np.any(ok):
        h = max(h, float(np.max(need[ok] / lift[ok])))
    return h


def swing_trajectory(p_from: np.ndarray, p_to: np.ndarray, tau: np.ndarray, apex: float) -> np.ndarray:
    """Sole-centre poses ``(n, 4)`` ``x, y, z, yaw`` of a swing at normalized times ``tau``."""
    p_from = np.asarray(p_from, dtype=float)
    p_to = np.asarray(p_to, dtype=float)
    sig, lift = swing_profile(tau)
    out = np.empty((len(sig), 4))
    out[:, :3] = p_from[:3] + sig[:, None] * (p_to[:3] - p_from[:3])
    out[:, 2] += apex * lift
    out[:, 3] = p_from[3] + sig * wrap_angle(p_to[3] - p_from[3])
    return out
