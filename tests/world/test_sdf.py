"""Gazebo SDF worlds and model folders: primitives, meshes with units, includes, poses, paths, errors.

Occupied cells are checked against hand computations: a solid axis-aligned box whose faces lie
inside voxels occupies exactly the keys ``floor(lo / r) … floor(hi / r)`` on each axis.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
import trimesh

from passo.cli import main
from passo.errors import FileMissing, SdfError
from passo.world import BUILTIN_WORLDS, load_world
from passo.world.builtin import builtin_world
from passo.world.sdf import read_sdf, write_boxes_sdf
from passo.world.sdf.reader import parse_pose

R = 0.1  # [m] voxel size of the hand-computed tests


def box_keys(lo: tuple[float, float, float], hi: tuple[float, float, float], r: float = R) -> set[tuple[int, ...]]:
    """The voxels of a solid box whose faces lie strictly inside voxels."""
    a = [math.floor(v / r) for v in lo]
    b = [math.floor(v / r) for v in hi]
    return {(i, j, k) for i in range(a[0], b[0] + 1) for j in range(a[1], b[1] + 1) for k in range(a[2], b[2] + 1)}


def keys_of(world) -> set[tuple[int, ...]]:
    return {tuple(int(v) for v in k) for k in world.octree.occupied_voxels()}


def sdf(body: str, version: str = "1.9") -> str:
    return f'<?xml version="1.0"?>\n<sdf version="{version}">\n{body}\n</sdf>\n'


def model_folder(root: Path, name: str, body: str, version: str = "1.9") -> Path:
    d = root / name
    d.mkdir(parents=True, exist_ok=True)
    (d / "model.config").write_text(f'<?xml version="1.0"?><model><name>{name}</name>'
                                    f'<sdf version="{version}">model.sdf</sdf></model>')
    (d / "model.sdf").write_text(sdf(f'<model name="{name}">{body}</model>', version))
    return d


def box_link(name: str, size: str, pose: str = "0 0 0 0 0 0", extra: str = "") -> str:
    return (f'<link name="{name}"><pose>{pose}</pose><collision name="c"><geometry><box><size>{size}</size>'
            f"</box></geometry></collision>{extra}</link>")


# --- primitives and meshes ---------------------------------------------------------------


def test_model_folder_with_primitives_and_a_mesh_in_inches(tmp_path: Path) -> None:
    d = tmp_path / "models" / "kit"
    (d / "meshes").mkdir(parents=True)
    cube = trimesh.creation.box(extents=(10.0, 10.0, 10.0))  # 10 inches = 0.254 m
    dae = trimesh.exchange.dae.export_collada(cube)
    dae = (dae.decode() if isinstance(dae, bytes) else dae).replace(
        "<up_axis>Y_UP</up_axis>", '<unit meter="0.0254" name="inch"/><up_axis>Z_UP</up_axis>')
    (d / "meshes" / "cube.dae").write_text(dae)
    body = (box_link("crate", "0.44 0.24 0.34", "1.05 0.05 0.25 0 0 0")
            + '<link name="round"><pose>3.05 3.05 0.5 0 0 0</pose>'
              '<collision name="s"><geometry><sphere><radius>0.3</radius></sphere></geometry></collision>'
              '<collision name="c"><pose>0 -2 0 0 0 0</pose><geometry><cylinder><radius>0.25</radius>'
              "<length>0.8</length></cylinder></geometry></collision>"
              '<collision name="k"><pose>-2 0 0 0 0 0</pose><geometry><capsule><radius>0.2</radius>'
              "<length>0.4</length></capsule></geometry></collision>"
              '<collision name="e"><pose>-2 -2 0 0 0 0</pose><geometry><ellipsoid><radii>0.4 0.2 0.3</radii>'
              "</ellipsoid></geometry></collision></link>"
            + '<link name="mesh"><pose>5.03 0.03 0.03 0 0 0</pose><collision name="m"><geometry><mesh>'
              "<uri>model://kit/meshes/cube.dae</uri><scale>2 1 1</scale></mesh></geometry></collision></link>")
    model_folder(tmp_path / "models", "kit", "<static>true</static>" + body)
    w = load_world(d, resolution=R)
    keys = keys_of(w)
    crate = box_keys((0.83, -0.07, 0.08), (1.27, 0.17, 0.42))
    assert crate <= keys
    # the mesh: 10 in × 2 (scale) by 10 in by 10 in, centred at (5.03, 0.03, 0.03): a hollow surface
    lo, hi = np.array([5.03 - 0.254, 0.03 - 0.127, 0.03 - 0.127]), np.array([5.03 + 0.254, 0.03 + 0.127, 0.03 + 0.127])
    shell = box_keys(tuple(lo), tuple(hi))
    a, b = np.floor(lo / R).astype(int), np.floor(hi / R).astype(int)
    surface = {k for k in shell if any(k[i] in (a[i], b[i]) for i in range(3))}
    near = {k for k in keys if 4.5 < (k[0] + 0.5) * R < 5.5 and abs((k[1] + 0.5) * R) < 0.5}
    assert near == surface and len(surface) < len(shell)
    centres = np.array(sorted(keys), dtype=float) * R + R / 2
    half = R * math.sqrt(3) / 2  # half a voxel's diagonal
    # the sphere (r = 0.3 at (3.05, 3.05, 0.5)): every voxel well inside occupied, none wholly outside
    c = np.array([3.05, 3.05, 0.5])
    dd = np.linalg.norm(centres - c, axis=1)
    assert np.all(dd[dd < 1.0] <= 0.3 + half)
    grid = np.stack(np.meshgrid(*[np.arange(-4, 5)] * 3, indexing="ij"), -1).reshape(-1, 3)
    cells = np.floor(c / R).astype(int) + grid
    well_inside = np.linalg.norm(cells * R + R / 2 - c, axis=1) < 0.3 - half
    assert well_inside.sum() > 10 and {tuple(k) for k in cells[well_inside]} <= keys
    # the cylinder (axis z through (3.05, 1.05), |z − 0.5| ≤ 0.4): occupied exactly around it
    cyl = np.array([(k[0], k[1], k[2]) for k in keys if abs((k[0] + 0.5) * R - 3.05) < 0.6
                    and abs((k[1] + 0.5) * R - 1.05) < 0.6], dtype=float) * R + R / 2
    rad = np.hypot(cyl[:, 0] - 3.05, cyl[:, 1] - 1.05)
    assert np.all(rad <= 0.25 + R * math.sqrt(2) / 2) and np.all(np.abs(cyl[:, 2] - 0.5) <= 0.4 + R / 2)
    assert len(cyl) >= math.pi * 0.15 ** 2 / R ** 2 * 8  # at least the cells inside a 0.15 m radius
    assert w.models[0]["name"] == "kit" and w.models[0]["geometries"] == 6


def test_visual_geometry_on_request_and_collision_by_default(tmp_path: Path) -> None:
    body = ('<static>true</static><link name="l"><collision name="c"><pose>0.05 0.05 0.05 0 0 0</pose>'
            "<geometry><box><size>0.04 0.04 0.04</size></box></geometry></collision>"
            '<visual name="v"><pose>2.05 0.05 0.05 0 0 0</pose><geometry><box><size>0.04 0.04 0.04</size>'
            "</box></geometry></visual></link>"
            '<link name="only_visual"><visual name="v"><pose>4.05 0.05 0.05 0 0 0</pose><geometry><box>'
            "<size>0.04 0.04 0.04</size></box></geometry></visual></link>")
    d = model_folder(tmp_path, "two", body)
    assert keys_of(load_world(d, resolution=R)) == {(0, 0, 0), (40, 0, 0)}
    assert keys_of(load_world(d, resolution=R, geometry="visual")) == {(20, 0, 0), (40, 0, 0)}
    only_collision = model_folder(tmp_path, "c", body.split('<link name="only_visual">')[0].replace(
        '<visual name="v"><pose>2.05 0.05 0.05 0 0 0</pose><geometry><box><size>0.04 0.04 0.04</size></box>'
        "</geometry></visual>", ""))
    assert keys_of(load_world(only_collision, resolution=R, geometry="visual")) == {(0, 0, 0)}


def test_a_y_up_collada_mesh_is_turned_z_up(tmp_path: Path) -> None:
    dae = trimesh.exchange.dae.export_collada(trimesh.creation.box(extents=(0.2, 0.4, 0.6)))  # says Y_UP
    (tmp_path / "m.dae").write_bytes(dae if isinstance(dae, bytes) else dae.encode())
    (tmp_path / "m.sdf").write_text(sdf('<model name="m"><static>true</static><link name="l"><collision name="c">'
                                        "<geometry><mesh><uri>m.dae</uri></mesh></geometry></collision></link></model>"))
    np.testing.assert_allclose(np.ptp(load_world(tmp_path / "m.sdf", resolution=0.05).bounds, axis=0),
                               [0.2, 0.6, 0.4], atol=1e-9)  # (x, y, z) → (x, −z, y)


# --- poses, includes, paths --------------------------------------------------------------


def test_pose_forms_agree() -> None:
    import xml.etree.ElementTree as ET

    f = Path("x.sdf")
    rpy, _ = parse_pose(ET.fromstring("<pose>1 2 3 0.1 -0.4 2.5</pose>"), f)
    deg, _ = parse_pose(ET.fromstring(f'<pose degrees="true">1 2 3 {math.degrees(0.1)} {math.degrees(-0.4)} '
                                      f"{math.degrees(2.5)}</pose>"), f)
    from scipy.spatial.transform import Rotation

    q = Rotation.from_euler("xyz", [0.1, -0.4, 2.5]).as_quat()  # extrinsic x, y, z = Rz·Ry·Rx
    quat, rel = parse_pose(ET.fromstring(f'<pose rotation_format="quat_xyzw" relative_to="a">1 2 3 '
                                         f"{q[0]} {q[1]} {q[2]} {q[3]}</pose>"), f)
    np.testing.assert_allclose(deg, rpy, atol=1e-12)
    np.testing.assert_allclose(quat, rpy, atol=1e-12)
    assert rel == "a" and np.allclose(rpy[:3, 3], [1, 2, 3])


def test_a_placement_frame_is_what_the_include_pose_places(tmp_path: Path) -> None:
    model_folder(tmp_path / "models", "crate", '<static>true</static><frame name="corner">'
                 "<pose>-0.1 -0.1 0 0 0 0</pose></frame>" + box_link("c", "0.2 0.2 0.2", "0 0 0.1 0 0 0"))
    (tmp_path / "w.sdf").write_text(sdf('<world name="w"><include><uri>model://crate</uri>'
                                        "<placement_frame>corner</placement_frame>"
                                        "<pose>1.03 1.03 0.03 0 0 0</pose></include></world>"))
    w = load_world(tmp_path / "w.sdf", resolution=R, model_path=tmp_path / "models")
    np.testing.assert_allclose(w.models[0]["pose"][:3], [1.13, 1.13, 0.03], atol=1e-12)
    assert keys_of(w) == box_keys((1.03, 1.03, 0.03), (1.23, 1.23, 0.23))


def test_an_include_pose_replaces_the_models_own(tmp_path: Path) -> None:
    model_folder(tmp_path / "models", "crate", "<static>true</static><pose>1 0 0 0 0 0</pose>"
                 + box_link("c", "0.24 0.24 0.24", "0.05 0.05 0.15 0 0 0"))
    for pose, x in (("", 1.0), ("<pose>3 0 0 0 0 0</pose>", 3.0)):
        (tmp_path / "w.sdf").write_text(sdf(f'<world name="w"><include><uri>model://crate</uri>{pose}</include></world>'))
        w = load_world(tmp_path / "w.sdf", resolution=R, model_path=tmp_path / "models")
        assert w.models[0]["pose"][0] == x
        assert keys_of(w) == box_keys((x - 0.07, -0.07, 0.03), (x + 0.17, 0.17, 0.27))


def test_nested_includes_two_levels_deep_compose_their_poses(tmp_path: Path) -> None:
    models = tmp_path / "models"
    model_folder(models, "post", '<frame name="base"><pose>0 0 0.02 0 0 0</pose></frame>'
                 + box_link("p", "0.14 0.14 0.51", "").replace("<pose></pose>", '<pose relative_to="base">0 0 0.255 0 0 0</pose>'))
    model_folder(models, "shelf", "<static>true</static>"
                 "<include><uri>model://post</uri><name>a</name><pose>0.55 0.05 0 0 0 0</pose></include>"
                 "<include><uri>model://post</uri><name>b</name><pose>-0.45 0.05 0 0 0 0</pose></include>")
    world = tmp_path / "w" / "two.world"
    world.parent.mkdir()
    world.write_text(sdf('<world name="yard"><include><uri>model://shelf</uri>'
                         "<pose>2 1 0 0 0 1.5707963267948966</pose></include></world>"))
    w = load_world(world, resolution=R, model_path=[models])
    # shelf yaw 90°: (0.55, 0.05) → (1.95, 1.55), (-0.45, 0.05) → (1.95, 0.55); posts ±0.07, z 0.02 … 0.53
    expected = box_keys((1.88, 1.48, 0.02), (2.02, 1.62, 0.53)) | box_keys((1.88, 0.48, 0.02), (2.02, 0.62, 0.53))
    assert keys_of(w) == expected
    by_name = {m["name"]: m for m in w.models}
    assert set(by_name) == {"shelf", "shelf::a", "shelf::b"}
    np.testing.assert_allclose(by_name["shelf::a"]["pose"], [1.95, 1.55, 0, 0, 0, math.pi / 2], atol=1e-12)
    assert all(m["static"] for m in w.models)  # a static model's nested models are static too


def test_world_places_the_same_model_twice_and_a_non_static_model_at_its_initial_pose(tmp_path: Path) -> None:
    models = tmp_path / "models"
    model_folder(models, "crate", box_link("c", "0.24 0.24 0.24", "0 0 0.15 0 0 0"))
    world = tmp_path / "w.sdf"
    world.write_text(sdf('<world name="depot">'
                         "<include><uri>model://crate</uri><name>one</name><static>true</static>"
                         "<pose>1.05 1.05 0 0 0 0</pose></include>"
                         "<include><uri>model://crate</uri><name>two</name><pose>3.05 1.05 0.2 0 0 0</pose></include>"
                         '<model name="cart"><pose>0 2 0 0 0 0</pose>' + box_link("body", "0.24 0.24 0.24", "1.05 0.05 0.5 0 0 0")
                         + "</model></world>", "1.6"))
    w = load_world(world, resolution=R, model_path=models)
    expected = (box_keys((0.93, 0.93, 0.03), (1.17, 1.17, 0.27)) | box_keys((2.93, 0.93, 0.23), (3.17, 1.17, 0.47))
                | box_keys((0.93, 1.93, 0.38), (1.17, 2.17, 0.62)))
    assert keys_of(w) == expected
    statics = {m["name"]: m["static"] for m in w.models}
    assert statics == {"one": True, "two": False, "cart": False}


@pytest.mark.parametrize("how", ["GZ_SIM_RESOURCE_PATH", "GAZEBO_MODEL_PATH", "SDF_PATH", "model_path", "cli"])
def test_model_uris_resolve_through_each_path(tmp_path: Path, monkeypatch: pytest.MonkeyPatch, how: str,
                                              capsys: pytest.CaptureFixture[str]) -> None:
    for var in ("GZ_SIM_RESOURCE_PATH", "IGN_GAZEBO_RESOURCE_PATH", "GAZEBO_MODEL_PATH", "SDF_PATH"):
        monkeypatch.delenv(var, raising=False)
    models = tmp_path / "far" / "away"
    model_folder(models, "crate", "<static>true</static>" + box_link("c", "0.24 0.24 0.24", "0.15 0.15 0.15 0 0 0"))
    world = tmp_path / "here" / "w.sdf"
    world.parent.mkdir()
    world.write_text(sdf('<world name="w"><include><uri>model://crate</uri></include></world>'))
    with pytest.raises(SdfError, match="model://crate not found"):
        load_world(world, resolution=R)
    if how == "cli":
        assert main(["map-info", str(world), "--resolution", str(R), "--model-path", str(models), "--json"]) == 0
        info = json.loads(capsys.readouterr().out)
        assert [m["name"] for m in info["models"]] == ["crate"] and info["occupied_leaves"] > 0
        return
    if how == "model_path":
        w = load_world(world, resolution=R, model_path=[models])
    else:
        monkeypatch.setenv(how, f"/nonexistent:{models}")
        w = load_world(world, resolution=R)
    assert keys_of(w) == box_keys((0.03, 0.03, 0.03), (0.27, 0.27, 0.27))


def test_a_plane_becomes_the_floor(tmp_path: Path) -> None:
    body = ('<world name="g"><model name="ground"><static>true</static><pose>0 0 0.3 0 0 0</pose>'
            '<link name="l"><collision name="c"><geometry><plane><normal>0 0 1</normal><size>100 100</size>'
            "</plane></geometry></collision></link></model>"
            '<model name="b"><static>true</static>' + box_link("l", "0.24 0.24 0.24", "1.05 1.05 0.45 0 0 0")
            + "</model></world>")
    (tmp_path / "g.sdf").write_text(sdf(body))
    w = load_world(tmp_path / "g.sdf", resolution=R)
    assert w.floor_z == pytest.approx(0.3) and not w.has_floor
    assert keys_of(w) == box_keys((0.93, 0.93, 0.33), (1.17, 1.17, 0.57))
    fm = w.floor_map(resolution=0.1, z_band=(0.3, 0.7), margin=0.5)  # the ground around the box
    from passo.world import FREE, OCCUPIED

    assert fm.occupied_at([[1.05, 1.05]])[0] and not fm.occupied_at([[0.7, 0.7]])[0]
    assert set(np.unique(fm.occupancy)) == {FREE, OCCUPIED}
    assert np.allclose(fm.height[fm.occupancy == FREE], 0.3)
    tilted = body.replace("<normal>0 0 1</normal>", "<normal>0 1 1</normal>")
    (tmp_path / "t.sdf").write_text(sdf(tilted))
    with pytest.raises(SdfError, match="horizontal plane"):
        load_world(tmp_path / "t.sdf", resolution=R)


@pytest.mark.parametrize("name", sorted(BUILTIN_WORLDS))
def test_builtin_worlds_round_trip_through_sdf(tmp_path: Path, name: str) -> None:
    folder = write_boxes_sdf(builtin_world(name).boxes, tmp_path / name, name=name)
    a, b = load_world(name, resolution=0.05), load_world(folder, resolution=0.05)
    assert keys_of(a) == keys_of(b)
    assert (a.floor_z, a.has_floor) == (b.floor_z, b.has_floor)
    np.testing.assert_allclose(a.bounds, b.bounds)


# --- the real Gazebo model folders ---------------------------------------------------------


@pytest.mark.shared_worlds
def test_willow_garage_model_folder_is_its_collision_mesh_at_its_pose(shared_worlds: Path, willow) -> None:
    w = load_world(shared_worlds / "willowgarage", resolution=0.2)
    assert w.models[0]["name"] == "willowgarage" and w.models[0]["pose"][:3] == [-20.0, -20.0, 0.0]
    np.testing.assert_allclose(w.bounds, willow.bounds + np.array([-20.0, -20.0, 0.0]), atol=1e-9)
    shift = np.array([-100, -100, 0])  # 20 m at 0.2 m
    assert keys_of(w) == {tuple(int(v) for v in k + shift) for k in willow.octree.occupied_voxels()}


@pytest.mark.shared_worlds
def test_nist_stairs_model_folder_matches_its_mesh(shared_worlds: Path, nist_stairs_mesh: Path) -> None:
    a = load_world(shared_worlds / "nist_stairs_120", resolution=0.05)
    b = load_world(nist_stairs_mesh, resolution=0.05)
    assert keys_of(a) == keys_of(b) and (a.floor_z, a.has_floor) == (b.floor_z, b.has_floor)


# --- bad inputs: one line each, saying what and where ----------------------------------------


def _cli_error(capsys: pytest.CaptureFixture[str], *argv: str) -> str:
    assert main(["map-info", *argv]) == 2
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and "Traceback" not in err
    return err


def test_bad_sdf_inputs_are_one_line_errors(tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                                            capsys: pytest.CaptureFixture[str]) -> None:
    for var in ("GZ_SIM_RESOURCE_PATH", "IGN_GAZEBO_RESOURCE_PATH", "GAZEBO_MODEL_PATH", "SDF_PATH"):
        monkeypatch.delenv(var, raising=False)
    monkeypatch.setenv("GAZEBO_MODEL_PATH", str(tmp_path / "gz"))
    missing = tmp_path / "missing.sdf"
    missing.write_text(sdf('<world name="w"><include><uri>model://nowhere</uri></include></world>'))
    err = _cli_error(capsys, str(missing), "--model-path", str(tmp_path))
    assert "model://nowhere not found" in err and f"{tmp_path} (--model-path)" in err
    assert f"{tmp_path / 'gz'} (GAZEBO_MODEL_PATH)" in err

    models = tmp_path / "m"
    model_folder(models, "ping", "<include><uri>model://pong</uri></include>")
    model_folder(models, "pong", "<include><uri>model://ping</uri></include>")
    cyc = tmp_path / "cyc.sdf"
    cyc.write_text(sdf('<world name="w"><include><uri>model://ping</uri></include></world>'))
    err = _cli_error(capsys, str(cyc), "--model-path", str(models))
    assert "cyclic <include>" in err and "ping/model.sdf → " in err and "pong/model.sdf" in err

    hm = tmp_path / "hm.sdf"
    hm.write_text(sdf('<model name="hill"><link name="l"><collision name="c"><geometry><heightmap>'
                      "<uri>h.png</uri></heightmap></geometry></collision></link></model>"))
    err = _cli_error(capsys, str(hm))
    assert "unsupported geometry <heightmap>" in err and "'hill'" in err

    empty = tmp_path / "empty.sdf"
    empty.write_text(sdf('<world name="w"><model name="m"><link name="l"/></model></world>'))
    assert "no geometry at all" in _cli_error(capsys, str(empty))

    bad = tmp_path / "bad.sdf"
    bad.write_text('<?xml version="1.0"?>\n<sdf version="1.9">\n<world name="w">\n  <model>\n</world></sdf>\n')
    err = _cli_error(capsys, str(bad))
    assert "malformed XML at line 5" in err

    for version in ("1.3", "2.0", ""):
        old = tmp_path / "old.sdf"
        old.write_text(sdf('<model name="m"/>', version))
        err = _cli_error(capsys, str(old))
        assert "is not supported" in err and "1.4 to 1.11" in err

    rel = tmp_path / "rel.sdf"
    rel.write_text(sdf('<model name="m">' + box_link("l", "1 1 1", "").replace(
        "<pose></pose>", '<pose relative_to="nope">0 0 0 0 0 0</pose>') + "</model>"))
    err = _cli_error(capsys, str(rel))
    assert "frame 'nope'" in err and "__model__" in err

    twice = tmp_path / "twice.sdf"
    twice.write_text(sdf('<world name="w"><include><uri>model://ping</uri></include>'
                         "<include><uri>model://ping</uri></include></world>"))
    err = _cli_error(capsys, str(twice), "--model-path", str(tmp_path / "none"))
    assert "is not a folder" in err
    model_folder(tmp_path / "solo", "crate", box_link("c", "1 1 1"))
    twice.write_text(sdf('<world name="w"><include><uri>model://crate</uri></include>'
                         "<include><uri>model://crate</uri></include></world>"))
    err = _cli_error(capsys, str(twice), "--model-path", str(tmp_path / "solo"))
    assert "two models named 'crate' in the world" in err

    mesh = tmp_path / "mesh.sdf"
    mesh.write_text(sdf('<model name="m"><link name="l"><collision name="c"><geometry><mesh><uri>gone.stl</uri>'
                        "</mesh></geometry></collision></link></model>"))
    with pytest.raises(FileMissing, match="gone.stl"):
        read_sdf(mesh)


def test_map_info_lists_the_models_and_their_poses(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    models = tmp_path / "models"
    model_folder(models, "crate", box_link("c", "0.24 0.24 0.24", "0 0 0.15 0 0 0"))
    world = tmp_path / "w.sdf"
    world.write_text(sdf('<world name="depot"><include><uri>model://crate</uri><name>one</name>'
                         "<static>true</static><pose>1.05 1.05 0 0 0 0.5</pose></include></world>"))
    assert main(["map-info", str(world), "--model-path", str(models), "--resolution", "0.1"]) == 0
    out = capsys.readouterr().out
    assert "models          1" in out
    line = next(ln for ln in out.splitlines() if ln.strip().startswith("one"))
    assert "1.050" in line and "0.500" in line and "static" in line
    assert main(["map", str(world), "--model-path", str(models), "-o", str(tmp_path / "w.bt"),
                 "--resolution", "0.1"]) == 0
    bt = load_world(tmp_path / "w.bt")
    assert keys_of(bt) == keys_of(load_world(world, resolution=0.1, model_path=models))


# --- where a world is accepted, an SDF world is too ----------------------------------------


def test_a_scenario_world_source_may_be_a_model_folder_with_its_model_path(tmp_path: Path) -> None:
    from passo.pipeline import load_scenario_world
    from passo.scenario import load_scenario

    models = tmp_path / "models"
    model_folder(models, "crate", "<static>true</static>" + box_link("c", "0.24 0.24 0.24", "0.15 0.15 0.15 0 0 0"))
    (tmp_path / "yard.sdf").write_text(sdf('<world name="yard"><include><uri>model://crate</uri></include></world>'))
    (tmp_path / "s.toml").write_text('start = [0, 0, 0]\ngoal = [1, 0, 0]\n[world]\nsource = "yard.sdf"\n'
                                     'model_path = "models"\nresolution = 0.1\ngeometry = "visual"\n'
                                     '[robot]\nsource = "passo-mini"\n')
    sc = load_scenario(tmp_path / "s.toml")
    assert sc.world["model_path"] == [str(models.resolve())]
    w = load_scenario_world(sc)
    assert keys_of(w) == box_keys((0.03, 0.03, 0.03), (0.27, 0.27, 0.27)) and w.models[0]["name"] == "crate"


def test_footsteps_on_the_room_as_sdf_plan_as_on_the_builtin_room(tmp_path: Path) -> None:
    folder = write_boxes_sdf(builtin_world("room").boxes, tmp_path / "models" / "room", name="room")
    plans = []
    for w in ("room", str(folder)):
        out = tmp_path / f"{len(plans)}.json"
        assert main(["footsteps", "--world", w, "--robot", "passo-mini", "--start", "0.6,0.7,0",
                     "--goal", "3.3,0.8,0", "--time-limit", "5", "--first-solution", "--no-png",
                     "-o", str(out)]) == 0
        plans.append(json.loads(out.read_text()))
    assert plans[0]["footsteps"] == plans[1]["footsteps"] and plans[0]["cost"] == plans[1]["cost"]


def test_the_viewer_takes_an_sdf_world(tmp_path: Path) -> None:
    import argparse

    from passo.viewer.launch import viewer_from_args
    from passo.viewer.server import find_free_port

    models = tmp_path / "models"
    model_folder(models, "crate", "<static>true</static>" + box_link("c", "0.24 0.24 0.24", "0.15 0.15 0.15 0 0 0"))
    (tmp_path / "w.sdf").write_text(sdf('<world name="w"><include><uri>model://crate</uri></include></world>'))
    ns = argparse.Namespace(source=None, world=str(tmp_path / "w.sdf"), robot="passo-mini", package_path=[], seed=0,
                            port=find_free_port(), host="127.0.0.1", config=None, start=None, goal=None,
                            model_path=[str(models)], geometry=None)
    v = viewer_from_args(ns)
    assert v.world is not None and [m["name"] for m in v.world.models] == ["crate"]
