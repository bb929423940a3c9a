"""Swing foot trajectories: lift, clear what is under the path, land flat.

The sole stays flat (roll = pitch = 0) and its yaw and horizontal position follow a quintic
smoothstep ``σ(u) = 10u³ − 15u⁴ + 6u⁵`` (zero velocity and acceleration at both ends, so the
foot leaves and lands without a jerk in position). The horizontal motion runs over the middle
``[r, 1 − r]`` of the phase while the foot rises during the first half and descends during
the second (``h σ(2τ)`` then ``h σ(2 − 2τ)``), so it is already off the floor when it starts
moving and lands vertically. The apex ``h`` is the step height, raised where the floor map's
height under the sole footprint along the path (plus a clearance) asks for more.

**Passing the stance leg.** A straight path between two valid footholds can still bring the
swing leg into the stance leg on the way (a foot crossing close in front of the other, or
turning its heel in as it goes). With the robot's
:class:`~passo.robot.leg_clearance.LegClearanceTable` the path bends outward, away from the
stance foot, by ``e λ(τ)`` — as the foot rises, so it leaves and lands where it was planned —
with the least ``e`` for which the lateral distance (in the stance sole's frame) is at least
what the legs need wherever the foot is at least half lifted (:func:`outward_bulge`); below
that the foot is within 5 % of the path's ends, whose footholds the footstep limits cleared.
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


def lift_at_progress(u: np.ndarray, r: float = LIFT_FRACTION) -> np.ndarray:
    """The lift ``λ`` when the horizontal progress is ``u`` (rising half of the swing for
    ``u ≤ ½``, falling half after)."""
    tau = np.linspace(0.0, 1.0, 401)
    sig, lift = swing_profile(tau, r)
    u = np.asarray(u, dtype=float)
    first = tau <= 0.5
    up = np.interp(u, sig[first], lift[first])
    down = np.interp(u, sig[~first], lift[~first])
    return np.where(u <= 0.5, up, down)


def outward_direction(stance: np.ndarray, swing_side: str) -> np.ndarray:
    """``(2,)`` world direction away from the stance foot, across it (its sole's ±y axis)."""
    c, s = np.cos(stance[3]), np.sin(stance[3])
    sign = 1.0 if swing_side == "left" else -1.0
    return sign * np.array([-s, c])


def outward_bulge(stance: np.ndarray, swing_side: str, p_from: np.ndarray, p_to: np.ndarray, legs: Any,
                  samples: int = 101, r: float = LIFT_FRACTION) -> float:
    """The least outward bend ``e`` [m] of a swing path that keeps the legs apart (module docstring).

    Args:
        stance: the stance sole's pose ``(x, y, z, yaw)``.
        swing_side: ``"left"`` or ``"right"``.
        p_from, p_to: the swing sole's start and landing poses.
        legs: a :class:`~passo.robot.leg_clearance.LegClearanceTable` (its ``swing`` need).
    """
    tau = np.linspace(0.0, 1.0, samples)
    sig, lift = swing_profile(tau, r)
    keep = lift >= 0.5
    sig, lift = sig[keep], lift[keep]
    xy = p_from[:2] + sig[:, None] * (p_to[:2] - p_from[:2])
    yaw = p_from[3] + sig * wrap_angle(p_to[3] - p_from[3])
    c, s = np.cos(stance[3]), np.sin(stance[3])
    rel = xy - stance[:2]
    sign = 1.0 if swing_side == "left" else -1.0
    dx = c * rel[:, 0] + s * rel[:, 1]
    dy = sign * (-s * rel[:, 0] + c * rel[:, 1])
    dt = sign * wrap_angle(yaw - stance[3])
    need = legs.min_lateral(dx, dt, swing=True)
    short = np.isfinite(need) & (need > dy)  # inf: no width clears it (not the path's business)
    if not short.any():
        return 0.0
    return float(np.max((need[short] - dy[short]) / lift[short]))


def obstacle_height_along(floor_map: Any, p_from: np.ndarray, p_to: np.ndarray, sole: np.ndarray,
                          samples: int = 24, *, bulge: float = 0.0,
                          outward: np.ndarray | None = None) -> np.ndarray:
    """Highest floor-map height under the sole footprint at ``samples`` points of the path.

    Returns ``(samples,)`` heights [m] (``-inf`` where the map has no height); the path is the
    horizontal interpolation used by :func:`swing_trajectory` (bent ``bulge`` along ``outward``).
    """
    u = np.linspace(0.0, 1.0, samples)
    xy = p_from[:2] + u[:, None] * (p_to[:2] - p_from[:2])
    if bulge > 0.0 and outward is not None:
        xy = xy + bulge * lift_at_progress(u)[:, None] * np.asarray(outward, dtype=float)[None, :]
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
                sole: np.ndarray | None = None, clearance: float = 0.01, bulge: float = 0.0,
                outward: np.ndarray | None = None) -> float:
    """The swing apex above the straight line between the two soles [m] that clears the map."""
    h = float(step_height)
    if floor_map is None or sole is None:
        return h
    samples = 24
    obstacle = obstacle_height_along(floor_map, p_from, p_to, sole, samples, bulge=bulge, outward=outward)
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


def swing_trajectory(p_from: np.ndarray, p_to: np.ndarray, tau: np.ndarray, apex: float, *,
                     bulge: float = 0.0, outward: np.ndarray | None = None) -> np.ndarray:
    """Sole-centre poses ``(n, 4)`` ``x, y, z, yaw`` of a swing at normalized times ``tau``,
    bent ``bulge λ(τ)`` [m] along the unit vector ``outward`` (:func:`outward_bulge`)."""
    p_from = np.asarray(p_from, dtype=float)
    p_to = np.asarray(p_to, dtype=float)
    sig, lift = swing_profile(tau)
    out = np.empty((len(sig), 4))
    out[:, :3] = p_from[:3] + sig[:, None] * (p_to[:3] - p_from[:3])
    out[:, 2] += apex * lift
    if bulge > 0.0 and outward is not None:
        out[:, :2] += bulge * lift[:, None] * np.asarray(outward, dtype=float)[None, :]
    out[:, 3] = p_from[3] + sig * wrap_angle(p_to[3] - p_from[3])
    return out


APEX_FACTORS = (1.0, 0.75, 0.5, 0.35, 0.25)
"""The fractions of the apex :func:`clear_apex` tries, highest first."""


def clear_apex(slack: Any, apex: float, least: float) -> float:
    """The highest apex among ``apex ×`` :data:`APEX_FACTORS` (not below ``least``, what the
    floor map asks) for which ``slack(apex)`` — the legs' least clearance slack over the swing
    [m] — is not negative; ``apex`` when none is.

    A swing walked with the CoM lowered (a long or turned step the legs reach only that way)
    flexes the hip further for the same foot height, and the thigh can meet the pelvis; a lower
    swing flexes it less (and the fit then needs to lower the CoM less).
    """
    for k in APEX_FACTORS:
        a = max(float(least), k * float(apex))
        if float(slack(a)) >= 0.0:
            return a
        if a <= least:
            break
    return float(apex)
