"""Run a scenario end to end: world → robot → footsteps → walk → checks → files (→ physics).

This is the thesis' launch file (§5.10, §10.3) as one function: :func:`run_scenario` loads the
world and the robot, checks that start and goal are free, plans the footsteps (ARA*), turns
them into a centroidal plan (``"lipm"`` or ``"preview"``) and a whole-body joint trajectory at
the control rate, checks the result (multibody ZMP in the support polygon at every tick,
collision-free against the world and itself, joint limits) and writes the walk directory
exactly as DESIGN.md lists it — atomically, so a failed run leaves nothing behind. The time
spent in each stage is measured and reported.

When the joint velocities of the swing would exceed the robot's limits, the step timing is
stretched (by the overshoot ratio, at most twice) and the walk regenerated: a slower walk the
robot can do beats a fast one it cannot.
"""

from __future__ import annotations

import json
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from passo._io import atomic_dir, write_json
from passo.errors import (
    GoalInCollision,
    StartInCollision,
    StepUnreachable,
    Unreachable,
    WalkingError,
)
from passo.progress import stage
from passo.scenario import Scenario
from passo.walk_status import set_walk_status
from passo.walking import (
    CentroidalPlan,
    WalkingParams,
    WholeBodyIK,
    WholeBodyResult,
    check_collisions,
    check_limits,
    check_zmp,
    correct_multibody_zmp,
    generate,
    step_velocity_ratios,
)


@dataclass
class WalkOutcome:
    """Everything a walk produced, in memory (what the files are written from).

    Attributes:
        footsteps: the :class:`~passo.footsteps.FootstepPlan`. plan: the
        :class:`~passo.walking.CentroidalPlan`. body: the :class:`~passo.walking.WholeBodyResult`.
        zmp, collisions, limits: the checks. params: the walking parameters finally used.
        timings: seconds per stage. summary: the ``summary.json`` record.
    """

    footsteps: Any
    plan: CentroidalPlan
    body: WholeBodyResult
    zmp: Any
    collisions: Any
    limits: Any
    params: WalkingParams
    timings: dict[str, float] = field(default_factory=dict)
    summary: dict[str, Any] = field(default_factory=dict)
    floor_map: Any = None
    world: Any = None
    robot: Any = None
    out_dir: Path | None = None


class _Timer:
    """Wall-clock (``timings``) and CPU (``cpu``: this process, all threads) seconds per stage."""

    def __init__(self) -> None:
        self.timings: dict[str, float] = {}
        self.cpu: dict[str, float] = {}

    @contextmanager
    def __call__(self, name: str) -> Iterator[None]:
        t0, c0 = time.perf_counter(), time.process_time()
        with stage(name):
            yield
        self.timings[name] = self.timings.get(name, 0.0) + time.perf_counter() - t0
        self.cpu[name] = self.cpu.get(name, 0.0) + time.process_time() - c0


def load_scenario_world(scenario: Scenario) -> Any:
    """The :class:`passo.world.World` of a scenario's ``[world]`` table."""
    from passo.world import load_world

    opts = {k: v for k, v in scenario.world.items() if k not in ("source", "floor_resolution", "package_path")}
    if "bbox" in opts and opts["bbox"] is not None:
        opts["bbox"] = tuple(float(v) for v in opts["bbox"])
    return load_world(scenario.world["source"], **opts)


def load_scenario_robot(scenario: Scenario) -> Any:
    """The :class:`passo.robot.Robot` of a scenario's ``[robot]`` table."""
    from passo.robot import load_robot

    return load_robot(scenario.robot["source"], package_paths=scenario.robot.get("package_path", ()),
                      overrides=scenario.robot.get("overrides"))


def check_stances(robot: Any, world: Any, start: tuple[float, float, float], goal: tuple[float, float, float]) -> None:
    """Raise :class:`StartInCollision` / :class:`GoalInCollision` naming the links that collide.

    ``world`` is a World or its :class:`~passo.collision.WorldGeometry` (converted once here,
    then cropped around each stance: a large world's voxels are many).
    """
    from passo.collision import WorldGeometry
    from passo.collision.pose import check_pose

    wg = WorldGeometry.from_world(world)
    reach = 2.0 * float(robot.humanoid.height)
    for pose, err in ((start, StartInCollision), (goal, GoalInCollision)):
        lo = np.array([pose[0] - reach, pose[1] - reach, -np.inf])
        hi = np.array([pose[0] + reach, pose[1] + reach, np.inf])
        res = check_pose(robot, wg.within(lo, hi), pose)
        if not res.free:
            what = f"the robot standing at x={pose[0]:.3f}, y={pose[1]:.3f}, yaw={pose[2]:.3f}"
            raise err(what, list(res.links))


def body_clearance(robot: Any, margin: float = 0.02) -> float:
    """How far every sole must keep from obstacles so that the body clears them too [m].

    The footstep planner checks soles only (as the anchor does); arms, hips and shoulders reach
    beyond them. In the walk's nominal pose (standing, the arms held clear of the legs:
    :meth:`WholeBodyIK.nominal_configuration`), the robot's collision geometry reaches ``o`` beyond the
    outer edges of its two soles (sideways, or forward/backward beyond the toes and heels);
    keeping every sole ``o + margin`` from obstacles keeps the standing body ``margin`` clear,
    and the default margin covers the CoM's sideways sway while walking (a few cm on a small
    robot). The default ``[footsteps] clearance = "auto"`` uses this.
    """
    import pinocchio as pin

    from passo.robot.geometry import link_points_world

    model, gm = robot.model, robot.collision_model
    data = model.createData()
    q = np.array(WholeBodyIK.nominal_configuration(robot), dtype=float)  # the arms as the walk holds them
    q[:2] = 0.0
    pin.forwardKinematics(model, data, q)
    frames = [model.frames[o.parentFrame].name for o in gm.geometryObjects]
    pts = np.vstack(list(link_points_world(model, data, gm, frames).values()))
    pin.framesForwardKinematics(model, data, q)
    corners = []
    for leg in robot.humanoid.legs.values():
        T = data.oMf[model.getFrameId(leg.foot_frame)] * leg.T_foot_sole
        corners.append(np.asarray(leg.sole) @ T.rotation[:2, :2].T + T.translation[:2])
    soles = np.vstack(corners)
    lo, hi = soles.min(axis=0), soles.max(axis=0)
    over = np.maximum(np.maximum(lo - pts[:, :2], pts[:, :2] - hi), 0.0).max()
    return float(round(over + margin, 4))


def plan_footsteps(floor_map: Any, robot: Any, start: tuple[float, float, float], goal: tuple[float, float, float],
                   table: dict[str, Any], *, allow_approximate: bool = True) -> Any:
    """Footsteps from start to goal; raises when the goal cannot be reached."""
    from passo.footsteps import FootstepPlanner, FootstepPlannerParams

    table = dict(table)
    if table.get("clearance", "auto") == "auto":
        table["clearance"] = body_clearance(robot)
    params = FootstepPlannerParams(**table)
    plan = FootstepPlanner(floor_map, robot.humanoid, params).plan(start, goal)
    if plan.status == "invalid_start":
        raise StartInCollision(f"no foothold for the start stance x={start[0]:.3f}, y={start[1]:.3f} "
                               f"(the soles touch an obstacle or leave the map)")
    if plan.status == "invalid_goal":
        raise GoalInCollision(f"no foothold for the goal stance x={goal[0]:.3f}, y={goal[1]:.3f} "
                              f"(the soles touch an obstacle or leave the map)")
    if plan.status in ("infeasible", "timeout") or (plan.status == "approximate" and not allow_approximate):
        raise Unreachable(
            f"goal x={goal[0]:.3f}, y={goal[1]:.3f}, yaw={goal[2]:.3f} is unreachable from the start: "
            f"the footstep planner found no path ({plan.status} after {plan.planning_time_s:.1f} s, "
            f"{plan.expansions} expansions); move the goal, raise [footsteps] time_limit, or check the "
            f"map for a gap narrower than the robot's stance")
    return plan


def walk_footsteps(robot: Any, footsteps: Any, params: WalkingParams, *, floor_map: Any = None,
                   world: Any = None, timer: Callable[[str], Any] | None = None) -> WalkOutcome:
    """Generator + whole body + checks on a footstep plan (no files).

    Any footstep plan the planner returns must become a walk the robot can do: when the fitted
    walk (:func:`_fit_walk`, then the multibody-ZMP rounds) still moves a joint faster than its
    velocity limit, the whole walk is slowed — every single and double support longer by the
    overshoot ratio (× 1.1, at most ``MAX_SLOWDOWN`` in all) — and fitted again, up to
    ``SLOW_ROUNDS`` times; the first walk that passes, else the best, is kept.
    """
    tm = timer or _Timer()
    p = params
    best: tuple[tuple[bool, bool, float], tuple[Any, ...]] | None = None
    for _ in range(SLOW_ROUNDS + 1):
        try:
            got = _balanced_walk(robot, footsteps, p, floor_map, tm)
        except StepUnreachable:
            if best is None:
                raise
            break  # slower swings sway the CoM further: this one is out of reach
        plan, body, limits, zmp, p_used = got
        key = (limits.ok, zmp.ok, -limits.velocity_ratio)
        if best is None or key > best[0]:
            best = (key, got)
        if limits.ok or not limits.position_ok:
            break
        slow = min(MAX_SLOWDOWN * params.single_support / p.single_support, 1.1 * limits.velocity_ratio)
        if slow <= 1.0 + 1e-6:
            break
        p = p.with_(single_support=p.single_support * slow, double_support=p.double_support * slow)
    assert best is not None
    plan, body, limits, zmp, p_used = best[1]
    if p_used.single_support != params.single_support:
        plan.meta["slowed_walk"] = round(p_used.single_support / params.single_support, 4)
    return _with_collisions(robot, footsteps, plan, body, limits, zmp, p_used, world, tm)


def _balanced_walk(robot: Any, footsteps: Any, params: WalkingParams, floor_map: Any,
                   tm: Callable[[str], Any]) -> tuple[Any, ...]:
    """The fit, then the multibody-ZMP rounds: ``(plan, body, limits, zmp, params)``."""
    slower: dict[int, float] = {}
    best: tuple[Any, ...] | None = None
    for _round in range(ZMP_ROUNDS + 1):
        plan, body, limits, p = _fit_walk(robot, footsteps, params, floor_map, tm, slower)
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


def _with_collisions(robot: Any, footsteps: Any, plan: CentroidalPlan, body: WholeBodyResult, limits: Any,
                     zmp: Any, params: WalkingParams, world: Any, tm: Callable[[str], Any]) -> WalkOutcome:
    """Check the walk for collisions (world and self) and gather the outcome."""
    spec = robot.humanoid
    with tm("check: collisions"):
        from passo.collision import RobotCollisionChecker

        z0 = float(np.min(plan.footsteps[:, 2]))
        wg = None
        if world is not None:
            from passo.collision import WorldGeometry

            reach = float(spec.height)
            lo = np.r_[np.min(plan.footsteps[:, :2], axis=0) - reach, -np.inf]
            hi = np.r_[np.max(plan.footsteps[:, :2], axis=0) + reach, np.inf]
            wg = WorldGeometry.from_world(world).within(lo, hi)
        checker = RobotCollisionChecker(robot, wg, floor_z=z0 + 1e-6 if wg is not None else None)
        collisions = check_collisions(checker, body.q, plan.time, stride=params.collision_stride,
                                      world=wg is not None)
    timings = dict(getattr(tm, "timings", {}))
    return WalkOutcome(footsteps, plan, body, zmp, collisions, limits, params, timings)


LOWER_STEP, MAX_LOWER, MAX_STRETCH, MAX_ATTEMPTS = 0.05, 0.25, 3.0, 16
RAISE_STEP, MAX_RAISE = 0.025, 0.1
ZMP_ROUNDS, ZMP_STRETCH = 3, 1.25
SLOW_ROUNDS, MAX_SLOWDOWN = 2, 2.0
"""How the fit lowers the CoM for a hard step (fractions of the leg length, per attempt and at
most), raises it for a step whose leg is bent against a limit, how much longer a step's
single support may become, and how often and how much the whole walk may be slowed."""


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


def _fit_walk(robot: Any, footsteps: Any, params: WalkingParams, floor_map: Any,
              tm: Callable[[str], Any], slower: dict[int, float] | None = None
              ) -> tuple[CentroidalPlan, WholeBodyResult, Any, WalkingParams]:
    """Plan + whole body, adapted step by step until the legs can do it.

    Footstep plans sit at the corners of the step limits now and then (a long step that is
    also wide and turned — often the goal stance's). Two fits are tried, from the default
    timing and from :func:`swing_time_scale` (long swings given more time up front), and the
    better one kept: the one inside the joint limits, else the one with the slowest joints.
    Within a fit (:func:`_fit_from`), a step the legs cannot reach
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
            fit = _fit_from(robot, footsteps, params, floor_map, tm, start)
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


def _fit_from(robot: Any, footsteps: Any, params: WalkingParams, floor_map: Any, tm: Callable[[str], Any],
              scale: dict[int, float]) -> tuple[CentroidalPlan, WholeBodyResult, Any, WalkingParams]:
    """One fit from an initial stretch (see :func:`_fit_walk`); up to twelve attempts."""
    spec = robot.humanoid
    leg = float(spec.leg_length)
    log: list[dict[str, Any]] = []
    lower: dict[int, float] = {}
    up_down: dict[int, float] = {}  # step → +1 raise / −1 lower the CoM (WholeBodyIK.height_preference)
    p = params
    best: tuple[Any, ...] | None = None
    first_error: StepUnreachable | None = None
    unstretched: set[int] = set()  # steps that once lost their stretch for being out of reach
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
            if e.step < 0:
                if p.com_height or p.com_drop >= params.com_drop + 0.1:
                    break
                p = p.with_(com_drop=p.com_drop + 0.05)
                continue
            if scale.get(e.step, 1.0) > 1.0 and e.step not in unstretched:
                # once: a step both too fast when short and out of reach when long keeps its
                # time from then on, and its CoM height is what changes
                unstretched.add(e.step)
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


def build_summary(outcome: WalkOutcome, scenario: Scenario | None) -> dict[str, Any]:
    """The ``summary.json`` record (DESIGN.md keys first)."""
    robot, plan, body = outcome.robot, outcome.plan, outcome.body
    feet = {}
    for side, leg in robot.humanoid.legs.items():  # DESIGN.md: the sole polygon in the foot frame
        T = leg.T_foot_sole
        corners = np.column_stack([np.asarray(leg.sole, dtype=float), np.zeros(len(leg.sole))])
        feet[side] = {"frame": leg.foot_frame,
                      "sole": (corners @ T.rotation.T + T.translation)[:, :2].round(6).tolist(),
                      "sole_z": round(float(T.translation[2]), 6)}
    fp = outcome.footsteps
    foot_err = max(float(np.max(e)) for e in body.foot_error.values())
    summary: dict[str, Any] = {
        "robot_urdf": str(Path(robot.urdf_path).resolve()),
        "feet": feet,
        "phases": plan.phases,
        "zmp_margin_min_m": round(outcome.zmp.min_margin, 6),
        "collision_free": outcome.collisions.free,
        "status": "ok",  # set below from the checks (passo.walk_status)
        "failed_checks": [],
        "robot_name": robot.name,
        "generator": plan.generator,
        "footstep_status": getattr(fp, "status", None),
        "steps": max(0, len(plan.sides) - 2),
        "duration_s": round(float(plan.time[-1]), 6),
        "ticks": len(plan),
        "control_rate_hz": outcome.params.control_rate,
        "com_height_m": round(plan.com_height, 6),
        "com_error_max_m": float(np.max(body.com_error)),
        "foot_error_max_m": foot_err,
        "plan_zmp_margin_min_m": round(float(plan.zmp_margins().min()), 6),
        "checks": {**outcome.zmp.to_json(), **outcome.collisions.to_json(), **outcome.limits.to_json()},
        "walking": outcome.params.to_dict(),
        "timings_s": {k: round(v, 4) for k, v in outcome.timings.items()},
        "fit": plan.meta.get("fit", []),
        "stretched_steps": {str(k): round(v, 4) for k, v in plan.meta.get("step_scale", {}).items()},
        "lowered_steps_m": {str(k): round(v, 4) for k, v in plan.meta.get("step_lower", {}).items()},
    }
    if scenario is not None:
        summary["scenario"] = scenario.to_dict()
        summary["start"], summary["goal"] = list(scenario.start), list(scenario.goal)
        summary["robot"] = {"source": scenario.robot["source"],
                            "package_paths": scenario.robot.get("package_path", []),
                            "overrides": scenario.robot.get("overrides")}
        summary["world"] = {k: v for k, v in scenario.world.items() if k not in ("floor_resolution", "package_path")}
    set_walk_status(summary)
    return summary


def write_walk_dir(outcome: WalkOutcome, directory: Path, *, plots: bool = True, report: bool = True) -> None:
    """Write the walk directory's files into ``directory`` (which exists)."""
    outcome.footsteps.to_json(directory / "footsteps.json")
    outcome.body.trajectory.to_csv(directory / "trajectory.csv")
    outcome.plan.to_csv(directory / "com_zmp.csv")
    write_json(directory / "summary.json", outcome.summary)
    if plots or report:
        from passo.report import write_pictures, write_report

        t0 = time.perf_counter()
        pictures = write_pictures(outcome, directory) if plots else {}
        outcome.timings["pictures"] = time.perf_counter() - t0
        if report:
            write_report(outcome, directory, pictures)


def run_scenario(scenario: Scenario, out_dir: str | Path | None = None, *, simulate: bool | None = None,
                 extra: Callable[[WalkOutcome, Path], None] | None = None) -> WalkOutcome:
    """The whole pipeline on a scenario; writes the walk directory ``out_dir``.

    Args:
        scenario: the :class:`~passo.scenario.Scenario`.
        out_dir: the walk directory (default: the scenario's ``[output] dir``).
        simulate: run the physics simulation (default: when the scenario has ``[simulation]``).
        extra: called with the outcome and the (temporary) directory before it is renamed into
            place, to add files (``passo demo`` adds the world pictures).

    Raises:
        StartInCollision, GoalInCollision, Unreachable, WalkingError, and the loaders' errors.
    """
    tm = _Timer()
    out = Path(out_dir) if out_dir is not None else Path(scenario.output.dir)
    with tm("robot"):
        robot = load_scenario_robot(scenario)
    with tm("world"):
        world = load_scenario_world(scenario)
        floor_res = float(scenario.world.get("floor_resolution", 0.02))
        # the obstacles that matter are those up to the robot's height (a table top the head
        # would hit is one), not a fixed band
        z0 = float(world.floor_z)
        floor_map = world.floor_map(resolution=floor_res, z_band=(z0, z0 + float(robot.humanoid.height) + 0.02))
    with tm("start/goal check"):
        from passo.collision import WorldGeometry

        geometry = WorldGeometry.from_world(world)  # once: the stance and walk checks crop it
        check_stances(robot, geometry, scenario.start, scenario.goal)
    with tm("footsteps"):
        footsteps = plan_footsteps(floor_map, robot, scenario.start, scenario.goal, scenario.footsteps)
    outcome = walk_footsteps(robot, footsteps, scenario.walking, floor_map=floor_map, world=geometry, timer=tm)
    outcome.robot, outcome.world, outcome.floor_map = robot, world, floor_map
    outcome.timings = tm.timings
    do_sim = (scenario.simulation is not None) if simulate is None else simulate
    with atomic_dir(out) as tmp:
        outcome.summary = build_summary(outcome, scenario)
        write_walk_dir(outcome, tmp, plots=scenario.output.plots, report=False)
        if do_sim:
            with tm("simulation"):
                error = _simulate(tmp, robot, world, scenario)
            outcome.summary = json.loads((tmp / "summary.json").read_text())
            if error is not None:  # the planning results stay; the summary says what failed
                outcome.summary["simulation"] = {"error": error}
        if extra is not None:
            extra(outcome, tmp)
        outcome.summary["timings_s"] = {k: round(v, 4) for k, v in tm.timings.items()}
        outcome.summary["cpu_times_s"] = {k: round(v, 4) for k, v in tm.cpu.items()}
        set_walk_status(outcome.summary)
        write_json(tmp / "summary.json", outcome.summary)
        if scenario.output.plots:
            from passo.report import plot_stages

            plot_stages(tm.timings, tmp / "stages.png")
        if scenario.output.report:
            from passo.report import write_report

            write_report(outcome, tmp, None)
    outcome.out_dir = out.resolve()
    return outcome


def _simulate(directory: Path, robot: Any, world: Any, scenario: Scenario) -> str | None:
    """Simulate the walk written in ``directory``; ``None``, or the error that stopped it.

    A simulation that cannot run (MuJoCo rejects the robot, a world mesh it cannot import)
    does not throw away the walk planned before it: the error is returned, recorded in
    ``summary.json`` (``simulation.error``, status ``"simulation_failed"``) and the command
    exits 1.
    """
    from passo.errors import PassoError
    from passo.simulation import SimulationParams, simulate_walk_dir

    params = SimulationParams.from_dict(scenario.simulation or {})
    try:
        simulate_walk_dir(directory, params, robot=robot, world=world,
                          package_paths=scenario.robot.get("package_path", ()))
    except PassoError as e:
        return " ".join(str(e).split())
    except Exception as e:  # a foreign library's crash: say what it was, keep the walk
        return f"{type(e).__name__}: {' '.join(str(e).split())}"
    return None


DEMO_WORLD = "room"
DEMO_ROBOT = "passo-mini"
"""The demo's world and robot: the furnished room, whose route turns through a 0.45 m doorway,
walked by the 6-DoF-leg humanoid (the 5-DoF Robovie-X cannot turn its feet)."""


def demo_scenario(world: str = DEMO_WORLD, robot: str = DEMO_ROBOT, *, simulate: bool = True,
                  out_dir: str = "passo-demo", generator: str = "lipm") -> Scenario:
    """The scenario ``passo demo`` runs: a built-in world's demo route with a built-in robot.

    The footstep search stops at ARA*'s first solution (ε = 8), so the demo is the same on
    every machine, however loaded (an anytime search cut by a time limit is not); the soles
    keep the robot's own body clearance (:func:`body_clearance`) from obstacles, so arms and
    thighs clear the doorway's jambs. The
    simulation runs with :class:`~passo.simulation.SimulationParams`' defaults (the DCM
    stabilizer, Englsberger et al. 2015).
    """
    from passo.scenario import OutputOptions
    from passo.world import BUILTIN_WORLDS, builtin_world_route

    if world not in BUILTIN_WORLDS:
        from passo.errors import UnknownName

        raise UnknownName("built-in world", world, BUILTIN_WORLDS)
    start, goal = builtin_world_route(world)
    return Scenario(tuple(start), tuple(goal), {"source": world}, {"source": robot},  # type: ignore[arg-type]
                    {"until_first_solution": True, "time_limit": 20.0, "clearance": "auto"},
                    WalkingParams(generator=generator),
                    {} if simulate else None, OutputOptions(out_dir), 0,
                    f"demo-{world}-{robot}")


def run_demo(out_dir: str | Path = "passo-demo", *, world: str = DEMO_WORLD, robot: str = DEMO_ROBOT,
             simulate: bool = True, generator: str = "lipm", world_resolution: float = 0.02,
             echo: Callable[[str], object] = print) -> WalkOutcome:
    """``passo demo``: the whole pipeline on a built-in world and robot, plus the world's own
    pictures and files (:func:`passo.world.report.build_world_demo`)."""
    from passo.world.report import build_world_demo

    scenario = demo_scenario(world, robot, simulate=simulate, out_dir=str(out_dir), generator=generator)

    def add_world(outcome: WalkOutcome, directory: Path) -> None:
        t0 = time.perf_counter()
        build_world_demo(world, directory, resolution=world_resolution, echo=echo)
        outcome.timings["world pictures"] = time.perf_counter() - t0

    return run_scenario(scenario, out_dir, extra=add_world)
