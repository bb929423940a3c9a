"""Bad inputs give a clear message before any server starts."""

from __future__ import annotations

import argparse
import socket

import pytest

from passo.cli import main
from passo.errors import FileMissing, ViewerError
from passo.viewer.server import check_port_free, find_free_port
from passo.viewer.walk_data import WalkData


def test_missing_walk_directory(tmp_path):
    with pytest.raises(FileMissing, match="walk directory"):
        WalkData.load(tmp_path / "nope")


def test_directory_without_summary(tmp_path):
    with pytest.raises(ViewerError, match="summary.json"):
        WalkData.load(tmp_path)


def test_broken_summary(tmp_path):
    (tmp_path / "summary.json").write_text("{broken")
    with pytest.raises(ViewerError, match="not valid JSON"):
        WalkData.load(tmp_path)


def test_broken_trajectory(tmp_path):
    (tmp_path / "summary.json").write_text("{}")
    (tmp_path / "trajectory.csv").write_text("time,a\n0,1\n")
    with pytest.raises(ViewerError, match="header"):
        WalkData.load(tmp_path)


def test_port_in_use_suggests_another():
    port = find_free_port()
    with socket.socket() as s:
        s.bind(("127.0.0.1", port))
        s.listen()
        with pytest.raises(ViewerError, match=f"--port {port + 1}"):
            check_port_free("127.0.0.1", port)


def test_cli_missing_directory_exits_2(tmp_path, capsys):
    assert main(["view", str(tmp_path / "missing"), "--port", str(find_free_port())]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "walk directory not found" in err


def test_cli_port_in_use_exits_2(capsys):
    port = find_free_port()
    with socket.socket() as s:
        s.bind(("127.0.0.1", port))
        s.listen()
        assert main(["view", "--port", str(port)]) == 2
    err = capsys.readouterr().err
    assert "already in use" in err and err.count("\n") == 1


def test_cli_missing_scenario_exits_2(tmp_path, capsys):
    assert main(["view", str(tmp_path / "nope.toml"), "--port", str(find_free_port())]) == 2
    assert "scenario not found" in capsys.readouterr().err


def _ns(**kw):
    base = dict(source=None, world=None, robot=None, package_path=[], seed=0, port=find_free_port(),
                host="127.0.0.1", config=None, start=None, goal=None)
    base.update(kw)
    return argparse.Namespace(**base)


def test_walk_directory_and_scenario_rebuild_the_run(tmp_path):
    """``passo view DIR`` and ``passo view SCENARIO``: world, robot, poses and the walk come back."""
    from passo.pipeline import run_scenario
    from passo.scenario import load_scenario
    from passo.viewer.launch import viewer_from_args

    scen = tmp_path / "s.toml"
    scen.write_text('start = [0.0, 0.0, 0.0]\ngoal = [0.2, 0.0, 0.0]\n[world]\nsource = "empty"\n'
                    '[robot]\nsource = "passo-mini"\n[footsteps]\ntime_limit = 2.0\n[output]\nreport = false\nplots = false\n')
    run_scenario(load_scenario(scen), tmp_path / "walk")
    v = viewer_from_args(_ns(source=str(tmp_path / "walk")))
    assert v.robot.name == "passo-mini" and v.world is not None and v.floor_map is not None
    assert v.trajectory is not None and v.trajectory.joint_names
    assert v.plan_data is not None and len(v.plan_data["footsteps"]) >= 4
    assert v.start_pose == (0.0, 0.0, 0.0) and v.goal_pose == (0.2, 0.0, 0.0)
    q = v.current_q()
    assert q.shape == (v.robot.model.nq,)
    v2 = viewer_from_args(_ns(source=str(scen)))
    assert v2.goal_pose == (0.2, 0.0, 0.0) and v2.world is not None and v2.trajectory is None
