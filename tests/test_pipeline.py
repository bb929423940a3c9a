"""The whole pipeline and ``passo walk``: the walk directory, the checks, every bad input."""

from __future__ import annotations

import csv
import json
from pathlib import Path

import numpy as np
import pytest
import trimesh

from passo.cli import main
from passo.errors import GoalInCollision, StartInCollision, Unreachable
from passo.pipeline import run_scenario
from passo.scenario import scenario_from_dict

FAST = {"time_limit": 3.0, "until_first_solution": True}
WALK_FILES = {"footsteps.json", "trajectory.csv", "com_zmp.csv", "summary.json", "report.html"}


@pytest.fixture(scope="module")
def pen_world(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A 2 × 1.2 m floor with a closed pen of walls around (1.5, 0.6) and a post at (0.3, 0.2)."""
    parts = [trimesh.creation.box((2.0, 1.2, 0.02), trimesh.transformations.translation_matrix((1.0, 0.6, -0.01)))]
    for cx, cy, sx, sy in ((1.5, 0.35, 0.5, 0.04), (1.5, 0.85, 0.5, 0.04), (1.25, 0.6, 0.04, 0.5), (1.75, 0.6, 0.04, 0.5),
                           (0.3, 0.2, 0.1, 0.1)):
        parts.append(trimesh.creation.box((sx, sy, 0.3), trimesh.transformations.translation_matrix((cx, cy, 0.15))))
    path = tmp_path_factory.mktemp("world") / "pen.stl"
    trimesh.util.concatenate(parts).export(path)
    return path


@pytest.fixture(scope="module")
def walk_dir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("walks") / "walk"
    scenario = scenario_from_dict({"start": [-0.25, 0.0, 0.0], "goal": [0.1, 0.05, 0.4], "world": {"source": "empty"},
                                   "robot": {"source": "passo-mini"}, "footsteps": FAST,
                                   "walking": {"generator": "preview"}})
    run_scenario(scenario, out)
    return out


def test_walk_directory_holds_what_design_lists(walk_dir: Path) -> None:
    names = {p.name for p in walk_dir.iterdir()}
    assert WALK_FILES <= names
    assert {"footsteps.png", "com_zmp_plane.png", "com_zmp_time.png", "joints.png", "stages.png"} <= names
    assert all(n in WALK_FILES or n.endswith(".png") for n in names)


def test_summary_and_files_agree(walk_dir: Path) -> None:
    s = json.loads((walk_dir / "summary.json").read_text())
    for key in ("robot_urdf", "feet", "phases", "zmp_margin_min_m", "collision_free"):
        assert key in s
    assert Path(s["robot_urdf"]).is_absolute() and Path(s["robot_urdf"]).exists()
    assert set(s["feet"]) == {"left", "right"} and len(s["feet"]["left"]["sole"]) == 4
    assert s["zmp_margin_min_m"] >= 0.005 and s["checks"]["zmp_fraction_outside"] == 0.0
    assert isinstance(s["collision_free"], bool) and s["checks"]["collision_ticks_checked"] == s["ticks"]
    fs = json.loads((walk_dir / "footsteps.json").read_text())
    assert fs["status"] == "exact" and len(fs["footsteps"]) == s["steps"] + 2
    with open(walk_dir / "trajectory.csv") as f:
        header = next(csv.reader(f))
    assert header[:8] == ["time", "base_x", "base_y", "base_z", "base_qx", "base_qy", "base_qz", "base_qw"]
    data = np.loadtxt(walk_dir / "trajectory.csv", delimiter=",", skiprows=1)
    cz = np.loadtxt(walk_dir / "com_zmp.csv", delimiter=",", skiprows=1)
    assert len(data) == len(cz) == s["ticks"]
    assert np.allclose(np.diff(data[:, 0]), 1.0 / s["control_rate_hz"])
    # the walk ends where the footstep plan ends: the CoM over the middle of the goal stance
    last = fs["footsteps"][-2:]
    assert cz[-1, 1:3] == pytest.approx([(last[0]["x"] + last[1]["x"]) / 2, (last[0]["y"] + last[1]["y"]) / 2], abs=2e-3)
    html = (walk_dir / "report.html").read_text()
    assert "multibody ZMP" in html and 'src="footsteps.png"' in html and "Time per stage" in html


def test_start_in_collision_is_refused(pen_world: Path, tmp_path: Path) -> None:
    sc = scenario_from_dict({"start": [0.3, 0.2, 0.0], "goal": [0.8, 0.6, 0.0], "world": {"source": str(pen_world)},
                             "robot": {"source": "passo-mini"}, "footsteps": FAST})
    with pytest.raises(StartInCollision, match="start is in collision"):
        run_scenario(sc, tmp_path / "w")
    assert not (tmp_path / "w").exists()


def test_goal_unreachable_is_refused(pen_world: Path, tmp_path: Path) -> None:
    sc = scenario_from_dict({"start": [0.4, 0.7, 0.0], "goal": [1.5, 0.6, 0.0], "world": {"source": str(pen_world)},
                             "robot": {"source": "passo-mini"}, "footsteps": {"time_limit": 1.0}})
    with pytest.raises(Unreachable, match="unreachable"):
        run_scenario(sc, tmp_path / "w")
    assert not (tmp_path / "w").exists()


def test_goal_in_collision_is_refused(pen_world: Path, tmp_path: Path) -> None:
    sc = scenario_from_dict({"start": [0.4, 0.7, 0.0], "goal": [1.5, 0.35, 0.0], "world": {"source": str(pen_world)},
                             "robot": {"source": "passo-mini"}, "footsteps": FAST})
    with pytest.raises(GoalInCollision):
        run_scenario(sc, tmp_path / "w")


def _cli(argv: list[str], capsys: pytest.CaptureFixture[str]) -> tuple[int, str, str]:
    code = main(argv)
    out, err = capsys.readouterr()
    return code, out, err


def test_cli_bad_inputs_exit_2_with_one_line(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    f = tmp_path / "s.toml"
    f.write_text('goal = [1, 0, 0]\n[world]\nsource = "empty"\n[robot]\nsource = "passo-mini"\n')
    code, _, err = _cli(["walk", str(f), "-o", str(tmp_path / "o1")], capsys)
    assert code == 2 and len(err.strip().splitlines()) == 1 and "missing the key 'start'" in err
    f.write_text('start = [0, 0, 0]\ngoal = [1, 0, 0]\n[world]\nsource = "empty"\n[robot]\nsource = "passo-mini"\n'
                 '[walking]\ngenerator = "zmp"\n')
    code, _, err = _cli(["walk", str(f), "-o", str(tmp_path / "o2")], capsys)
    assert code == 2 and "unknown walking generator 'zmp'; known: lipm, preview" in err
    code, _, err = _cli(["walk", "--world", "empty", "--robot", "passo-mini", "--start", "0,0",
                           "--goal", "1,0,0", "-o", str(tmp_path / "o3")], capsys)
    assert code == 2 and "--start" in err
    code, _, err = _cli(["walk", "--world", "empty", "--robot", "nobody", "--start", "0,0,0",
                           "--goal", "1,0,0", "-o", str(tmp_path / "o4")], capsys)
    assert code == 2 and "nobody" in err
    code, _out, err = _cli(["walk", "--world", "empty", "--start", "0,0,0", "--goal", "1,0,0"], capsys)
    assert code == 2 and "missing --robot" in err
    assert not any(tmp_path.glob("o*"))


def test_cli_walk_writes_the_directory(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "cli-walk"
    code, stdout, _err = _cli(["walk", "--world", "empty", "--robot", "robovie-x", "--start", "0,0,0",
                              "--goal", "0.2,0,0", "--generator", "lipm", "-o", str(out)], capsys)
    assert code in (0, 1)  # 1: a check failed (the directory is written all the same)
    assert WALK_FILES <= {p.name for p in out.iterdir()}
    s = json.loads((out / "summary.json").read_text())
    assert s["generator"] == "lipm" and s["robot_name"] == "robovie-x"
    assert (code == 0) == (s["status"] == "ok")
    assert f"wrote {out}" in stdout


def test_fit_gives_a_fast_swing_more_time_and_respects_the_limits() -> None:
    from passo.pipeline import swing_time_scale, walk_footsteps
    from passo.robot import load_robot
    from passo.walking import WalkingParams, footsteps_from_parameters

    robot = load_robot("passo-mini")
    w, fwd = robot.humanoid.foot_separation, robot.humanoid.step_limits.max_forward
    # four ordinary steps, then a long, wide, turned one (as goal stances often are)
    steps = footsteps_from_parameters([(0.0, w, 0.0)] + [(0.8 * fwd, w, 0.0)] * 4 + [(fwd, w + 0.03, 0.2)])
    assert max(swing_time_scale(steps, robot.humanoid), key=swing_time_scale(steps, robot.humanoid).get) == 6
    out = walk_footsteps(robot, steps, WalkingParams())
    assert out.limits.ok, out.limits.to_json()
    assert out.zmp.min_margin >= 0.005
    assert len(out.plan.meta["fit"]) >= 2 and 6 in out.plan.meta["step_scale"]


# The last eight footsteps of robovie-x's room route (0.6, 0.7) → (3.3, 0.8): a diagonal
# side-step whose goal step leaves a wide stance (0.12 m apart sideways, 0.055 m ahead).
WIDE_GOAL = [("right", 3.095, 0.915), ("left", 3.125, 0.985), ("right", 3.155, 0.865), ("left", 3.185, 0.935),
             ("right", 3.215, 0.815), ("left", 3.245, 0.885), ("right", 3.3, 0.761), ("left", 3.3, 0.839)]


def test_robovie_x_last_swing_out_of_a_wide_goal_stance_stays_balanced() -> None:
    """The last swing starts from the wide stance: at lift-off the leg is at full stretch; the
    whole body once flipped its knee back there (joints 5 × too fast, the multibody ZMP
    decimetres outside the soles). The fitted walk keeps the ZMP inside with the required
    margin and the joints within their velocity limits."""
    from passo.pipeline import walk_footsteps
    from passo.robot import load_robot
    from passo.walking import WalkingParams

    robot = load_robot("robovie-x")
    steps = [{"side": s, "x": x, "y": y, "z": 0.0, "yaw": 0.0} for s, x, y in WIDE_GOAL]
    out = walk_footsteps(robot, steps, WalkingParams())
    assert out.limits.ok, out.limits.to_json()
    assert out.zmp.ok and out.zmp.min_margin >= 0.005, out.zmp.to_json()
