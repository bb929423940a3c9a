"""``passo motion``: path.json as DESIGN.md gives it, and bad inputs (exit 2, one line, no file)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from passo.cli import main

BASE = ["motion", "--world", "room", "--robot", "passo-mini", "--pose", "1.45,0.72,1.5708",
        "--group", "left_arm"]


def test_motion_writes_path_json_and_png(tmp_path: Path) -> None:
    out = tmp_path / "path.json"
    rc = main([*BASE, "--start", "0,0.25,-0.2", "--goal=-2.2,0.25,-0.6", "--planner", "rrtconnect",
               "--time-limit", "5", "-o", str(out), "--trajectory", str(tmp_path / "t.csv")])
    assert rc == 0
    d = json.loads(out.read_text())
    assert d["status"] == "exact" and d["planner"] == "RRTConnect" and d["group"] == "left_arm"
    assert d["path"][0] == [0.0, 0.25, -0.2] and len(d["base_pose"]) == 3
    assert "l_shoulder_pitch" not in d["fixed_joints"] and "head_yaw" in d["fixed_joints"]
    assert (tmp_path / "path.png").stat().st_size > 1000
    assert (tmp_path / "t.csv").read_text().startswith("time,base_x")


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--start", "0,0.25,-0.2", "--goal", "0,0.25,9", "--planner", "RRT"], "joint limits"),
        (["--start", "0,0.25,-0.2", "--goal", "0,0.25,-0.6", "--planner", "RRTfoo"], "PRMstar"),
        (["--start", "0,0.25,-0.2", "--goal", "0,0.25,-0.6", "--time-limit", "0"], "--time-limit"),
        (["--start", "0,0.25", "--goal", "0,0.25,-0.6"], "3 joint values"),
    ],
)
def test_bad_inputs_exit_2_without_output(
    args: list[str], message: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "path.json"
    assert main([*BASE, *args, "-o", str(out)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and message in err
    assert list(tmp_path.iterdir()) == []


def test_unknown_group(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    args = [a if a != "left_arm" else "tail" for a in BASE]
    assert main([*args, "--start", "0", "--goal", "0", "-o", str(tmp_path / "p.json")]) == 2
    assert "left_arm" in capsys.readouterr().err


def test_start_in_collision_names_the_links(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    args = [a if a != "1.45,0.72,1.5708" else "0.8,1.85,0" for a in BASE]  # under the table
    out = tmp_path / "p.json"
    assert main([*args, "--start", "0,0.25,-0.2", "--goal", "0,0.25,-0.6", "-o", str(out)]) == 2
    err = capsys.readouterr().err
    assert "start is in collision" in err and "world" in err
    assert not out.exists()
