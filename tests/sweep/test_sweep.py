"""Sweeps: the same table in one process, a process pool and on Ray; resume; failures; crashes."""

from __future__ import annotations

import csv
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from passo.sweep import jobs, run_sweep, spec_from_text, wilson
from passo.sweep.job import row_template
from passo.sweep.results import COLUMNS, MEASURED, read_rows

SMALL = """
name = "small"
seeds = 3
robots = ["passo-mini", "robovie-x"]
simulate = false

[[scenes]]
generator = "clutter"
size = [1.4, 1.4]
density = 0.04
distance = 0.3

[[scenes]]
generator = "corridor"
length = 1.3
doors = 1
door_widths = [0.55]
"""


def table(directory: Path) -> list[dict[str, str]]:
    with open(directory / "results.csv") as f:
        return [{k: v for k, v in r.items() if k not in MEASURED} for r in csv.DictReader(f)]


@pytest.fixture(scope="module")
def serial(tmp_path_factory):
    out = tmp_path_factory.mktemp("serial")
    return out, run_sweep(spec_from_text(SMALL), out, workers=1, progress=False)


@pytest.mark.timeout(1200)  # a dozen whole-pipeline jobs on a loaded 2-core machine
def test_one_process_runs_every_job_and_writes_the_table_and_report(serial) -> None:
    out, res = serial
    spec = spec_from_text(SMALL)
    assert len(res.rows) == 2 * 2 * 3 == len(jobs(spec))
    assert [r["job_id"] for r in res.rows] == [j.job_id for j in jobs(spec)]
    rows = table(out)
    assert list(rows[0]) == [c for c in COLUMNS if c not in MEASURED]
    assert all(r["status"] in ("ok", "failed") for r in rows)
    ok = [r for r in res.rows if r["status"] == "ok"]
    assert ok and all(r["steps"] > 0 and r["zmp_margin_min_m"] > 0 for r in ok)
    assert all(r["t_footsteps_s"] is not None for r in ok)
    html = (out / "report.html").read_text()
    assert "Wilson" in html and "passo-mini · clutter · default" in html
    for j in jobs(spec):  # every job's scenario is there, re-runnable alone
        assert (out / "jobs" / j.job_id / "scene.toml").exists()


@pytest.mark.timeout(1200)  # a dozen whole-pipeline jobs on a loaded 2-core machine
def test_process_pool_gives_the_same_table(serial, tmp_path) -> None:
    out, _ = serial
    run_sweep(spec_from_text(SMALL), tmp_path, workers=2, progress=False)
    assert table(tmp_path) == table(out)
    assert len({r["worker"] for r in read_rows(tmp_path / "rows.jsonl").values()}) == 2


@pytest.mark.timeout(1200)  # a dozen whole-pipeline jobs on a loaded 2-core machine
def test_local_ray_cluster_gives_the_same_table(serial, tmp_path) -> None:
    ray = pytest.importorskip("ray")
    out, _ = serial
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    try:
        run_sweep(spec_from_text(SMALL), tmp_path, ray_address="local", progress=False)
    finally:
        ray.shutdown()
    assert table(tmp_path) == table(out)
    assert os.getpid() not in {r["worker"] for r in read_rows(tmp_path / "rows.jsonl").values()}


RESUME = SMALL.replace('robots = ["passo-mini", "robovie-x"]', 'robots = ["robovie-x"]').replace("seeds = 3", "seeds = 2")


@pytest.mark.timeout(1200)  # a dozen whole-pipeline jobs on a loaded 2-core machine
def test_killed_sweep_resumes_and_runs_every_job_exactly_once(tmp_path) -> None:
    spec_path = tmp_path / "spec.toml"
    spec_path.write_text(RESUME)
    out = tmp_path / "out"
    env = dict(os.environ, PASSO_QUIET="1")
    p = subprocess.Popen([sys.executable, "-m", "passo", "sweep", str(spec_path), "-o", str(out), "--workers", "1"],
                         env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    rows = out / "rows.jsonl"
    deadline = time.time() + 600
    while time.time() < deadline and p.poll() is None and not (rows.exists() and rows.read_text().count("\n") >= 1):
        time.sleep(0.2)
    p.send_signal(signal.SIGKILL)
    p.wait()
    before = read_rows(rows)
    assert 1 <= len(before) < 4, "the sweep was killed mid-way"
    res = run_sweep(spec_from_text(RESUME, base_dir=tmp_path), out, workers=1, progress=False)
    assert res.skipped == len(before) and res.ran == 4 - len(before)
    ids = [json.loads(line)["job_id"] for line in rows.read_text().splitlines()]
    assert sorted(ids) == sorted(j.job_id for j in jobs(spec_from_text(RESUME))), "each job exactly once"
    for job_id, row in before.items():  # the rows of the killed run are kept as they were
        assert read_rows(rows)[job_id] == row
    # a second resume has nothing left to run
    assert run_sweep(spec_from_text(RESUME), out, workers=1, progress=False).ran == 0


def test_another_spec_in_the_same_folder_is_refused(serial) -> None:
    from passo.errors import OutputError

    out, _ = serial
    with pytest.raises(OutputError, match="another sweep"):
        run_sweep(spec_from_text(RESUME), out, workers=1, progress=False)


INFEASIBLE = """
seeds = [0]
robots = ["robovie-x"]
simulate = false

[[scenes]]
name = "slit"                 # a 0.2 m doorway: on the floor map a 2 cm disc passes, no robot does
generator = "corridor"
length = 1.3
doors = 1
door_widths = [0.2]
clearance = 0.02

[[scenes]]
generator = "corridor"
length = 1.3
doors = 1
door_widths = [0.55]
"""


def test_failing_job_is_recorded_with_its_cause_and_the_sweep_goes_on(tmp_path) -> None:
    res = run_sweep(spec_from_text(INFEASIBLE), tmp_path, workers=1, progress=False)
    by = {r["scene"]: r for r in res.rows}
    assert by["slit"]["status"] == "failed"
    assert by["slit"]["cause"] in ("footsteps infeasible", "invalid stance")
    assert by["slit"]["detail"]
    assert by["corridor"]["status"] == "ok"
    assert by["slit"]["cause"] in (tmp_path / "report.html").read_text()


def crashing_job(job):
    """Kills its worker process for the job named in $CRASH_ALWAYS; for $CRASH_ONCE only the first time."""
    if job.job_id == os.environ["CRASH_ALWAYS"]:
        os._exit(3)
    marker = Path(os.environ["CRASH_MARKER"])
    if job.job_id == os.environ["CRASH_ONCE"] and not marker.exists():
        marker.write_text("crashed once")
        os._exit(3)
    row = row_template(job)
    row["status"] = "ok"
    return {"row": row, "files": {}}


def test_crashing_worker_is_retried_once_and_reported(tmp_path, monkeypatch) -> None:
    spec = spec_from_text(SMALL)
    ids = [j.job_id for j in jobs(spec)]
    monkeypatch.setenv("CRASH_ALWAYS", ids[3])
    monkeypatch.setenv("CRASH_ONCE", ids[7])
    monkeypatch.setenv("CRASH_MARKER", str(tmp_path / "marker"))
    res = run_sweep(spec, tmp_path / "out", workers=2, progress=False, job_fn=crashing_job)
    by = {r["job_id"]: r for r in res.rows}
    assert by[ids[3]]["status"] == "crashed" and by[ids[3]]["cause"] == "crashed"
    assert by[ids[3]]["attempts"] == 2 and "died" in by[ids[3]]["detail"]
    assert by[ids[7]]["status"] == "ok"  # crashed once, then ran alone and finished
    assert sum(r["status"] == "ok" for r in res.rows) == len(ids) - 1
    assert len(read_rows(tmp_path / "out" / "rows.jsonl")) == len(ids)


PUSHED = """
seeds = [0]
robots = ["robovie-x"]
simulate = true

[[scenes]]
generator = "corridor"
length = 1.3
doors = 1
door_widths = [0.55]

[push]
impulse = 3.0
window = [0.5, 0.5]
"""


@pytest.mark.timeout(1200)  # a dozen whole-pipeline jobs on a loaded 2-core machine
def test_a_hard_push_makes_the_robot_fall_and_is_recorded(tmp_path) -> None:
    res = run_sweep(spec_from_text(PUSHED), tmp_path, workers=1, progress=False)
    (row,) = res.rows
    assert row["cause"] == "fell" and row["fell"] is True
    assert row["push_impulse_ns"] == 3.0
    assert row["push_time_s"] == pytest.approx(0.5 * row["duration_s"], abs=1e-3)
    summary = json.loads((tmp_path / "jobs" / row["job_id"] / "walk" / "summary.json").read_text())
    assert summary["push"]["applied_at_s"] >= summary["push"]["time_s"]
    assert summary["simulation"]["fall_time_s"] >= summary["push"]["applied_at_s"]


def test_wilson_interval() -> None:
    lo, hi = wilson(95, 100)
    assert lo == pytest.approx(0.8882, abs=1e-3) and hi == pytest.approx(0.9785, abs=1e-3)
    assert wilson(0, 10)[0] == 0.0 and wilson(10, 10)[1] == 1.0


def test_example_spec_is_valid() -> None:
    from passo.sweep import EXAMPLE

    spec = spec_from_text(EXAMPLE)
    assert len(jobs(spec)) == len(spec.robots) * len(spec.scenes) * len(spec.seeds)
    assert spec.push is not None


def test_cli_example_and_bad_input(tmp_path, capsys) -> None:
    from passo.cli import main

    assert main(["sweep", "--example"]) == 0
    assert "[[scenes]]" in capsys.readouterr().out
    bad = tmp_path / "bad.toml"
    bad.write_text(SMALL.replace("density = 0.04", "densty = 0.04"))
    out = tmp_path / "out"
    assert main(["sweep", str(bad), "-o", str(out)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "densty" in err
    assert not out.exists()
    assert main(["sweep", str(tmp_path / "missing.toml"), "-o", str(out)]) == 2
