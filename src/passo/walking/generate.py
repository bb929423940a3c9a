"""``generate(plan, spec, params)``: a footstep plan → a :class:`CentroidalPlan`.

Both generators fill the same timeline (:mod:`passo.walking.timeline`); this module samples
them at the control rate, adds the swing feet (:mod:`passo.walking.swing`), the CoM height
above the floor and the pelvis yaw (the mean of the two feet's yaws, which the swing
interpolates smoothly).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from passo.errors import UnknownName, WalkingError
from passo.walking.centroidal_plan import CentroidalPlan
from passo.walking.lip import G
from passo.walking.lipm_generator import lipm_pattern
from passo.walking.params import GENERATOR_NAMES, WalkingParams
from passo.walking.preview_generator import preview_pattern
from passo.walking.swing import (
    apex_height,
    clear_apex,
    outward_bulge,
    outward_direction,
    swing_trajectory,
)
from passo.walking.timeline import SIDES, build_timeline, footstep_arrays, support_mask, wrap_angle


def _soles(plan: Any, spec: Any) -> dict[str, np.ndarray]:
    if spec is not None and getattr(spec, "legs", None):
        return {s: np.asarray(spec.legs[s].sole, dtype=float) for s in SIDES}
    feet = getattr(plan, "feet", None)
    if feet:
        return {s: np.asarray(feet[s]["sole"], dtype=float) for s in SIDES}
    raise WalkingError("the sole polygons are unknown: pass the robot's HumanoidSpec (spec) "
                       "or a footstep plan with 'feet'")


def _slices(time: np.ndarray, starts: list[float]) -> list[slice]:
    """The tick slices of consecutive intervals starting at ``starts`` (the last one runs to the end)."""
    i = np.searchsorted(time, np.asarray(starts) - 1e-9, side="left")
    i[0] = 0
    ends = np.r_[i[1:], len(time)]
    return [slice(int(a), int(b)) for a, b in zip(i, ends, strict=True)]


def _smooth_knots(t: np.ndarray, kt: np.ndarray, kz: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Height through knots ``(kt, kz)`` by quintic smoothsteps (C², at rest at every knot):
    the CoM rises and sinks with the stance without a kink (steps up and down)."""
    z = np.interp(t, kt, kz)
    v = np.zeros_like(t)
    a = np.zeros_like(t)
    seg = np.clip(np.searchsorted(kt, t, side="right") - 1, 0, len(kt) - 2) if len(kt) > 1 else None
    if seg is None:
        return z, v, a
    t0, t1 = kt[seg], kt[seg + 1]
    h = np.maximum(t1 - t0, 1e-12)
    u = np.clip((t - t0) / h, 0.0, 1.0)
    dz = kz[seg + 1] - kz[seg]
    z = kz[seg] + dz * u**3 * (10 - 15 * u + 6 * u**2)
    v = dz * 30 * u**2 * (1 - u) ** 2 / h
    a = dz * 60 * u * (1 - u) * (1 - 2 * u) / h**2
    return z, v, a


def _time_grid(t_end: float, dt: float) -> np.ndarray:
    n = int(np.floor(t_end / dt + 1e-9))
    t = np.arange(n + 1) * dt
    if t_end - t[-1] > 1e-9:
        t = np.append(t, t[-1] + dt)
    return t


def generate(plan: Any, spec: Any = None, params: WalkingParams | None = None, *,
             floor_map: Any = None, com_height: float | None = None,
             step_scale: Mapping[int, float] | None = None,
             step_lower: Mapping[int, float] | None = None) -> CentroidalPlan:
    """The CoM, ZMP and feet of a walk over a footstep plan.

    Args:
        plan: a :class:`~passo.footsteps.FootstepPlan` or a list of footsteps (sole-centre poses;
            the first two the start stance, the last two the goal stance).
        spec: the robot's :class:`~passo.robot.HumanoidSpec` (sole polygons, leg length); may be
            ``None`` when ``plan`` carries ``feet`` and the heights are given.
        params: :class:`WalkingParams` (``generator`` picks ``"lipm"`` or ``"preview"``).
        floor_map: a :class:`~passo.world.FloorMap` whose heights the swing feet clear.
        com_height: ``z_c`` [m] when ``params.com_height`` is ``None`` (the whole-body stage
            passes the robot's); else ``spec.leg_length``.
        step_scale: footstep index → factor stretching that step's single support (a step the
            legs must swing fast takes longer).
        step_lower: footstep index → how much lower [m] the CoM goes during that step (a long
            step reaches further with the pelvis lower; negative: higher, for a leg whose
            ankle or knee limit binds while bent).

    Returns:
        The :class:`CentroidalPlan` at ``params.control_rate``.

    Raises:
        UnknownName: unknown generator. WalkingError: a malformed footstep list.
    """
    params = params or WalkingParams()
    if params.generator not in GENERATOR_NAMES:
        raise UnknownName("walking generator", params.generator, GENERATOR_NAMES)
    sides, poses = footstep_arrays(plan)
    soles = _soles(plan, spec)
    leg = float(getattr(spec, "leg_length", 0.0) or 0.0)
    z_c = params.com_height or com_height or leg
    if not z_c or z_c <= 0:
        raise WalkingError("the CoM height is unknown: set walking.com_height or pass the robot's spec")
    step_height = params.step_height or (0.12 * leg if leg > 0 else 0.03)
    dt = params.dt
    if params.zmp_inward is None:
        half_width = min(float(np.ptp(soles[s][:, 1])) / 2 for s in SIDES)
        params = params.with_(zmp_inward=max(0.0, 0.8 * (half_width - params.zmp_margin)))
    phases = build_timeline(sides, poses, single=params.single_support, double=params.double_support,
                            start=params.start_duration, stop=params.stop_duration, single_scale=step_scale)

    if params.generator == "lipm":
        phases, segments = lipm_pattern(phases, soles, params, z_c)
        time = _time_grid(phases[-1].t1, dt)
        com = np.empty((len(time), 2))
        vel = np.empty_like(com)
        acc = np.empty_like(com)
        zmp_ref = np.empty_like(com)
        for sl, (t0, _, ev) in zip(_slices(time, [sg[0] for sg in segments]), segments, strict=True):
            if sl.stop > sl.start:
                com[sl], vel[sl], acc[sl], zmp_ref[sl] = ev(time[sl] - t0)
        zmp = com - z_c / G * acc
    else:
        time = _time_grid(phases[-1].t1, dt)
        com, vel, acc, zmp, zmp_ref = preview_pattern(phases, time, dt, z_c, horizon_s=params.preview_horizon,
                                                      q_e=params.preview_qe, r=params.preview_r,
                                                      inward=float(params.zmp_inward or 0.0))

    n = len(time)
    slices = _slices(time, [p.t0 for p in phases])
    feet = {s: np.empty((n, 4)) for s in SIDES}
    support = np.empty(n, dtype=np.int64)
    step = np.empty(n, dtype=np.int64)
    floor_knots_t, floor_knots_z = [], []
    apexes, bulges, lowered_swings = [], {}, []
    clearance = getattr(spec, "leg_clearance", None)
    legs = getattr(clearance, "table", clearance)  # the legs' needs (measured on first use)
    previous = None
    for m, ph in zip(slices, phases, strict=True):
        support[m] = support_mask(ph.support)
        if previous == "single" and ph.kind == "single" and m.stop > m.start:
            # no double support (the thesis' instantaneous exchange): at the exchange tick
            # the landing foot is down and the other not yet lifted
            support[m.start] = support_mask(SIDES)
        previous = ph.kind
        step[m] = ph.step
        for s in SIDES:
            feet[s][m] = ph.poses[s]
        if ph.kind == "single" and ph.swing is not None and ph.target is not None:
            src = ph.poses[ph.swing]
            stance = ph.poses[ph.support[0]]
            outward = outward_direction(stance, ph.swing)
            bulge = outward_bulge(stance, ph.swing, src, ph.target, legs) if legs is not None else 0.0
            if bulge > 0.0:
                bulges[ph.step] = bulge
            apex = apex_height(src, ph.target, step_height, floor_map=floor_map, sole=soles[ph.swing],
                               clearance=params.swing_clearance, bulge=bulge, outward=outward)
            apexes.append(apex)
            tau = (time[m] - ph.t0) / ph.duration
            feet[ph.swing][m] = swing_trajectory(src, ph.target, tau, apex, bulge=bulge, outward=outward)
            if step_lower and float(step_lower.get(ph.step, 0.0)) > 0.0:
                least = apex_height(src, ph.target, 0.0, floor_map=floor_map, sole=soles[ph.swing],
                                    clearance=params.swing_clearance, bulge=bulge, outward=outward)
                lowered_swings.append((m, ph, tau, apex, least, bulge, outward))
            # the CoM keeps z_c above the lowest foot involved: the lower foot stays in reach
            z = min(ph.poses[ph.support[0]][2], src[2], ph.target[2])
        else:
            z = min(ph.poses["left"][2], ph.poses["right"][2])
        floor_knots_t.append(0.5 * (ph.t0 + ph.t1))
        floor_knots_z.append(z)
    if step_lower:
        # a step the legs reach only with the pelvis lower: its single support and the double
        # supports around it go down by that much (the LIP's T_c keeps z_c: the second stage
        # absorbs the small ZMP difference)
        # (a negative value raises it: a leg bent to its ankle's limit straightens); where a
        # lowered and a raised step share a double support, the lowering (reach) wins
        down, up = np.zeros(len(phases)), np.zeros(len(phases))
        for k, ph in enumerate(phases):
            if ph.kind == "single" and ph.step in step_lower:
                v = float(step_lower[ph.step])
                for j in (k - 1, k, k + 1):
                    if 0 <= j < len(phases) and (j == k or phases[j].kind != "single"):
                        down[j], up[j] = max(down[j], v), min(up[j], v)
        lower = np.where(down > 0.0, down, up)
        floor_knots_z = list(np.asarray(floor_knots_z) - lower)
    z_floor, vz, az = _smooth_knots(time, np.asarray(floor_knots_t), np.asarray(floor_knots_z))
    com3 = np.column_stack([com, z_floor + z_c])
    vel3 = np.column_stack([vel, vz])
    acc3 = np.column_stack([acc, az])
    yl, yr = feet["left"][:, 3], feet["right"][:, 3]
    pelvis_yaw = np.unwrap(yl + 0.5 * wrap_angle(yr - yl))
    lowered_apex = {}
    if lowered_swings and callable(getattr(clearance, "slack", None)):
        for m, ph, tau, apex, least, bulge, outward in lowered_swings:
            a = _apex_clear_of_the_pelvis(clearance, feet, com3, pelvis_yaw, m, ph, tau, apex, least, bulge, outward)
            if a < apex:
                lowered_apex[ph.step] = round(a, 5)
    return CentroidalPlan(
        time=time, com=com3, com_vel=vel3, com_acc=acc3, zmp=zmp, zmp_ref=zmp_ref, feet=feet,
        support=support, step=step, pelvis_yaw=pelvis_yaw, phase_list=phases, soles=soles,
        sides=list(sides), footsteps=poses, generator=params.generator, com_height=float(z_c),
        meta={"step_height": step_height, "swing_apex_max": max(apexes) if apexes else 0.0,
              "step_scale": dict(step_scale or {}), "step_lower": dict(step_lower or {}),
              "swing_bulge": {k: round(v, 5) for k, v in bulges.items()},
              "swing_apex_lowered": lowered_apex,
              "zmp_inward": params.zmp_inward},
    )


def _apex_clear_of_the_pelvis(clearance: Any, feet: dict[str, np.ndarray], com: np.ndarray, yaw: np.ndarray,
                              m: slice, ph: Any, tau: np.ndarray, apex: float, least: float, bulge: float,
                              outward: np.ndarray) -> float:
    """The apex of a swing walked with the CoM lowered that keeps the legs and the pelvis apart
    (:func:`passo.walking.swing.clear_apex`, judged on a few ticks of the swing's middle, where
    the hip flexes most); ``feet`` is updated to the swing with that apex."""
    ticks = np.flatnonzero((tau >= 0.2) & (tau <= 0.85))
    if not len(ticks):
        return apex
    ticks = ticks[np.linspace(0, len(ticks) - 1, min(6, len(ticks))).astype(int)]
    idx = np.arange(m.start, m.stop)[ticks]
    other = "right" if ph.swing == "left" else "left"

    def slack(a: float) -> float:
        swing = swing_trajectory(ph.poses[ph.swing], ph.target, tau[ticks], a, bulge=bulge, outward=outward)
        return float(np.min(clearance.slack({ph.swing: swing, other: feet[other][idx]}, com[idx], yaw[idx])))

    a = clear_apex(slack, apex, least)
    if a < apex:
        feet[ph.swing][m] = swing_trajectory(ph.poses[ph.swing], ph.target, tau, a, bulge=bulge, outward=outward)
    return a
