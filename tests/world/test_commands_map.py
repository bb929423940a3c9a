"""The world's CLI: passo map, map-info, builtins, demo — outputs and bad input (exit 2, one line)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
import trimesh

from passo.cli import main
from passo.world import OccupancyOctree


def _run(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    status = main(list(argv))
    out, err = capsys.readouterr()
    return status, out, err


def test_map_writes_a_bt_that_octomap_reads(tmp_path: Path, capsys) -> None:
    mesh = tmp_path / "box.stl"
    trimesh.creation.box(extents=(1.0, 1.0, 0.5)).export(mesh)
    out = tmp_path / "box.bt"
    status, stdout, _ = _run(capsys, "map", str(mesh), "-o", str(out), "--resolution", "0.1", "--fill",
                             "--png", str(tmp_path / "pics"))
    assert status == 0 and "wrote" in stdout
    tree = OccupancyOctree.read(out)
    assert tree.stats()["occupied_volume_m3"] == pytest.approx(0.5, rel=0.35)
    assert (tmp_path / "pics" / "floor_map.png").stat().st_size > 1000
    assert (tmp_path / "pics" / "octree_slices.png").stat().st_size > 1000


def test_map_info_json(tmp_path: Path, capsys) -> None:
    status, stdout, _ = _run(capsys, "map-info", "room", "--json", "--resolution", "0.1")
    info = json.loads(stdout)
    assert status == 0 and info["resolution_m"] == 0.1 and info["occupied_leaves"] > 0
    assert info["floor_in_model"] is True
    status, stdout, _ = _run(capsys, "map-info", "corridor")
    assert status == 0 and "occupied volume" in stdout


@pytest.mark.parametrize(
    ("argv", "match"),
    [
        (["map", "{tmp}/missing.obj", "-o", "{tmp}/o.bt"], "not found"),
        (["map", "{tmp}/mesh.fbx", "-o", "{tmp}/o.bt"], "unsupported"),
        (["map", "room", "-o", "{tmp}/o.txt"], ".bt"),
        (["map", "room", "-o", "{tmp}/o.bt", "--resolution", "0"], "resolution"),
        (["map", "room", "-o", "{tmp}/o.bt", "--resolution", "0.00005"], "GiB"),
        (["map", "room", "-o", "{tmp}/o.bt", "--bbox", "1", "1", "1", "0", "0", "0"], "min exceeds max"),
        (["map-info", "{tmp}/cut.bt"], "truncated or corrupt"),
        (["map-info", "atlantis"], "unknown world"),
    ],
)
def test_bad_input_exits_2_with_one_line_and_no_output(tmp_path: Path, capsys, argv, match) -> None:
    (tmp_path / "mesh.fbx").write_text("x")
    good = tmp_path / "good.bt"
    main(["map", "empty", "-o", str(good), "--resolution", "0.1"])
    (tmp_path / "cut.bt").write_bytes(good.read_bytes()[:-40])
    capsys.readouterr()
    before = set(tmp_path.iterdir())
    status, _, err = _run(capsys, *[a.format(tmp=tmp_path) for a in argv])
    assert status == 2
    assert len(err.strip().splitlines()) == 1 and match in err
    assert set(tmp_path.iterdir()) == before  # nothing left behind


def test_builtins_json(capsys) -> None:
    status, stdout, _ = _run(capsys, "builtins")
    data = json.loads(stdout)
    assert status == 0 and "room" in data["worlds"] and isinstance(data["robots"], list)
    assert len(data["details"]["worlds"]["room"]["start"]) == 3


def test_demo_writes_the_world_stages(tmp_path: Path, capsys) -> None:
    out = tmp_path / "demo"
    status, stdout, _ = _run(capsys, "demo", "-o", str(out), "--resolution", "0.05")
    assert status == 0
    for name in ("world.bt", "floor_map.npz", "world.json", "floor_map.png", "octree_slices.png"):
        assert (out / name).is_file(), name
    assert "floor map" in stdout and "pictures" in stdout
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".")]
    # the demo is the whole pipeline: its walk passes every check and the robot stays up
    import json

    summary = json.loads((out / "summary.json").read_text())
    assert summary["status"] == "ok", summary["checks"]
    assert summary["collision_free"] is True and summary["zmp_margin_min_m"] >= 0.005
    assert summary["simulation"]["fell"] is False and summary["simulation"]["goal_error_m"] < 0.05
    for name in ("report.html", "footsteps.json", "trajectory.csv", "com_zmp.csv", "sim.json"):
        assert (out / name).is_file(), name
