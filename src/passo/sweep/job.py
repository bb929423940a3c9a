"""One sweep job: the whole pipeline on one scene, its outcome as one row of the results table.

A job never raises for what its scene or its robot did: every outcome is a row whose
``cause`` names the stage that failed —

==================== =====================================================================
``invalid stance``   the start or goal stance collides or has no foothold
``footsteps infeasible`` the footstep planner found no path
``walk infeasible``  the walking pattern or the whole-body IK could not reach a step
``walk check``       the walk was made but a check failed (``detail``: ZMP, collisions, limits)
``fell``             the simulated robot fell
``goal error``       it stayed up but ended further than ``goal_tolerance`` from the goal
``error``            anything else the code raised (``detail`` says what)
``crashed``          the worker process died, twice (set by the runner, not here)
==================== =====================================================================

The job runs in a temporary folder (a worker on another machine needs no shared disk) and
returns the row and the walk's small files (``summary.json``, ``footsteps.json``,
``sim.json``) as text for the driver to keep.
"""

from __future__ import annotations

import json
import os
import tempfile
import time
import traceback
from pathlib import Path
from typing import Any

from passo.errors import (
    GoalInCollision,
    PassoError,
    StartInCollision,
    Unreachable,
    WalkingError,
)
from passo.sweep.scene_files import write_scene_files
from passo.sweep.spec import Job

KEPT_FILES = ("summary.json", "footsteps.json", "sim.json")
STAGES = {"robot": "robot", "world": "world", "start/goal check": "stances", "footsteps": "footsteps",
          "walking pattern": "walking", "whole-body IK": "walking", "multibody ZMP correction": "walking",
          "check: multibody ZMP": "checks", "check: collisions": "checks", "simulation": "simulation"}
"""The pipeline's timed stages, grouped into the table's ``t_*`` columns [s]."""
TIME_COLUMNS = tuple(f"t_{s}_s" for s in dict.fromkeys(STAGES.values()))


def _cause_of(e: BaseException) -> tuple[str, str]:
    if isinstance(e, (StartInCollision, GoalInCollision)):
        return "invalid stance", "stances"
    if isinstance(e, Unreachable):
        return "footsteps infeasible", "footsteps"
    if isinstance(e, WalkingError):
        return "walk infeasible", "walking"
    return "error", ""


def row_template(job: Job) -> dict[str, Any]:
    """The row of a job before it ran (every column present)."""
    row: dict[str, Any] = {
        "job_id": job.job_id, "index": job.index, "config": job.config, "robot": job.robot, "scene": job.scene,
        "generator": job.generator, "variant": job.variant, "seed": job.seed, "scene_seed": job.scene_seed,
        "status": "failed", "cause": "", "stage": "", "detail": "", "steps": None, "duration_s": None,
        "zmp_margin_min_m": None, "collision_free": None, "fell": None, "goal_error_m": None,
        "max_tilt_rad": None, "realtime_factor": None,
        "push_impulse_ns": job.push["impulse"] if job.push else None,
        "push_time_s": None, "attempts": 1, "t_total_s": None,
    }
    row.update({c: None for c in TIME_COLUMNS})
    return row


def run_job(job: Job) -> dict[str, Any]:
    """Run one job; ``{"row": …, "files": {name: text}}`` (see the module docstring)."""
    from passo.pipeline import run_scenario
    from passo.progress import set_quiet
    from passo.scenario import load_scenario

    set_quiet(True)
    row = row_template(job)
    files: dict[str, str] = {}
    t0 = time.perf_counter()
    from passo._io import outside_output_set

    with tempfile.TemporaryDirectory(prefix="passo-job-") as tmp, outside_output_set():
        path = write_scene_files(Path(tmp), job.scenario_toml, job.world_obj)
        walk = Path(tmp) / "walk"
        try:
            scenario = load_scenario(path)
            simulate_now = job.simulate and job.push is None
            outcome = run_scenario(scenario, walk, simulate=simulate_now)
            if job.simulate and job.push is not None:
                _simulate_pushed(job, scenario, outcome, walk, row)
            summary = json.loads((walk / "summary.json").read_text())
            _fill(row, summary, job)
        except PassoError as e:
            row["cause"], row["stage"] = _cause_of(e)
            row["detail"] = " ".join(str(e).split())[:300]
        except Exception as e:  # a bug, not the scene: the row says where, the sweep goes on
            row["cause"], row["detail"] = "error", f"{type(e).__name__}: {e}"[:300]
            row["traceback"] = traceback.format_exc(limit=6)
        for name in KEPT_FILES:
            if (walk / name).exists():
                files[name] = (walk / name).read_text()
    row["t_total_s"] = round(time.perf_counter() - t0, 3)
    row["worker"] = os.getpid()
    return {"row": row, "files": files}


def _simulate_pushed(job: Job, scenario: Any, outcome: Any, walk: Path, row: dict[str, Any]) -> None:
    from passo.simulation import SimulationParams, simulate_walk_dir
    from passo.sweep.push import Push

    assert job.push is not None
    push = Push(job.push["fraction"] * float(outcome.summary["duration_s"]), job.push["impulse"],
                job.push["angle"])
    t0 = time.perf_counter()
    simulate_walk_dir(walk, SimulationParams.from_dict(scenario.simulation or {}), robot=outcome.robot,
                      world=outcome.world, package_paths=scenario.robot.get("package_path", ()), disturb=push)
    summary = json.loads((walk / "summary.json").read_text())
    summary.setdefault("timings_s", {})["simulation"] = round(time.perf_counter() - t0, 4)
    summary["push"] = {"time_s": push.time_s, "applied_at_s": push.applied_at, "impulse_ns": push.impulse,
                       "angle_rad": push.angle}
    (walk / "summary.json").write_text(json.dumps(summary, indent=2))
    row["push_time_s"] = round(push.time_s, 4)


def _fill(row: dict[str, Any], summary: dict[str, Any], job: Job) -> None:
    """The row's measurements and verdict from a walk's ``summary.json``."""
    checks = summary.get("checks", {})
    sim = summary.get("simulation") if isinstance(summary.get("simulation"), dict) else None
    row.update(steps=summary.get("steps"), duration_s=summary.get("duration_s"),
               zmp_margin_min_m=summary.get("zmp_margin_min_m"), collision_free=summary.get("collision_free"))
    for stage_name, seconds in summary.get("timings_s", {}).items():
        col = STAGES.get(stage_name)
        if col is not None:
            key = f"t_{col}_s"
            row[key] = round((row[key] or 0.0) + float(seconds), 4)
    if sim is not None:
        row.update(fell=bool(sim.get("fell")), goal_error_m=sim.get("goal_error_m"),
                   max_tilt_rad=sim.get("max_tilt_rad"), realtime_factor=sim.get("realtime_factor"))
    failed = [name for name, key in (("ZMP", "zmp_ok"), ("collisions", "collision_free"),
                                     ("joint limits", "joint_limits_ok")) if checks.get(key) is False]
    status = summary.get("status")
    if failed or (status not in ("ok", "fell") and not (sim and sim.get("fell"))):
        row["cause"], row["stage"] = "walk check", "checks"
        row["detail"] = ", ".join(failed) or f"status {status}"
    elif sim is not None and sim.get("fell"):
        row["cause"], row["stage"] = "fell", "simulation"
        t = sim.get("fall_time_s")
        row["detail"] = f"fell at {t:.2f} s of {summary.get('duration_s')} s" if t is not None else "fell"
    elif sim is not None and float(sim.get("goal_error_m", 0.0)) > job.goal_tolerance:
        row["cause"], row["stage"] = "goal error", "simulation"
        row["detail"] = f"ended {sim['goal_error_m']:.3f} m from the goal (tolerance {job.goal_tolerance} m)"
    else:
        row["status"] = "ok"
