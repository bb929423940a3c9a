"""The verdict of a walk: ``ok`` only when every stage that ran passed; a fall, a final stance
off the plan or a simulation that could not run make the commands exit 1, and ``summary.json``
and ``report.html`` say which check failed (the planned walk is kept)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from tests.simulation.test_walk_dir import write_walk_dir

from passo.cli import main
from passo.robot import load_robot
from passo.simulation.scenarios import leaning
from passo.walk_status import describe_failures, walk_status

OK_CHECKS = {"zmp_ok": True, "collision_free": True, "joint_limits_ok": True}


@pytest.fixture(scope="module")
def mini():
    return load_robot("passo-mini")


def _walk_summary(d: Path) -> dict:
    """Make the walk directory's summary a planned walk's: every planning check passed."""
    s = json.loads((d / "summary.json").read_text())
    s.update({"checks": dict(OK_CHECKS), "status": "ok", "failed_checks": []})
    (d / "summary.json").write_text(json.dumps(s))
    (d / "report.html").write_text("<html>old</html>")
    return s


def test_status_names_the_most_serious_failure() -> None:
    sim_ok = {"fell": False, "goal_error_m": 0.01, "goal_tolerance_m": 0.05}
    assert walk_status({"checks": OK_CHECKS}) == ("ok", [])
    assert walk_status({"checks": OK_CHECKS, "simulation": sim_ok}) == ("ok", [])
    assert walk_status({"checks": {**OK_CHECKS, "zmp_ok": False}}) == ("checks_failed", ["multibody_zmp"])
    fell = {**sim_ok, "fell": True}
    assert walk_status({"checks": {**OK_CHECKS, "collision_free": False}, "simulation": fell}) == (
        "fell", ["collision", "fell"])
    far = {**sim_ok, "goal_error_m": 0.06}
    assert walk_status({"checks": OK_CHECKS, "simulation": far}) == ("off_plan", ["final_stance"])
    assert walk_status({"checks": OK_CHECKS, "simulation": {"error": "MuJoCo cannot compile"}}) == (
        "simulation_failed", ["simulation_error"])
    assert "60 mm from the plan" in describe_failures(["final_stance"], {"simulation": far})


def test_simulate_exits_1_after_a_fall_and_the_summary_and_report_say_fell(tmp_path: Path, mini, capsys) -> None:
    d = write_walk_dir(tmp_path / "walk", mini)
    leaning(mini, 0.8, duration=2.0, ramp=1.0).to_csv(d / "trajectory.csv")  # tips over, every time
    _walk_summary(d)
    assert main(["simulate", str(d), "--no-render"]) == 1
    out, err = capsys.readouterr()
    verdict = json.loads(out)
    assert verdict["fell"] is True and verdict["status"] == "fell"
    assert err.strip().splitlines()[-1].startswith("passo simulate: fell in the simulation at t = ")
    sim = json.loads((d / "sim.json").read_text())
    assert sim["fell"] is True and sim["status"] == "fell"
    s = json.loads((d / "summary.json").read_text())
    assert s["status"] == "fell" and "fell" in s["failed_checks"]
    html = (d / "report.html").read_text()
    assert "FELL" in html and "fell: fell in the simulation" in html


def test_simulate_exits_1_when_the_final_stance_is_off_the_plan(tmp_path: Path, mini, capsys) -> None:
    d = write_walk_dir(tmp_path / "walk", mini, duration=0.3)
    _walk_summary(d)
    cfg = tmp_path / "sim.toml"
    cfg.write_text("[simulation]\nkeyframes = 0\nhold_time = 0.2\ngoal_tolerance_m = 1e-6\n")
    assert main(["simulate", str(d), "--config", str(cfg)]) == 1
    verdict = json.loads(capsys.readouterr().out)
    assert verdict["fell"] is False and verdict["status"] == "off_plan"
    s = json.loads((d / "summary.json").read_text())
    assert s["status"] == "off_plan" and s["failed_checks"] == ["final_stance"]
    # the same walk within the default 5 cm: ok, exit 0, and the report says so again
    assert main(["simulate", str(d), "--no-render"]) == 0
    capsys.readouterr()
    s = json.loads((d / "summary.json").read_text())
    assert s["status"] == "ok" and s["failed_checks"] == []
    assert "result</th><td>ok<" in (d / "report.html").read_text()


SHORT_WALK = ('start = [0.0, 0.0, 0.0]\ngoal = [0.15, 0.0, 0.0]\n[world]\nsource = "empty"\n'
              '[robot]\nsource = "passo-mini"\n[footsteps]\nuntil_first_solution = true\n'
              '[output]\nplots = false\n')


def test_walk_that_falls_in_physics_exits_1_and_keeps_the_planned_walk(tmp_path: Path, capsys) -> None:
    """Servos a hundred times too weak (and no feed-forward) cannot hold the robot up."""
    f = tmp_path / "weak.toml"
    f.write_text(SHORT_WALK + '[simulation]\nkp = 0.1\nkd = 0.001\nscale_gains = false\nfeedforward = "none"\n'
                 'render = false\n')
    out = tmp_path / "walk"
    assert main(["walk", str(f), "-o", str(out)]) == 1
    stdout, err = capsys.readouterr()
    assert "simulation: fell" in stdout and "status: fell" in stdout
    assert err.strip().splitlines()[-1].startswith("passo walk: fell: fell in the simulation")
    s = json.loads((out / "summary.json").read_text())
    assert s["status"] == "fell" and s["failed_checks"] == ["fell"]
    assert s["checks"]["zmp_ok"] and s["collision_free"]  # the plan itself passed its checks
    assert s["simulation"]["fell"] is True and json.loads((out / "sim.json").read_text())["status"] == "fell"
    assert {"footsteps.json", "trajectory.csv", "com_zmp.csv", "report.html"} <= {p.name for p in out.iterdir()}
    assert "FELL" in (out / "report.html").read_text()
    assert set(s["cpu_times_s"]) == set(s["timings_s"]) and s["cpu_times_s"]["simulation"] > 0


def test_a_simulation_that_cannot_run_keeps_the_planned_walk(tmp_path: Path, capsys, monkeypatch) -> None:
    import passo.simulation
    from passo.errors import SimulationError

    def broken(*args, **kwargs):
        raise SimulationError("MuJoCo cannot compile the robot: mesh 'pelvis.stl' not found")

    monkeypatch.setattr(passo.simulation, "simulate_walk_dir", broken)
    f = tmp_path / "s.toml"
    f.write_text(SHORT_WALK + "[simulation]\nrender = false\n")
    out = tmp_path / "walk"
    assert main(["walk", str(f), "-o", str(out)]) == 1
    _, err = capsys.readouterr()
    assert "simulation_failed: the simulation failed: MuJoCo cannot compile" in err
    s = json.loads((out / "summary.json").read_text())
    assert s["status"] == "simulation_failed" and s["simulation"]["error"].startswith("MuJoCo cannot compile")
    assert (out / "trajectory.csv").exists() and "FAILED to run" in (out / "report.html").read_text()
