"""Mesh import: every format, COLLADA units, up axis, cropping, and every bad input."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import trimesh

from passo.errors import FileMissing, InvalidArgument, MeshError, UnsupportedFormat
from passo.world.mesh_io import collada_unit, load_mesh

DAE = """<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit meter="{unit}" name="u"/><up_axis>Z_UP</up_axis></asset>
  <library_geometries><geometry id="g"><mesh>
    <source id="p"><float_array id="pa" count="9">0 0 0 100 0 0 0 50 10</float_array>
      <technique_common><accessor source="#pa" count="3" stride="3">
        <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
      </accessor></technique_common></source>
    <vertices id="v"><input semantic="POSITION" source="#p"/></vertices>
    <triangles count="1"><input semantic="VERTEX" source="#v" offset="0"/><p>0 1 2</p></triangles>
  </mesh></geometry></library_geometries>
  <library_visual_scenes><visual_scene id="s"><node id="n">
    <instance_geometry url="#g"/></node></visual_scene></library_visual_scenes>
  <scene><instance_visual_scene url="#s"/></scene>
</COLLADA>
"""


@pytest.mark.parametrize("ext", [".obj", ".stl", ".ply", ".off"])
def test_formats_round_trip(tmp_path: Path, ext: str) -> None:
    box = trimesh.creation.box(extents=(1.0, 2.0, 0.5))
    path = tmp_path / f"box{ext}"
    box.export(path)
    m = load_mesh(path)
    np.testing.assert_allclose(m.bounds, box.bounds, atol=1e-6)
    assert len(m.faces) == 12


def test_collada_unit_applied_and_overridden(tmp_path: Path) -> None:
    p = tmp_path / "inches.dae"
    p.write_text(DAE.format(unit="0.0254"))
    assert collada_unit(p) == pytest.approx(0.0254)
    m = load_mesh(p)
    np.testing.assert_allclose(m.extents, [2.54, 1.27, 0.254], rtol=1e-6)
    np.testing.assert_allclose(load_mesh(p, scale=1.0).extents, [100, 50, 10], rtol=1e-6)


def test_willow_garage_in_metres(willow_collision_mesh: Path) -> None:
    m = load_mesh(willow_collision_mesh)
    np.testing.assert_allclose(m.extents, [58.6, 45.7, 2.84], atol=0.05)


def test_up_y_turns_y_into_z(tmp_path: Path) -> None:
    box = trimesh.creation.box(extents=(1.0, 3.0, 0.5))
    box.export(tmp_path / "b.obj")
    m = load_mesh(tmp_path / "b.obj", up="y")
    np.testing.assert_allclose(m.extents, [1.0, 0.5, 3.0], atol=1e-9)


def test_bbox_crops_exactly(tmp_path: Path) -> None:
    box = trimesh.creation.box(extents=(2.0, 2.0, 2.0))
    box.export(tmp_path / "b.stl")
    m = load_mesh(tmp_path / "b.stl", bbox=(-0.5, -2, -2, 0.25, 2, 0.5))
    np.testing.assert_allclose(m.bounds, [[-0.5, -1, -1], [0.25, 1, 0.5]], atol=1e-9)


def test_missing_file(tmp_path: Path) -> None:
    with pytest.raises(FileMissing, match="mesh file not found"):
        load_mesh(tmp_path / "nothing.obj")


def test_unsupported_extension(tmp_path: Path) -> None:
    p = tmp_path / "world.fbx"
    p.write_text("x")
    with pytest.raises(UnsupportedFormat, match=r"\.dae.*\.obj"):
        load_mesh(p)


def test_empty_mesh(tmp_path: Path) -> None:
    p = tmp_path / "empty.obj"
    p.write_text("# nothing here\nv 0 0 0\nv 1 0 0\n")
    with pytest.raises(MeshError, match="no triangles"):
        load_mesh(p)


def test_nan_vertices(tmp_path: Path) -> None:
    p = tmp_path / "nan.obj"
    p.write_text("v 0 0 0\nv 1 0 0\nv nan 1 0\nf 1 2 3\n")
    with pytest.raises(MeshError, match="NaN"):
        load_mesh(p)


def test_corrupt_collada(tmp_path: Path) -> None:
    p = tmp_path / "bad.dae"
    p.write_text("<COLLADA><asset><unit meter='0.1'/>")
    with pytest.raises(MeshError):
        load_mesh(p)


def test_bbox_min_greater_than_max(tmp_path: Path) -> None:
    trimesh.creation.box().export(tmp_path / "b.obj")
    with pytest.raises(InvalidArgument, match="min exceeds max on x"):
        load_mesh(tmp_path / "b.obj", bbox=(1, 0, 0, 0, 1, 1))


def test_bbox_outside_the_mesh(tmp_path: Path) -> None:
    trimesh.creation.box().export(tmp_path / "b.obj")
    with pytest.raises(MeshError, match="inside bbox"):
        load_mesh(tmp_path / "b.obj", bbox=(5, 5, 5, 6, 6, 6))
