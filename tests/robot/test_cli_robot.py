"""``passo robot``: the summary, ``--json`` as DESIGN.md gives it, ``--srdf``, bad input."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from passo.cli import main


def test_json_is_the_contract(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["robot", "robovie-x", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert set(out) == {"name", "urdf", "mass", "height", "joints", "groups", "legs", "standing"}
    assert out["name"] == "robovie-x" and Path(out["urdf"]).is_absolute()
    assert len(out["joints"]) == 17
    assert set(out["joints"][0]) == {"name", "type", "lower", "upper"}
    assert set(out["legs"]) == {"left", "right"}
    assert set(out["legs"]["left"]) == {"joints", "foot", "sole"}
    assert len(out["legs"]["left"]["sole"]) == 4 and len(out["legs"]["left"]["sole"][0]) == 2
    assert set(out["groups"]) >= {"left_leg", "right_leg", "left_arm", "right_arm", "head", "whole_body"}
    assert set(out["standing"]) == {j["name"] for j in out["joints"]}


def test_table_and_srdf(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    srdf = tmp_path / "mini.srdf"
    frames = tmp_path / "frames.png"
    assert main(["robot", "passo-mini", "--srdf", str(srdf), "--samples", "300", "--frames", str(frames)]) == 0
    text = capsys.readouterr().out
    assert "DoF: 20 joints" in text and "sole 0.100 x 0.060 m" in text and "Never" in text
    assert "<disable_collisions" in srdf.read_text()
    assert frames.stat().st_size > 1000


def test_bad_robot_exits_2_one_line_no_output(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    bad = tmp_path / "bad.urdf"
    bad.write_text("<robot name='x'><link name='a'>")
    srdf = tmp_path / "out.srdf"
    assert main(["robot", str(bad), "--srdf", str(srdf)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "not well-formed XML" in err
    assert not srdf.exists()
    assert main(["robot", "robovie-x", "--samples", "-3"]) == 2
    assert "--samples" in capsys.readouterr().err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["bad.urdf"]


def test_xacro_args_on_the_command_line(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    from tests.robot.urdf_snippets import biped

    body = biped().split("?>", 1)[1]
    text = body.replace('<robot name="toy_biped">', '<robot name="toy_biped" xmlns:xacro="http://www.ros.org/wiki/xacro">'
                        '<xacro:arg name="w" default="0.06"/>', 1).replace("0.1 0.06 0.01", "0.1 $(arg w) 0.01")
    (tmp_path / "toy.xacro").write_text(text)
    assert main(["robot", str(tmp_path / "toy.xacro"), "--xacro-arg", "w:=0.07", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["legs"]["left"]["sole"][0] == pytest.approx([0.05, 0.035])
    assert main(["robot", str(tmp_path / "toy.xacro"), "--xacro-arg", "w=0.07"]) == 2
    assert "NAME:=VALUE" in capsys.readouterr().err
