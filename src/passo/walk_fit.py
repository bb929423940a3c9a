"""Fit a walk to the robot: the timing and CoM height of each step, until its legs can do it.

A footstep plan says where the feet go; :func:`fit_walk` finds how to walk it — which steps need
a longer single support (a swing too fast for the joints' velocity limits), a lower CoM (a step
out of reach) or a higher one (a leg bent against its ankle or knee limit) — by generating the
pattern (:func:`passo.walking.generate`) and the whole body (:class:`~passo.walking.WholeBodyIK`)
and reading what failed (:class:`~passo.errors.StepUnreachable` names the step,
:func:`~passo.walking.step_velocity_ratios` the too-fast swings). :func:`balanced_walk` adds
the multibody-ZMP rounds; :func:`passo.pipeline.walk_footsteps` the collision check.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from passo.errors import StepUnreachable, WalkingError
from passo.walking import (
    CentroidalPlan,
    WalkingParams,
    WholeBodyIK,
    WholeBodyResult,
    check_limits,
    check_zmp,
    correct_multibody_zmp,
    generate,
    step_velocity_ratios,
)

LOWER_STEP, MAX_LOWER, MAX_STRETCH, MAX_ATTEMPTS = 0.05, 0.25, 3.0, 12
RAISE_STEP, MAX_RAISE = 0.025, 0.1
ZMP_ROUNDS, ZMP_STRETCH = 3, 1.25
"""How the fit lowers the CoM for a hard step (fractions of the leg length, per attempt and at
most), raises it for a step whose leg is bent against a limit, and how much longer a step's
single support may become."""


def swing_time_scale(footsteps: Any, spec: Any) -> dict[int, float]:
    """A first guess of each step's single-support stretch from how far its foot travels.

    The default single support suits a swing of about 1.5 × the robot's longest forward step
    (the foot passes the stance foot); a step whose foot travels further (position and the
    turn at the sole's half length) gets proportionally longer, up to ``MAX_STRETCH``.
    """
    from passo.walking.timeline import footstep_arrays, wrap_angle

    sides, poses = footstep_arrays(footsteps)
    nominal = 1.5 * float(spec.step_limits.max_forward)
    half_length = 0.5 * float(spec.legs["left"].sole_size[0])
    last = {sides[0]: poses[0], sides[1]: poses[1]}
    out: dict[int, float] = {}
    for i in range(2, len(sides)):
        prev = last[sides[i]]
        travel = float(np.hypot(*(poses[i][:2] - prev[:2]))) + half_length * abs(float(wrap_angle(poses[i][3] - prev[3])))
        if travel > nominal:
            out[i] = min(MAX_STRETCH, travel / nominal)
        last[sides[i]] = poses[i]
    return out


def fit_walk(robot: Any, footsteps: Any, params: WalkingParams, floor_map: Any,
              tm: Callable[[str], Any], slower: dict[int, float] | None = None
              ) -> tuple[CentroidalPlan, WholeBodyResult, Any, WalkingParams]:
    """Plan + whole body, adapted step by step until the legs can do it.

    Footstep plans sit at the corners of the step limits now and then (a long step that is
    also wide and turned — often the goal stance's). Two fits are tried, from the default
    timing and from :func:`swing_time_scale` (long swings given more time up front), and the
    better one kept: the one inside the joint limits, else the one with the slowest joints.
    Within a fit (:func:`fit_from`), a step the legs cannot reach
    (:class:`~passo.errors.StepUnreachable` names it) first loses the extra time it was given
    (a long single support sways the CoM further), then is walked with the CoM lower during
    that step only (5 % of the leg length at a time, up to 25 %); a step whose swing is too
    fast for the joints' velocity limits gets a longer single support (that step only, up to
    twice as long), and a lower CoM too when its joints are more than 1.5 times too fast (a
    leg near full stretch). An unreachable start stance lowers the whole walk.
    """
    results: list[tuple[Any, ...]] = []
    first_error: WalkingError | None = None
    for initial in ({}, swing_time_scale(footsteps, robot.humanoid)):
        start = dict(initial)
        for k, v in (slower or {}).items():  # at least as slow as the ZMP rounds asked
            start[k] = max(start.get(k, 1.0), v)
        try:
            fit = fit_from(robot, footsteps, params, floor_map, tm, start)
        except StepUnreachable as e:
            first_error = first_error or e
            continue
        results.append(fit)
        if fit[2].ok:
            break
    if not results:
        assert first_error is not None
        raise first_error
    results.sort(key=lambda r: (not r[2].ok, r[2].velocity_ratio))
    return results[0]  # type: ignore[return-value]


def fit_from(robot: Any, footsteps: Any, params: WalkingParams, floor_map: Any, tm: Callable[[str], Any],
             scale: dict[int, float]) -> tuple[CentroidalPlan, WholeBodyResult, Any, WalkingParams]:
    """One fit from an initial stretch (see :func:`fit_walk`); up to ``MAX_ATTEMPTS`` attempts."""
    spec = robot.humanoid
    leg = float(spec.leg_length)
    log: list[dict[str, Any]] = []
    lower: dict[int, float] = {}
    up_down: dict[int, float] = {}  # step → +1 raise / −1 lower the CoM (WholeBodyIK.height_preference)
    p = params
    best: tuple[Any, ...] | None = None
    first_error: StepUnreachable | None = None
    for _attempt in range(MAX_ATTEMPTS):
        try:
            with tm("walking pattern"):
                wb = WholeBodyIK(robot, p)
                z_c = p.com_height or wb.default_com_height()
                plan = generate(footsteps, spec, p, floor_map=floor_map, com_height=z_c, step_scale=scale,
                                step_lower=lower)
            with tm("whole-body IK"):
                body = wb.solve(plan)
        except StepUnreachable as e:
            first_error = first_error or e
            log.append({"com_drop": p.com_drop, "stretched_steps": len(scale), "lowered_steps": len(lower),
                        "error": str(e)})
            if e.cause == "foot_roll":  # a sole its leg cannot keep flat: no height or timing helps
                break
            if e.step < 0:
                if p.com_height or p.com_drop >= params.com_drop + 0.1:
                    break
                p = p.with_(com_drop=p.com_drop + 0.05)
                continue
            if scale.get(e.step, 1.0) > 1.0:
                scale[e.step] = max(1.0, scale[e.step] / 1.5)
                continue
            if e.step not in up_down:  # which way the failing leg gets closer to its target
                tick = int(np.clip(np.searchsorted(plan.time, e.time - 1e-9), 0, len(plan) - 1))
                up_down[e.step] = wb.height_preference(plan, tick, (e.sides or ["left"])[0])
            if up_down[e.step] > 0:  # a leg bent against its ankle/knee limit: straighten it
                if not p.com_height and p.com_drop > 1e-9:
                    # the whole walk higher (toward the standing CoM): a height that changes
                    # from step to step costs the ankles speed
                    p = p.with_(com_drop=max(0.0, p.com_drop - RAISE_STEP))
                    continue
                if -lower.get(e.step, 0.0) >= MAX_RAISE * leg - 1e-9:
                    break
                lower[e.step] = max(-MAX_RAISE * leg, lower.get(e.step, 0.0) - RAISE_STEP * leg)
                continue
            if lower.get(e.step, 0.0) >= MAX_LOWER * leg - 1e-9:
                break  # this step stays out of reach
            lower[e.step] = min(MAX_LOWER * leg, lower.get(e.step, 0.0) + LOWER_STEP * leg)
            continue
        traj = body.trajectory
        limits = check_limits(robot, traj.positions, traj.joint_names, plan.dt)
        log.append({"com_drop": p.com_drop, "stretched_steps": len(scale), "lowered_steps": len(lower),
                    "velocity_ratio": round(limits.velocity_ratio, 4)})
        plan.meta["fit"] = list(log)
        if best is None or limits.velocity_ratio < best[2].velocity_ratio:
            best = (plan, body, limits, p)
        if limits.velocity_ratio <= 1.0:
            break
        grew = False
        for step, ratio in step_velocity_ratios(robot, plan, traj.positions, traj.joint_names).items():
            if ratio <= 1.0:
                continue
            if scale.get(step, 1.0) < MAX_STRETCH:
                scale[step] = min(MAX_STRETCH, scale.get(step, 1.0) * 1.15 * ratio)
                grew = True
            raised = up_down.get(step, -1.0) > 0 or p.com_drop < params.com_drop - 1e-9
            if ratio > 1.5 and step >= 0 and not raised and lower.get(step, 0.0) < MAX_LOWER * leg - 1e-9:
                # joints this fast are near a stretched leg: lower the pelvis too
                lower[step] = min(MAX_LOWER * leg, lower.get(step, 0.0) + LOWER_STEP * leg)
                grew = True
        if not grew:
            break
    if best is None:
        assert first_error is not None
        raise first_error
    best[0].meta["fit"] = log
    return best  # type: ignore[return-value]


def balanced_walk(robot: Any, footsteps: Any, params: WalkingParams, floor_map: Any,
                  tm: Callable[[str], Any]) -> tuple[Any, ...]:
    """The fit, then the multibody-ZMP rounds: ``(plan, body, limits, zmp, params)``."""
    slower: dict[int, float] = {}
    best: tuple[Any, ...] | None = None
    for _round in range(ZMP_ROUNDS + 1):
        try:
            plan, body, limits, p = fit_walk(robot, footsteps, params, floor_map, tm, slower)
        except StepUnreachable:
            if best is None:
                raise
            break  # slower swings sway the CoM further: keep the best walk of the rounds before
        if p.zmp_correction:
            with tm("multibody ZMP correction"):
                wb = WholeBodyIK(robot, p)
                plan2, body2, _zmp2 = correct_multibody_zmp(robot, wb, plan, body, required=p.check_margin)
                if body2 is not body:
                    traj = body2.trajectory
                    limits2 = check_limits(robot, traj.positions, traj.joint_names, plan2.dt)
                    if limits2.ok or not limits.ok:
                        plan, body, limits = plan2, body2, limits2
        with tm("check: multibody ZMP"):
            zmp = check_zmp(robot, plan, body.q, required=p.check_margin)
        if best is None or (limits.ok, zmp.min_margin) > (best[2].ok, best[3].min_margin):
            best = (plan, body, limits, zmp, p)
        if zmp.ok or not limits.ok:
            break
        # the swinging legs' momentum pushes the multibody ZMP out where the point-mass plan
        # keeps it in: those steps' single supports slower (the error grows with the swing's
        # acceleration, ~1/T²)
        grew = False
        for step in {int(plan.step[i]) for i in np.flatnonzero(zmp.margin < p.check_margin)}:
            if step >= 0 and slower.get(step, 1.0) < MAX_STRETCH:
                slower[step] = min(MAX_STRETCH, slower.get(step, 1.0) * ZMP_STRETCH)
                grew = True
        if not grew:
            break
    assert best is not None
    best[0].meta["zmp_stretched_steps"] = {str(k): round(v, 4) for k, v in slower.items()}
    return best
