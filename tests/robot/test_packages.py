"""``package://`` URIs: explicit package paths, ROS_PACKAGE_PATH, folders above the URDF; meshes."""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import pytest

from passo.errors import PackageNotFound
from passo.robot import Robot, load_robot

DATA = Path(__file__).resolve().parent / "data"
MESH_BOT = DATA / "mesh_bot" / "urdf" / "mesh_bot.urdf"


@pytest.fixture(scope="module")
def mesh_bot() -> Robot:
    return load_robot(MESH_BOT)  # mesh_bot/ is a folder above the URDF


def test_meshes_of_three_formats_load(mesh_bot: Robot) -> None:
    kinds = {Path(o.meshPath).suffix for o in mesh_bot.collision_model.geometryObjects if o.meshPath}
    assert {".stl", ".obj", ".dae"} <= kinds
    assert all(Path(m).is_absolute() and m.is_file() for m in mesh_bot.description.meshes)


def test_sole_from_a_mesh_foot(mesh_bot: Robot) -> None:
    leg = mesh_bot.humanoid.legs["left"]
    assert leg.sole_size == pytest.approx((0.1, 0.06), abs=1e-6)
    assert leg.T_foot_sole.translation == pytest.approx(np.array([0.01, 0.0, -0.03]), abs=1e-6)
    assert mesh_bot.humanoid.legs["right"].foot_frame == "r_foot"


def test_explicit_package_path_and_ros_package_path(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    shutil.copytree(DATA / "mesh_bot", tmp_path / "pkgs" / "mesh_bot")
    lone = tmp_path / "elsewhere" / "bot.urdf"
    lone.parent.mkdir()
    shutil.copy(MESH_BOT, lone)
    monkeypatch.delenv("ROS_PACKAGE_PATH", raising=False)
    with pytest.raises(PackageNotFound, match="mesh_bot"):
        load_robot(lone, humanoid=False)
    r = load_robot(lone, package_paths=[tmp_path / "pkgs"], humanoid=False)
    assert all(str(tmp_path / "pkgs") in str(m) for m in r.description.meshes)
    r2 = load_robot(lone, package_paths=[tmp_path / "pkgs" / "mesh_bot"], humanoid=False)  # the package itself
    assert len(r2.description.meshes) == len(r.description.meshes)
    monkeypatch.setenv("ROS_PACKAGE_PATH", f"/nonexistent:{tmp_path / 'pkgs'}")
    r3 = load_robot(lone, humanoid=False)
    assert len(r3.description.meshes) == len(r.description.meshes)


@pytest.mark.parametrize("form", ["file://{abs}", "file://localhost{abs}", "file:meshes/a.stl",
                                  "file://meshes/a.stl", "meshes/a.stl", "meshes/A.STL", "{abs}"])
def test_mesh_uri_forms(tmp_path: Path, form: str) -> None:
    """Every way real URDFs write a mesh path finds the file: relative ones from the URDF's
    folder; a name in another case than the file's is taken and reported."""
    from passo.robot.packages import resolve_uri

    (tmp_path / "meshes").mkdir()
    mesh = tmp_path / "meshes" / "a.stl"
    mesh.write_text("solid a\nendsolid a\n")
    fixed: list[tuple[str, Path]] = []
    uri = form.format(abs=mesh)
    assert resolve_uri(uri, tmp_path, [], case_fixed=fixed) == mesh.resolve()
    assert fixed == ([(uri, mesh.resolve())] if "A.STL" in form else [])
