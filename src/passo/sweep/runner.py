"""``passo sweep``: expand a spec into jobs, run those not done yet, tabulate, report.

The results folder ``DIR`` holds:

* ``spec.toml`` — the spec it belongs to (a folder is one sweep: another spec is refused);
* ``jobs/JOB_ID/scene.toml`` (+ ``world.obj``) — every job's scenario, re-runnable alone with
  ``passo walk``; after the job, ``jobs/JOB_ID/walk/`` with its ``summary.json``,
  ``footsteps.json`` and ``sim.json``;
* ``rows.jsonl`` — a row per finished job, appended as it finishes (what a resumed sweep
  reads: jobs already there are not run again);
* ``results.csv`` (``results.parquet`` with pyarrow) and ``report.html``.
"""

from __future__ import annotations

import sys
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from passo.errors import OutputError
from passo.sweep.executor import Crashed, default_workers, map_jobs
from passo.sweep.job import row_template, run_job
from passo.sweep.results import ROWS_FILE, append_row, read_rows, scores, write_tables
from passo.sweep.scene_files import write_scene_files
from passo.sweep.spec import Job, SweepSpec, jobs


@dataclass
class SweepResult:
    """What a sweep left: the rows in job order, how many ran now, and the files."""

    rows: list[dict[str, Any]]
    ran: int
    skipped: int
    wall_s: float
    out_dir: Path
    files: list[Path] = field(default_factory=list)

    @property
    def scores(self) -> list[dict[str, Any]]:
        """Success rate per configuration (:func:`passo.sweep.results.scores`)."""
        return scores(self.rows)


def _claim(out: Path, spec: SweepSpec) -> None:
    out.mkdir(parents=True, exist_ok=True)
    kept = out / "spec.toml"
    if kept.exists() and kept.read_text() != spec.text:
        raise OutputError(f"{out} holds the results of another sweep spec ({kept}); "
                          "give another -o DIR, or remove it to start over")
    if not kept.exists():
        from passo._io import write_text

        write_text(kept, spec.text)


def run_sweep(spec: SweepSpec, out_dir: str | Path, *, workers: int | None = None, ray_address: str | None = None,
              progress: bool = True, job_fn: Callable[[Job], dict[str, Any]] = run_job) -> SweepResult:
    """Run the sweep into ``out_dir`` (module docstring); resumes what a previous run left.

    Args:
        workers: worker processes (default: one per core; 1: this process).
        ray_address: ``"local"`` or a Ray cluster's address (:func:`passo.sweep.executor.map_jobs`).
        progress: a bar on stderr with done / failed / remaining and the ETA.
    """
    t0 = time.perf_counter()
    out = Path(out_dir).resolve()
    _claim(out, spec)
    all_jobs = jobs(spec)
    for job in all_jobs:
        d = out / "jobs" / job.job_id
        if not (d / "scene.toml").exists():
            write_scene_files(d, job.scenario_toml, job.world_obj)
    rows_path = out / ROWS_FILE
    done = read_rows(rows_path)
    todo = [j for j in all_jobs if j.job_id not in done]
    bar = _bar(len(all_jobs), len(done), sum(r["status"] != "ok" for r in done.values()), progress, workers,
               ray_address)

    def keep(k: int, result: Any) -> None:
        job = todo[k]
        if isinstance(result, Crashed):
            row = row_template(job)
            row.update(status="crashed", cause="crashed", detail=result.message, attempts=2)
            files: dict[str, str] = {}
        else:
            row, files = result["row"], result.get("files", {})
        if files:
            walk = out / "jobs" / job.job_id / "walk"
            walk.mkdir(parents=True, exist_ok=True)
            for name, text in files.items():
                (walk / name).write_text(text)
        append_row(rows_path, row)
        done[job.job_id] = row
        if bar is not None:
            bar.update(row["status"] != "ok")

    try:
        map_jobs(job_fn, todo, workers=workers, ray_address=ray_address, on_result=keep)
    finally:
        if bar is not None:
            bar.close()
    rows = [done[j.job_id] for j in all_jobs]
    files = write_tables(out, rows)
    from passo.sweep.report import write_report

    files.append(write_report(out, spec, rows, all_jobs))
    return SweepResult(rows, len(todo), len(all_jobs) - len(todo), time.perf_counter() - t0, out, files)


class _Bar:
    """tqdm with done / failed / remaining in its postfix (its ETA is tqdm's own)."""

    def __init__(self, total: int, done: int, failed: int, where: str) -> None:
        from tqdm import tqdm

        self.total, self.done, self.failed = total, done, failed
        self.bar = tqdm(total=total, initial=done, desc=f"sweep ({where})", unit="job", file=sys.stderr,
                        dynamic_ncols=True, smoothing=0.1)
        self._post()

    def _post(self) -> None:
        self.bar.set_postfix_str(f"done {self.done}, failed {self.failed}, remaining {self.total - self.done}")

    def update(self, failed: bool) -> None:
        self.done += 1
        self.failed += int(failed)
        self._post()
        self.bar.update(1)

    def close(self) -> None:
        self.bar.close()


def _bar(total: int, done: int, failed: int, progress: bool, workers: int | None, ray: str | None) -> _Bar | None:
    from passo.progress import is_quiet

    if not progress or is_quiet():
        return None
    where = f"Ray {ray}" if ray else f"{workers or default_workers()} processes"
    return _Bar(total, done, failed, where)
