"""``passo footsteps``: files written on success, one line and exit 2 on bad input."""

from __future__ import annotations

import json

import pytest

from passo.cli import main


def run(capsys, *argv):
    code = main(["footsteps", *argv])
    out = capsys.readouterr()
    return code, out.out, out.err


BASE = ["--world", "corridor", "--robot", "passo-mini"]


def test_writes_plan_and_png(tmp_path, capsys, monkeypatch):
    monkeypatch.setenv("MPLBACKEND", "Agg")
    out = tmp_path / "plan.json"
    code, stdout, _ = run(capsys, *BASE, "--start", "0.4,0.4,0", "--goal", "1.4,0.4,0", "-o", str(out),
                          "--first-solution", "--initial-epsilon", "3", "--time-limit", "20")
    assert code == 0, stdout
    d = json.loads(out.read_text())
    assert d["status"] == "exact" and len(d["footsteps"]) >= 4
    assert d["feet"]["left"]["frame"] and len(d["feet"]["right"]["sole"]) == 4
    png = out.with_suffix(".png")
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert "steps" in stdout


@pytest.mark.parametrize("argv, needle", [
    (["--robot", "no-such-robot", "--world", "corridor", "--start", "0.4,0.4,0", "--goal", "1,0.4,0"], "no-such-robot"),
    ([*BASE, "--start", "nan,0.4,0", "--goal", "1,0.4,0"], "finite"),
    ([*BASE, "--start", "0.4,0.4", "--goal", "1,0.4,0"], "3 comma-separated"),
])
def test_bad_arguments(argv, needle, tmp_path, capsys):
    out = tmp_path / "plan.json"
    code, _, err = run(capsys, *argv, "-o", str(out))
    assert code == 2 and needle in err and len(err.strip().splitlines()) == 1
    assert not out.exists() and list(tmp_path.iterdir()) == []


def test_bad_footstep_files(tmp_path, capsys):
    empty = tmp_path / "empty.json"
    empty.write_text(json.dumps({"footsteps": {"x": [], "y": [], "theta": []}}))
    far = tmp_path / "far.json"
    far.write_text(json.dumps({"footsteps": {"x": [0.03, 0.5], "y": [0.09, 0.09], "theta": [0, 0]}}))
    for f, needle in ((empty, "at least one step"), (far, "footstep 1")):
        out = tmp_path / "plan.json"
        code, _, err = run(capsys, *BASE, "--start", "0.4,0.4,0", "--goal", "1,0.4,0", "-o", str(out),
                           "--footstep-set", str(f))
        assert code == 2 and needle in err and len(err.strip().splitlines()) == 1
        assert not out.exists()


def test_bad_poses_on_the_world(tmp_path, capsys):
    out = tmp_path / "plan.json"
    code, _, err = run(capsys, *BASE, "--start=-3,0.4,0", "--goal", "1,0.4,0", "-o", str(out))
    assert code == 2 and "off the map" in err and not out.exists()
    code, _, err = run(capsys, "--world", "corridor", "--robot", "robovie-x", "--start", "0.4,0.4,0",
                       "--goal", "1,0.4,1.0", "-o", str(out))
    assert code == 2 and "cannot turn" in err and not out.exists()
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("kind", ["stance_heading", "heading_lattice"])
def test_stance_heuristics_from_the_cli(kind, tmp_path, capsys, monkeypatch):
    monkeypatch.setenv("MPLBACKEND", "Agg")
    out = tmp_path / "plan.json"
    code, stdout, _ = run(capsys, *BASE, "--start", "0.4,0.4,0", "--goal", "1.2,0.4,0.5", "-o", str(out),
                          "--heuristic", kind, "--first-solution", "--initial-epsilon", "3",
                          "--time-limit", "20")
    assert code == 0, stdout
    assert json.loads(out.read_text())["status"] == "exact"


def test_unknown_heuristic_is_refused(tmp_path, capsys):
    out = tmp_path / "plan.json"
    code, _, err = run(capsys, *BASE, "--start", "0.4,0.4,0", "--goal", "1,0.4,0", "--heuristic", "nope", "-o", str(out))
    assert code == 2 and "nope" in err and err.count("\n") == 1 and not out.exists()
