"""The shared plumbing: atomic outputs, the CLI's error handling, trajectories."""

from __future__ import annotations

import numpy as np
import pytest

from passo import PassoError
from passo._io import atomic_dir, atomic_path, write_json
from passo.cli import build_parser, main
from passo.errors import FileMissing, TrajectoryError, UnknownName
from passo.trajectory import JointTrajectory


def test_atomic_path_leaves_nothing_on_failure(tmp_path):
    target = tmp_path / "out.json"
    with pytest.raises(RuntimeError), atomic_path(target) as tmp:
        tmp.write_text("half")
        raise RuntimeError("boom")
    assert list(tmp_path.iterdir()) == []


def test_atomic_dir_replaces_only_on_success(tmp_path):
    out = tmp_path / "run"
    with atomic_dir(out) as d:
        write_json(d / "a.json", {"x": 1})
    assert (out / "a.json").exists()
    with pytest.raises(ValueError), atomic_dir(out) as d:
        write_json(d / "b.json", {"x": 2})
        raise ValueError
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run"]
    assert sorted(p.name for p in out.iterdir()) == ["a.json"]


def test_errors_are_passo_errors_with_facts():
    e = UnknownName("planner", "foo", ["RRT", "PRM"])
    assert isinstance(e, PassoError) and e.known == ["PRM", "RRT"] and "PRM, RRT" in str(e)
    f = FileMissing("/nope.stl", "mesh", searched=["/a", "/b"])
    assert "/nope.stl" in str(f) and "/a" in str(f)


def test_cli_help_lists_commands(capsys):
    parser = build_parser()
    with pytest.raises(SystemExit) as ex:
        parser.parse_args(["--help"])
    assert ex.value.code == 0


def test_cli_passo_error_is_one_line_exit_2(capsys, monkeypatch):
    import passo.cli as cli

    def boom(args):
        raise UnknownName("world", "atlantis", ["room"])

    parser = cli.build_parser()
    real_build = cli.build_parser

    def fake_build():
        p = real_build()
        sub = next(a for a in p._actions if a.dest == "command")
        sp = sub.add_parser("boom")
        sp.set_defaults(func=boom)
        return p

    monkeypatch.setattr(cli, "build_parser", fake_build)
    assert parser is not None
    assert main(["boom"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "atlantis" in err and "Traceback" not in err


def test_trajectory_csv_round_trip(tmp_path):
    rng = np.random.default_rng(0)
    t = np.arange(5) * 0.005
    base = np.tile([0, 0, 0.3, 0, 0, 0, 1.0], (5, 1))
    pos = rng.normal(size=(5, 3))
    traj = JointTrajectory(t, base, ["a", "b", "c"], pos)
    traj.to_csv(tmp_path / "trajectory.csv")
    back = JointTrajectory.from_csv(tmp_path / "trajectory.csv")
    assert back.joint_names == ["a", "b", "c"]
    np.testing.assert_allclose(back.positions, pos, rtol=1e-8)
    np.testing.assert_allclose(back.reorder(["c", "a", "b"])[:, 0], pos[:, 2], rtol=1e-8)
    with pytest.raises(TrajectoryError, match="missing d"):
        back.check_joints(["a", "b", "c", "d"])


def test_trajectory_rejects_bad_files(tmp_path):
    bad = tmp_path / "t.csv"
    bad.write_text("t,x\n1,2\n")
    with pytest.raises(TrajectoryError, match="header"):
        JointTrajectory.from_csv(bad)
    with pytest.raises(FileMissing):
        JointTrajectory.from_csv(tmp_path / "none.csv")
    with pytest.raises(TrajectoryError, match="increasing"):
        JointTrajectory([0, 0], np.zeros((2, 7)), [], np.zeros((2, 0)))


def test_outputs_get_the_usual_modes(tmp_path):
    import os
    import stat

    mask = os.umask(0o022)
    try:
        write_json(tmp_path / "a.json", {})
        with atomic_dir(tmp_path / "d") as d:
            write_json(d / "b.json", {})
    finally:
        os.umask(mask)
    assert stat.S_IMODE((tmp_path / "a.json").stat().st_mode) == 0o644
    assert stat.S_IMODE((tmp_path / "d").stat().st_mode) == 0o755
