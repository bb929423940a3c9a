"""Simulate a walk directory (``passo walk``/``passo demo`` output) and write what was measured.

Reads (DESIGN.md's walk directory): ``trajectory.csv`` (required), ``summary.json``
(``robot_urdf``; optionally ``robot`` ``{"source", "package_paths", "overrides"}`` and
``world`` ``{"source", …load_world options}``, ``phases``), ``com_zmp.csv`` (planned ZMP and
CoM) and ``footsteps.json`` (planned final stance). Writes ``sim.json``, ``sim_base.png``,
``sim_cop_zmp.png``, ``sim_keyframes.png``, adds ``simulation`` to ``summary.json`` (and
updates a walk's ``status`` and ``failed_checks``: :mod:`passo.walk_status`) and rewrites
``report.html`` when there is one; every file is written atomically, and only after the run
succeeded.
"""

from __future__ import annotations

import json
import os
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from passo._io import write_json
from passo.errors import FileMissing, InputError, SimulationError
from passo.progress import stage
from passo.simulation.model import build_sim_model
from passo.simulation.params import SimulationParams
from passo.simulation.reference import build_reference
from passo.simulation.run import SimResult, simulate
from passo.trajectory import JointTrajectory
from passo.walk_status import set_walk_status

REGION_MARGIN_M = 1.0


def _read_json(path: Path) -> dict[str, Any]:
    try:
        data = json.loads(path.read_text())
    except json.JSONDecodeError as e:
        raise InputError(f"{path} is not valid JSON ({e}); regenerate the walk directory") from e
    if not isinstance(data, dict):
        raise InputError(f"{path} must hold a JSON object")
    return data


def read_com_zmp(path: Path) -> dict[str, np.ndarray]:
    """``com_zmp.csv`` as arrays ``time (N,)``, ``com (N, 3)``, ``zmp (N, 2)``."""
    with open(path) as f:
        header = f.readline().strip().split(",")
    need = ["time", "com_x", "com_y", "com_z", "zmp_x", "zmp_y"]
    if any(h not in header for h in need):
        raise InputError(f"{path}: header must have {','.join(need)}; got {','.join(header)}")
    try:
        data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    except ValueError as e:
        raise InputError(f"{path}: not a numeric CSV ({e})") from e
    col = {h: data[:, header.index(h)] for h in need}
    return {"time": col["time"], "com": np.column_stack([col["com_x"], col["com_y"], col["com_z"]]),
            "zmp": np.column_stack([col["zmp_x"], col["zmp_y"]])}


def final_stance_of(footsteps: Mapping[str, Any]) -> np.ndarray | None:
    """Midpoint of the last left and last right footsteps of a ``footsteps.json``."""
    last: dict[str, np.ndarray] = {}
    for st in footsteps.get("footsteps", []):
        last[st["side"]] = np.array([float(st["x"]), float(st["y"])])
    if len(last) < 2:
        return None
    return 0.5 * (last["left"] + last["right"])


def simulate_trajectory(robot: Any, traj: JointTrajectory, params: SimulationParams | None = None, *,
                        world: Any = None, com_zmp: Mapping[str, np.ndarray] | None = None,
                        phases: list[dict] | None = None,
                        planned_final_stance: Sequence[float] | np.ndarray | None = None,
                        package_paths: Sequence[str] = (), disturb: Any = None) -> tuple[SimResult, Any]:
    """Build the model, the set-points and run them; returns the result and the model.

    ``disturb``: see :func:`passo.simulation.simulate` (a push during the walk).

    Raises:
        TrajectoryError: the trajectory's columns are not the robot's joints.
        SimulationError: MuJoCo cannot compile the robot.
    """
    params = params or SimulationParams()
    traj.check_joints(robot.joint_names)
    xy = traj.base[:, :2]
    region = np.stack([xy.min(axis=0) - REGION_MARGIN_M, xy.max(axis=0) + REGION_MARGIN_M])
    sim = build_sim_model(robot, world, params, region=region, package_paths=tuple(package_paths))
    zmp = com = None
    if com_zmp is not None:
        tz = np.asarray(com_zmp["time"], dtype=float)
        zmp = np.column_stack([np.interp(traj.time, tz, com_zmp["zmp"][:, k]) for k in range(2)])
        com = np.column_stack([np.interp(traj.time, tz, com_zmp["com"][:, k]) for k in range(3)])
    ref = build_reference(sim, traj, feedforward=params.feedforward, zmp_xy=zmp, phases=phases)
    result = simulate(sim, ref, params, zmp_ref=zmp, com_ref=com,
                      planned_final_stance=None if planned_final_stance is None else np.asarray(planned_final_stance),
                      disturb=disturb)
    result.extra["world_obstacles"] = sim.world_info
    if sim.effort_fallback:
        result.extra["effort_fallback_joints"] = sim.effort_fallback
    result.extra["params"] = params.to_dict()
    return result, sim


def _load_robot_from(summary: Mapping[str, Any], walk_dir: Path, package_paths: Sequence[str]) -> Any:
    from passo.robot import load_robot

    raw = summary.get("robot")
    info: Mapping[str, Any] = raw if isinstance(raw, Mapping) else {}
    source = summary.get("robot_urdf") or info.get("source")
    if not source:
        raise InputError(f"{walk_dir / 'summary.json'} names no robot (robot_urdf); regenerate the walk directory")
    paths = [*package_paths, *info.get("package_paths", [])]
    return load_robot(source, package_paths=paths, overrides=info.get("overrides"))


def _load_world_from(summary: Mapping[str, Any]) -> Any:
    info = summary.get("world")
    if not isinstance(info, Mapping) or not info.get("source"):
        return None
    import passo.world as world_pkg

    load_world = getattr(world_pkg, "load_world", None)
    if load_world is None:
        raise SimulationError("passo.world.load_world is not available; simulate with obstacles='none'")
    opts = {k: v for k, v in info.items() if k != "source"}
    return load_world(info["source"], **opts)


def simulated_trajectory(result: SimResult, joint_names: Sequence[str]) -> JointTrajectory:
    """What the physics did, as a trajectory (``sim_trajectory.csv``, same columns as
    ``trajectory.csv``): the simulated root pose and joint positions at the recorded samples,
    on the plan's clock (the settling time before the plan starts is left out)."""
    s = result.samples
    t = np.asarray(s["time"], dtype=float)
    keep = np.concatenate([[True], np.diff(t) > 1e-9])
    base = np.asarray(s["base"], dtype=float)[keep]
    base_xyzw = np.column_stack([base[:, :3], base[:, 4:7], base[:, 3]])  # MuJoCo wxyz → xyzw
    return JointTrajectory(t[keep], base_xyzw, list(joint_names), np.asarray(s["joints"], dtype=float)[keep])


def write_outputs(result: SimResult, sim: Any, params: SimulationParams, out_dir: Path) -> dict[str, str]:
    """Plots and keyframes into ``out_dir``; returns ``{what: file name}``."""
    from passo.simulation.plots import plot_base, plot_cop_zmp

    files = {"base_plot": plot_base(result, params, out_dir / "sim_base.png").name,
             "cop_zmp_plot": plot_cop_zmp(result, out_dir / "sim_cop_zmp.png").name}
    if params.render and result.keyframes:
        from passo.simulation.render import render_frames, save_keyframe_strip

        try:
            frames = render_frames(sim, result.keyframes, size=params.image_size)
        except Exception as e:  # no GL back end: the run still counts, the report says why
            result.extra["render_error"] = " ".join(str(e).split())
        else:
            verdict = "fell" if result.fell else "stayed up"
            files["keyframes"] = save_keyframe_strip(
                frames, [t for t, _ in result.keyframes], out_dir / "sim_keyframes.png",
                title=f"MuJoCo keyframes ({verdict})").name
    return files


def simulate_walk_dir(walk_dir: str | os.PathLike[str], params: SimulationParams | None = None, *,
                      robot: Any = None, world: Any = None, package_paths: Sequence[str] = (),
                      write: bool = True, disturb: Any = None) -> SimResult:
    """Simulate the walk in ``walk_dir``; write ``sim.json``, plots, keyframes, summary entry.

    Args:
        walk_dir: a walk directory (DESIGN.md).
        params: simulation options (the scenario's ``[simulation]`` table).
        robot: the :class:`passo.robot.Robot` (default: loaded from ``summary.json``).
        world: the :class:`passo.world.World` (default: loaded from ``summary.json["world"]``
            when present, else a bare floor).
        package_paths: extra folders for ``package://`` URIs.
        write: write the outputs (``False``: only return the result).
        disturb: a disturbance during the run (:func:`passo.simulation.simulate`).

    Raises:
        FileMissing: the directory or its ``trajectory.csv`` does not exist.
        TrajectoryError: the trajectory does not match the robot.
        SimulationError: MuJoCo cannot compile the robot.
    """
    params = params or SimulationParams()
    d = Path(walk_dir)
    if not d.is_dir():
        raise FileMissing(d, "walk directory")
    traj_path = d / "trajectory.csv"
    if not traj_path.exists():
        raise FileMissing(traj_path, "trajectory (trajectory.csv of the walk directory)")
    summary_path = d / "summary.json"
    summary = _read_json(summary_path) if summary_path.exists() else {}
    if robot is None:
        if not summary:
            raise FileMissing(summary_path, "walk summary (it names the robot)")
        robot = _load_robot_from(summary, d, package_paths)
    if world is None and params.obstacles != "none":
        world = _load_world_from(summary)
    ticks, duration = summary.get("ticks"), summary.get("duration_s")
    traj = JointTrajectory.from_csv(  # checked against the summary: a cut file is refused
        traj_path, expected_rows=ticks if isinstance(ticks, int) and not isinstance(ticks, bool) else None,
        expected_duration=duration if isinstance(duration, (int, float)) and not isinstance(duration, bool) else None)
    traj.check_joints(robot.joint_names)
    com_zmp = read_com_zmp(d / "com_zmp.csv") if (d / "com_zmp.csv").exists() else None
    footsteps = _read_json(d / "footsteps.json") if (d / "footsteps.json").exists() else {}
    with stage("simulation (MuJoCo)"):
        result, sim = simulate_trajectory(
            robot, traj, params, world=world, com_zmp=com_zmp, phases=summary.get("phases"),
            planned_final_stance=final_stance_of(footsteps), package_paths=package_paths, disturb=disturb)
    if write:
        result.extra["files"] = write_outputs(result, sim, params, d)
        simulated_trajectory(result, robot.joint_names).to_csv(d / "sim_trajectory.csv")
        result.extra["files"]["trajectory"] = "sim_trajectory.csv"
        record = result.to_json()
        write_json(d / "sim.json", record)
        if summary:
            summary["simulation"] = {k: record[k] for k in record if k not in ("params",)}
            if "checks" in summary:  # a walk's summary: its verdict now includes the physics
                set_walk_status(summary)
            write_json(summary_path, summary)
            if (d / "report.html").exists():
                from types import SimpleNamespace

                from passo.report import write_report

                write_report(SimpleNamespace(summary=summary), d, None)
    return result
