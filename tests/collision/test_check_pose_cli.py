"""``passo check-pose``: exit 0 free, 1 in collision (links printed), 2 on bad input."""

from __future__ import annotations

import json

import pytest

from passo.cli import main


def run(capsys, *argv):
    code = main(["check-pose", *argv])
    out, err = capsys.readouterr()
    return code, out, err


def test_free_pose_exits_0_and_writes_png(capsys, tmp_path):
    png = tmp_path / "free.png"
    code, out, _ = run(capsys, "--world", "room", "--robot", "robovie-x", "--pose", "0.6,0.7,0",
                       "--png", str(png))
    assert code == 0 and out.startswith("free")
    assert png.read_bytes()[:4] == b"\x89PNG"


def test_collision_exits_1_and_names_links(capsys):
    code, out, _ = run(capsys, "--world", "room", "--robot", "robovie-x", "--pose", "0.03,0.7,0.3",
                       "--json")
    assert code == 1
    data = json.loads(out)
    assert data["free"] is False and data["links"]
    assert all("world" in p for p in data["pairs"])


@pytest.mark.parametrize("argv,needle", [
    (["--world", "nowhere", "--robot", "robovie-x", "--pose", "0,0,0"], "nowhere"),
    (["--world", "room", "--robot", "robovie-x", "--pose", "0,nan,0"], "finite"),
    (["--world", "room", "--robot", "robovie-x", "--pose", "0,0"], "3"),
    (["--world", "room", "--robot", "/no/such/robot.urdf", "--pose", "0,0,0"], "robot.urdf"),
])
def test_bad_input_exits_2_with_one_line(capsys, tmp_path, argv, needle):
    png = tmp_path / "out.png"
    code, _, err = run(capsys, *argv, "--png", str(png))
    assert code == 2
    assert len(err.strip().splitlines()) == 1 and needle in err
    assert not png.exists() and list(tmp_path.iterdir()) == []
