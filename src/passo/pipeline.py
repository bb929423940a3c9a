"""Run a scenario end to end: world → robot → footsteps → walk → checks → files (→ physics).

This is the thesis' launch file (§5.10, §10.3) as one function: :func:`run_scenario` loads the
world and the robot, checks that start and goal are free, plans the footsteps (ARA*), turns
them into a centroidal plan (``"lipm"`` or ``"preview"``) and a whole-body joint trajectory at
the control rate, checks the result (multibody ZMP in the support polygon at every tick,
collision-free against the world and itself, joint limits) and writes the walk directory
exactly as DESIGN.md lists it — atomically, so a failed run leaves nothing behind. The time
spent in each stage is measured and reported.

When the joint velocities of the swing would exceed the robot's limits, the step timing is
stretched and the walk regenerated (:mod:`passo.walk_fit`): a slower walk the robot can do
beats a fast one it cannot. The walk's verdict is
:mod:`passo.walk_status`'s.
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
    Unreachable,
)
from passo.progress import stage
from passo.scenario import Scenario
from passo.walk_fit import balanced_walk
from passo.walk_fit import swing_time_scale as swing_time_scale  # re-exported, as before
from passo.walk_status import set_walk_status
from passo.walking import (
    CentroidalPlan,
    WalkingParams,
    WholeBodyIK,
    WholeBodyResult,
    check_collisions,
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
    """Generator + whole body + checks on a footstep plan (no files): the fit and the
    multibody-ZMP rounds (:func:`passo.walk_fit.balanced_walk`), then the collision check."""
    tm = timer or _Timer()
    plan, body, limits, zmp, p = balanced_walk(robot, footsteps, params, floor_map, tm)
    return _with_collisions(robot, footsteps, plan, body, limits, zmp, p, world, tm)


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
    simulation runs with :class:`~passo.simulation.SimulationParams`' defaults.
    """
    from passo.scenario import OutputOptions
    from passo.world import BUILTIN_WORLDS, builtin_world_route

    if world not in BUILTIN_WORLDS:
        from passo.errors import UnknownName

        raise UnknownName("built-in world", world, BUILTIN_WORLDS)
    start, goal = builtin_world_route(world)
    return Scenario(tuple(start), tuple(goal), {"source": world}, {"source": robot},  # type: ignore[arg-type]
                    {"until_first_solution": True, "clearance": "auto"},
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
