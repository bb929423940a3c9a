"""``passo motion --kinodynamic`` and the kinodynamic ``passo bench`` problems."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from passo.cli import main

BASE = ["motion", "--world", "empty", "--robot", "passo-mini", "--pose", "0,0,0",
        "--group", "l_shoulder_pitch", "--start", "0", "--goal=-1.4", "--kinodynamic",
        "--torque-limit", "0.05", "--goal-tolerance", "0.15"]


def test_kinodynamic_motion_writes_states_controls_durations(tmp_path: Path) -> None:
    out = tmp_path / "path.json"
    rc = main([*BASE, "--planner", "SST", "--time-limit", "30", "-o", str(out)])
    assert rc == 0
    d = json.loads(out.read_text())
    assert d["kinodynamic"] and d["status"] == "exact" and d["planner"] == "SST"
    assert d["control"] == "torque" and d["joint_names"] == ["l_shoulder_pitch"]
    assert d["state_names"] == ["l_shoulder_pitch", "v_l_shoulder_pitch"]
    n = len(d["durations"])
    assert len(d["states"]) == n + 1 == len(d["path"]) and len(d["controls"]) == n
    assert d["states"][0] == [0.0, 0.0] and np.all(np.abs(d["controls"]) <= 0.05)
    assert d["duration_s"] == pytest.approx(sum(d["durations"]) * d["step_s"])
    assert d["replay"]["in_goal"] and d["replay"]["matches_plan"]
    assert abs(d["states"][-1][0] + 1.4) <= 0.15
    assert (tmp_path / "path.png").stat().st_size > 1000


@pytest.mark.parametrize(("args", "message"), [
    (["--control", "jerk"], "unknown control type 'jerk'"),
    (["--planner", "RRTConnect"], "unknown control planner 'RRTConnect'"),
    (["--goal-tolerance", "0"], "goal tolerance must be > 0"),
    (["--torque-limit", "-1"], "torque limits must be positive"),
])
def test_bad_kinodynamic_inputs_exit_2_without_output(
        args: list[str], message: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "path.json"
    rc = main([*BASE, *args, "--time-limit", "1", "-o", str(out)])
    err = capsys.readouterr().err.strip()
    assert rc == 2 and message in err and "\n" not in err
    assert not out.exists() and not (tmp_path / "path.png").exists()


def test_bench_runs_control_planners_in_ompl_log_format(tmp_path: Path) -> None:
    log = tmp_path / "kino.log"
    rc = main(["bench", "--problem", "kino_swing", "--planners", "RRT,SST", "--runs", "2",
               "--time-limit", "10", "--workers", "1", "-o", str(log)])
    assert rc == 0
    text = log.read_text()
    assert "kino_swing" in text and "control_RRT" in text and "control_SST" in text
    assert "solved BOOLEAN" in text and "control duration REAL" in text
