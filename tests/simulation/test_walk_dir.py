"""Walk directories: sim.json as DESIGN.md gives it, plots, keyframes, summary; bad inputs."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from passo.cli import main
from passo.errors import FileMissing, TrajectoryError
from passo.robot import load_robot
from passo.simulation import SimulationParams, simulate_walk_dir
from passo.trajectory import JointTrajectory

DESIGN_KEYS = {"fell", "final_base", "goal_error_m", "max_tilt_rad", "realtime_factor"}


@pytest.fixture(scope="module")
def mini():
    return load_robot("passo-mini")


def write_walk_dir(d: Path, robot, duration: float = 1.0) -> Path:
    """A standing 'walk': trajectory.csv, com_zmp.csv, footsteps.json, summary.json."""
    d.mkdir(parents=True, exist_ok=True)
    q = robot.q_standing
    t = np.arange(0.0, duration + 1e-9, 0.01)
    JointTrajectory(time=t, base=np.tile(q[:7], (len(t), 1)), joint_names=robot.joint_names,
                    positions=np.tile(q[7:], (len(t), 1))).to_csv(d / "trajectory.csv")
    from passo.kinematics import com

    c = com(robot, q)
    rows = np.column_stack([t, np.tile(c, (len(t), 1)), np.tile(c[:2], (len(t), 1))])
    np.savetxt(d / "com_zmp.csv", rows, delimiter=",", header="time,com_x,com_y,com_z,zmp_x,zmp_y", comments="")
    half = robot.humanoid.foot_separation / 2
    steps = [{"side": s, "x": 0.0, "y": y, "z": 0.0, "yaw": 0.0} for s, y in (("left", half), ("right", -half))]
    (d / "footsteps.json").write_text(json.dumps({"status": "exact", "footsteps": steps * 2}))
    summary = {"robot_urdf": str(robot.urdf_path), "phases": [{"t0": 0.0, "t1": duration, "support": ["left", "right"]}],
               "zmp_margin_min_m": 0.02, "collision_free": True}
    (d / "summary.json").write_text(json.dumps(summary))
    return d


def test_walk_dir_writes_sim_json_plots_keyframes_and_summary(tmp_path: Path, mini) -> None:
    d = write_walk_dir(tmp_path / "walk", mini)
    res = simulate_walk_dir(d, SimulationParams(stabilizer="dcm", keyframes=3, image_size=(160, 120)))
    sim = json.loads((d / "sim.json").read_text())
    assert DESIGN_KEYS <= set(sim)
    assert sim["fell"] is False and len(sim["final_base"]) == 4
    assert sim["goal_error_m"] == pytest.approx(res.goal_error_m) and sim["goal_error_m"] < 0.01
    assert sim["realtime_factor"] > 0 and sim["stabilizer"] == "dcm"
    assert sim["cop_zmp_error_rms_m"] < 0.005
    summary = json.loads((d / "summary.json").read_text())
    assert summary["simulation"]["fell"] is False and summary["robot_urdf"] == str(mini.urdf_path)
    for name in ("sim_base.png", "sim_cop_zmp.png", "sim_keyframes.png"):
        assert (d / name).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n", name
    assert "render_error" not in sim
    assert not list(d.glob(".*part*"))
    # what the physics did, in trajectory.csv's columns: it starts where the plan starts, and the
    # simulated joints track the commanded ones (a standing walk: within a few degrees)
    planned = JointTrajectory.from_csv(d / "trajectory.csv")
    simulated = JointTrajectory.from_csv(d / "sim_trajectory.csv")
    assert simulated.joint_names == mini.joint_names
    ref = planned.reorder(mini.joint_names)
    err = [np.max(np.abs(simulated.positions[:, k] - np.interp(simulated.time, planned.time, ref[:, k])))
           for k in range(len(mini.joint_names))]
    assert max(err) < 0.1
    assert np.linalg.norm(simulated.base[0, :2] - planned.base[0, :2]) < 0.01


def test_rendered_keyframes_show_the_robot(mini) -> None:
    from passo.simulation import build_sim_model
    from passo.simulation.render import render_frames

    sim = build_sim_model(mini, None, SimulationParams())
    q = mini.q_standing
    frames = render_frames(sim, [(0.0, sim.qpos_from(q[:7], q[7:]))], size=(96, 72))
    img = frames[0]
    assert img.shape == (72, 96, 3) and img.dtype == np.uint8
    centre = img[18:54, 36:60].astype(float)
    assert centre.std() > 10  # the robot, not an empty floor


def test_missing_walk_directory(tmp_path: Path, capsys) -> None:
    with pytest.raises(FileMissing, match="walk directory not found"):
        simulate_walk_dir(tmp_path / "nope")
    assert main(["simulate", str(tmp_path / "nope")]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("passo simulate: error: walk directory not found") and "\n" not in err


def test_trajectory_for_another_robot_is_rejected_and_nothing_is_written(tmp_path: Path, mini, capsys) -> None:
    d = write_walk_dir(tmp_path / "walk", mini, duration=0.2)
    traj = JointTrajectory.from_csv(d / "trajectory.csv")
    traj.joint_names[-1] = "tail_wag"
    traj.to_csv(d / "trajectory.csv")
    before = sorted(p.name for p in d.iterdir())
    with pytest.raises(TrajectoryError, match="tail_wag"):
        simulate_walk_dir(d)
    assert main(["simulate", str(d), "--no-render"]) == 2
    err = capsys.readouterr().err.strip()
    assert "trajectory columns do not match" in err and "\n" not in err
    assert sorted(p.name for p in d.iterdir()) == before
    assert "simulation" not in json.loads((d / "summary.json").read_text())


def test_cli_simulate_prints_the_verdict(tmp_path: Path, mini, capsys) -> None:
    d = write_walk_dir(tmp_path / "walk", mini, duration=0.3)
    cfg = tmp_path / "sim.toml"
    cfg.write_text('[simulation]\nkeyframes = 0\nhold_time = 0.2\n')
    assert main(["simulate", str(d), "--config", str(cfg), "--stabilizer", "zmp"]) == 0
    verdict = json.loads(capsys.readouterr().out)
    assert verdict["fell"] is False and verdict["stabilizer"] == "zmp"
    assert json.loads((d / "sim.json").read_text())["params"]["hold_time"] == 0.2


def test_robot_mujoco_rejects_exits_2_with_one_line(tmp_path: Path, capsys) -> None:
    """A walk directory whose URDF has a moving link without mass: MuJoCo refuses to compile it."""
    from tests.simulation.conftest import make_testbot_urdf

    urdf = tmp_path / "massless.urdf"
    urdf.write_text(make_testbot_urdf(massless_link=True))
    robot = load_robot(urdf)
    d = write_walk_dir(tmp_path / "walk", robot, duration=0.2)
    before = sorted(p.name for p in d.iterdir())
    assert main(["simulate", str(d), "--no-render"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len([line for line in err if "error" in line]) == 1
    assert "MuJoCo cannot compile" in err[-1] and "mass" in err[-1]
    assert sorted(p.name for p in d.iterdir()) == before


def test_world_named_in_the_summary_is_loaded(tmp_path: Path, mini) -> None:
    from passo.world import builtin_world_route

    d = write_walk_dir(tmp_path / "walk", mini, duration=0.3)
    start, _ = builtin_world_route("room")
    traj = JointTrajectory.from_csv(d / "trajectory.csv")
    traj.base[:] = mini.q_from(start, {})[:7]
    traj.to_csv(d / "trajectory.csv")
    summary = json.loads((d / "summary.json").read_text())
    summary["world"] = {"source": "room"}
    (d / "summary.json").write_text(json.dumps(summary))
    (d / "footsteps.json").unlink()  # the planned final stance then comes from the trajectory
    res = simulate_walk_dir(d, SimulationParams(keyframes=0))
    sim = json.loads((d / "sim.json").read_text())
    assert sim["world_obstacles"]["obstacles"] == "mesh" and sim["world_obstacles"]["count"] > 0
    assert not res.fell and res.goal_error_m < 0.005
