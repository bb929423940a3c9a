"""COLLADA up axes: read from the file header; meshes turned only when a humanoid needs it."""

from __future__ import annotations

from pathlib import Path

import coal
import numpy as np
import pinocchio as pin
import pytest
import trimesh

from passo.robot import load_robot
from passo.robot.geometry import object_points
from passo.robot.mesh_axes import (
    apply_up_axis,
    collada_up_axis,
    has_turned_collada,
    up_axis_correction,
)

MESH_BOT = Path(__file__).resolve().parent / "data" / "mesh_bot" / "urdf" / "mesh_bot.urdf"


@pytest.fixture(scope="module")
def box_files(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    """A 0.1 × 0.2 × 0.3 m box as COLLADA declared y-up (trimesh's default), z-up and x-up."""
    text = trimesh.exchange.dae.export_collada(trimesh.creation.box((0.1, 0.2, 0.3))).decode()
    assert "<up_axis>Y_UP</up_axis>" in text
    d = tmp_path_factory.mktemp("dae")
    out = {}
    for axis in "XYZ":
        out[axis] = d / f"box_{axis}.dae"
        out[axis].write_text(text.replace("<up_axis>Y_UP</up_axis>", f"<up_axis>{axis}_UP</up_axis>"))
    (d / "box.stl").write_bytes(trimesh.exchange.stl.export_stl(trimesh.creation.box((0.1, 0.2, 0.3))))
    out["stl"] = d / "box.stl"
    return out


def _geometry(path: Path) -> pin.GeometryModel:
    mesh = coal.MeshLoader().load(str(path))
    gm = pin.GeometryModel()
    obj = pin.GeometryObject("box", 0, pin.SE3.Identity(), mesh)
    obj.meshPath = str(path)
    gm.addGeometryObject(obj)
    return gm


def test_declared_axis_is_read(box_files: dict[str, Path], tmp_path: Path) -> None:
    assert [collada_up_axis(str(box_files[a])) for a in "XYZ"] == ["X", "Y", "Z"]
    assert collada_up_axis(str(tmp_path / "absent.dae")) == "Z"  # unreadable: taken as it is
    assert up_axis_correction(str(box_files["stl"])) is None
    assert up_axis_correction(str(box_files["Z"])) is None


@pytest.mark.parametrize(("axis", "extent"), [("Y", (0.1, 0.3, 0.2)), ("X", (0.3, 0.2, 0.1)), ("Z", (0.1, 0.2, 0.3))])
def test_turned_so_that_the_declared_axis_is_up(box_files: dict[str, Path], axis: str, extent: tuple) -> None:
    gm = _geometry(box_files[axis])
    raw = np.ptp(object_points(gm.geometryObjects[0]), axis=0)
    assert raw == pytest.approx([0.1, 0.2, 0.3], abs=1e-6)  # coal keeps the raw coordinates
    assert has_turned_collada(gm) == (axis != "Z")
    assert apply_up_axis(gm) == (axis != "Z")
    assert np.ptp(object_points(gm.geometryObjects[0]), axis=0) == pytest.approx(extent, abs=1e-6)


def test_a_humanoid_with_plausible_raw_meshes_keeps_them() -> None:
    robot = load_robot(MESH_BOT)  # its thigh.dae is trimesh's: labelled y-up, drawn z-up
    assert has_turned_collada(robot.collision_model) and not robot.collada_up_axis
    assert all(leg.sole_size[0] > leg.sole_size[1] for leg in robot.humanoid.legs.values())
