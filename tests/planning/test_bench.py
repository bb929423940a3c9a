"""``passo bench`` and the OMPL benchmark log: OMPL's own statistics script reads it."""

from __future__ import annotations

import sqlite3
from pathlib import Path

import pytest

from passo.cli import main
from passo.planning.benchmark import benchmark, write_log


def test_log_is_read_by_ompl_benchmark_statistics(tmp_path: Path) -> None:
    from ompl._benchmark_statistics import readBenchmarkLog

    exps = benchmark(["narrow_passage"], ["RRTConnect", "EST"], runs=2, time_limit=2.0,
                     ompl=True, workers=2)
    log = tmp_path / "b.log"
    write_log(log, exps)
    db = tmp_path / "b.db"
    readBenchmarkLog(str(db), [str(log)], moveitformat=False)
    con = sqlite3.connect(db)
    names = {r[0] for r in con.execute("SELECT name FROM plannerConfigs")}
    assert names == {"passo_RRTConnect", "ompl_RRTConnect", "passo_EST"}
    rows = con.execute("SELECT solved, time, status FROM runs").fetchall()
    assert len(rows) == 6 and all(r[0] == 1 and r[1] > 0 for r in rows)
    status = dict(con.execute("SELECT value, description FROM enums WHERE name='status'").fetchall())
    assert status[rows[0][2]] == "Exact solution"


def test_cli_list_and_run(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["bench", "--list"]) == 0
    assert "narrow_passage" in capsys.readouterr().out
    out = tmp_path / "x.log"
    assert main(["bench", "--problem", "rod_hole", "--planners", "rrtconnect", "--runs", "2",
                 "--time-limit", "3", "--workers", "1", "-o", str(out)]) == 0
    assert out.read_text().startswith("passo version")


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--problem", "nowhere"], "narrow_passage"),
        (["--planners", "RRTfoo"], "RRTConnect"),
        (["--time-limit", "0"], "--time-limit"),
        (["--runs", "0"], "runs"),
        (["--ray", "auto"], "ray"),
    ],
)
def test_bad_inputs(args: list[str], message: str, tmp_path: Path,
                    capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "x.log"
    assert main(["bench", "--problem", "narrow_passage", "--runs", "1", *args, "-o", str(out)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and message in err
    assert not out.exists()
