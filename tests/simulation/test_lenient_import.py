"""The MuJoCo import reads the URDF as passo's loader normalized it: the quirky variants of
``tests/robot/lenient_variants.py`` (unnamed materials, relative mesh paths, mesh names in
another case than the files, ``file://`` and ``package://`` URIs) stand in MuJoCo as the clean
robot does. Before, a relative mesh path was resolved against the URDF *file* and crashed it."""

from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path
from typing import Any

import mujoco
import pytest
from tests.robot.lenient_variants import VARIANTS, n_collision, write_variant

from passo.robot import load_robot
from passo.simulation import SimulationParams, simulate_trajectory
from passo.simulation.scenarios import standing
from passo.simulation.urdf_import import prepare_urdf

PARAMS = SimulationParams(keyframes=0, hold_time=0.0, settle_time=0.0)


def _robot_collision_geoms(sim) -> int:
    m = sim.model
    return int(sum(1 for g in range(m.ngeom) if sim.robot_bodies[m.geom_bodyid[g]]
                   and (m.geom_contype[g] or m.geom_conaffinity[g])))


@pytest.mark.parametrize("variant", VARIANTS)
def test_variant_stands_in_mujoco(tmp_path: Path, variant: str) -> None:
    urdf = write_variant(tmp_path, variant)
    robot = load_robot(urdf)
    res, sim = simulate_trajectory(robot, standing(robot, 1.5), PARAMS)
    assert not res.fell
    assert res.max_tilt_rad < 0.02
    assert max(res.foot_slip_m.values()) < 0.005
    assert _robot_collision_geoms(sim) == n_collision(urdf.read_text())
    if variant != "unnamed_materials":
        assert sim.model.nmesh == n_collision(urdf.read_text())


def test_a_urdf_file_alone_is_normalized_the_same_way(tmp_path: Path) -> None:
    """A URDF given by path (no passo robot) gets the same normalization: relative meshes from
    its folder, on-disk case, named materials."""
    urdf = write_variant(tmp_path, "all")
    text, assets = prepare_urdf(urdf)
    root = ET.fromstring(text)
    assert not assets
    files = [Path(str(m.get("filename"))) for m in root.iter("mesh")]
    assert len(files) == n_collision(urdf.read_text()) and all(f.is_file() for f in files)
    spec = mujoco.MjSpec.from_string(text)
    assert spec.compile().nmesh == len(files)


def test_relative_meshes_of_a_xacro_are_found_from_its_folder(tmp_path: Path) -> None:
    """An expanded xacro lives in a cache folder: its relative mesh paths still mean the xacro's."""
    urdf = write_variant(tmp_path, "relative")
    xacro = urdf.with_suffix(".urdf.xacro")
    xacro.write_text(urdf.read_text().replace("<robot ", '<robot xmlns:xacro="http://www.ros.org/wiki/xacro" ', 1))
    robot = load_robot(xacro)
    assert robot.urdf_path.parent != xacro.parent
    res, _ = simulate_trajectory(robot, standing(robot, 0.5), PARAMS)
    assert not res.fell
    again = load_robot(robot.urdf_path)  # as `passo simulate DIR` does from summary.json
    assert again.collision_model.ngeoms == robot.collision_model.ngeoms == n_collision(urdf.read_text())


@pytest.mark.slow
def test_cli_walk_and_simulate_a_quirky_robot(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """`passo walk … --simulate` of the variant with every quirk: planned, simulated, kept (it
    used to stop at the MuJoCo import with exit 2 and throw the finished walk away); `passo
    simulate DIR` reloads the robot from summary.json and runs again."""
    from passo.cli import main
    from passo.progress import is_quiet, set_quiet

    quiet = is_quiet()
    set_quiet(False)  # the notes are what this test reads (other tests may have silenced them)
    try:
        _walk_and_simulate(tmp_path, capsys, main)
    finally:
        set_quiet(quiet)


def _walk_and_simulate(tmp_path: Path, capsys: pytest.CaptureFixture[str], main: Any) -> None:
    import json

    urdf = write_variant(tmp_path, "all")
    out = tmp_path / "walk"
    code = main(["walk", "--world", "empty", "--robot", str(urdf), "--start", "0,0,0", "--goal", "0.3,0,0",
                 "--simulate", "-o", str(out)])
    err = capsys.readouterr().err
    assert code == 0, err
    assert "upper/lower case" in err and err.count("upper/lower case") <= 2  # walk's load + sim's
    sim = json.loads((out / "sim.json").read_text())
    assert not sim["fell"] and sim["goal_error_m"] < 0.05
    (out / "sim.json").unlink()
    assert main(["simulate", str(out)]) == 0
    assert not json.loads((out / "sim.json").read_text())["fell"]
