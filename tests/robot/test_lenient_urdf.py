"""Lenient, honest URDF loading: what ROS tools, MuJoCo and Isaac accept, passo accepts, and
it says what it dropped (``passo.robot.urdf_normalize``, ``passo.robot.loaded_check``).

The variants (``lenient_variants.py``) are Robovie-X's URDF with its collision boxes as box
meshes and the quirks of real files: each must load every ``<collision>``, stand where the
clean file stands and collide where it collides.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from collections import Counter
from pathlib import Path

import pytest
import trimesh
from tests.robot.lenient_variants import VARIANTS, clean_text, n_collision, write_variant

from passo.collision.pose import check_pose
from passo.errors import FileMissing, NotAHumanoid, URDFError
from passo.native_output import captured_output
from passo.robot import Robot, load_robot
from passo.robot.loaded_check import build_models, compare_with_urdf
from passo.robot.urdf import read_urdf
from passo.world import load_world

FREE_POSE = (0.0, 0.0, 0.0)
HIT_POSE = (0.0, 0.0, 0.4)  # turned into the post below: its legs and arm touch it


@pytest.fixture(scope="module")
def post_world(tmp_path_factory: pytest.TempPathFactory):
    """A floor with a thin post beside Robovie-X's left leg, for a standing check that collides."""
    folder = tmp_path_factory.mktemp("post")
    floor = trimesh.creation.box(extents=[2.0, 2.0, 0.02])
    floor.apply_translation([0.0, 0.0, -0.01])
    post = trimesh.creation.box(extents=[0.02, 0.02, 0.3])
    post.apply_translation([0.02, 0.06, 0.15])
    path = folder / "post.stl"
    trimesh.util.concatenate([floor, post]).export(path)
    return load_world(path, resolution=0.01)


def _per_link(robot: Robot) -> Counter[str]:
    return Counter(robot.geometry_link(robot.collision_model))


@pytest.mark.parametrize("variant", VARIANTS)
def test_variant_loads_every_collision_and_checks_like_the_clean_file(
        tmp_path: Path, variant: str, robovie: Robot, post_world, capfd: pytest.CaptureFixture[str]) -> None:
    urdf = write_variant(tmp_path, variant)
    capfd.readouterr()
    robot = load_robot(urdf)
    err = capfd.readouterr().err
    assert "urdfdom" not in err and "link.cpp" not in err  # no console noise from the C++ side
    text = urdf.read_text()
    assert robot.collision_model.ngeoms == n_collision(text) == robovie.collision_model.ngeoms
    assert _per_link(robot) == _per_link(robovie)
    assert robot.visual_model.ngeoms == robovie.visual_model.ngeoms
    assert not any("dropped" in w for w in robot.description.warnings)
    assert robot.q_standing == pytest.approx(robovie.q_standing, abs=1e-9)
    acm = robovie.self_collision_matrix()
    for pose in (FREE_POSE, HIT_POSE):
        want = check_pose(robovie, post_world, pose, acm=acm)
        got = check_pose(robot, post_world, pose, acm=acm)
        assert got.free == want.free and sorted(got.links) == sorted(want.links)
    assert not check_pose(robovie, post_world, HIT_POSE, acm=acm).free  # the check can fail
    case_notes = [w for w in robot.description.warnings if "upper/lower case" in w]
    assert len(case_notes) == (1 if variant in ("case", "all") else 0)  # warned once, not per mesh
    if variant in ("case", "all"):
        assert f"{n_collision(text)} mesh file name(s)" in case_notes[0]
    if variant in ("unnamed_materials", "all"):
        assert any("without a name named" in f for f in robot.description.fixes)


def test_meshes_are_absolute_files_in_the_normalized_urdf(tmp_path: Path) -> None:
    urdf = write_variant(tmp_path, "all")
    desc = read_urdf(urdf)
    root = ET.fromstring(desc.urdf_xml)
    files = [Path(str(m.get("filename"))) for m in root.iter("mesh")]
    assert files and all(f.is_absolute() and f.is_file() and f.suffix == ".STL" for f in files)
    assert all(m.get("name") for m in root.iter("material"))
    assert 'type="continuous"' not in desc.xml  # pinocchio's copy: one q per joint


def test_urdfdom_noise_is_one_line(capfd: pytest.CaptureFixture[str]) -> None:
    """Unnamed materials as urdfdom sees them: hundreds of console lines, empty geometry."""
    import pinocchio as pin

    root = ET.fromstring(clean_text())
    for mat in root.findall("link/visual/material"):
        del mat.attrib["name"]
    raw = ET.tostring(root, encoding="unicode")
    capfd.readouterr()
    with captured_output() as noise:
        model = pin.buildModelFromXML(raw, pin.JointModelFreeFlyer())
        geom = pin.buildGeomFromUrdfString(model, raw, pin.GeometryType.COLLISION, None, [])
    out = capfd.readouterr()
    assert out.err == "" and out.out == ""
    assert geom.ngeoms == 0 and len(noise.lines) > 100
    line = noise.summary("urdfdom")
    assert line is not None and "\n" not in line
    assert "Visual material must contain a name attribute" in line and f"{len(noise.lines)} console" in line


def test_what_pinocchio_drops_is_named(tmp_path: Path) -> None:
    """passo compares pinocchio's geometry with the URDF's, link by link: a visual urdfdom cannot
    parse takes its link's collision with it; none at all is an error naming urdfdom's reason."""
    urdf = write_variant(tmp_path, "unnamed_materials")
    desc = read_urdf(urdf)
    root = ET.fromstring(desc.xml)
    link, vis = root.findall("link")[0].get("name"), root.find("link/visual/geometry")
    assert vis is not None
    for child in list(vis):
        vis.remove(child)  # urdfdom: "Geometry tag contains no child element."
    desc.xml = ET.tostring(root, encoding="unicode")
    warnings = compare_with_urdf(desc, *build_models(desc))
    dropped = [w for w in warnings if w.startswith("pinocchio dropped collision")]
    assert len(dropped) == 1 and f"{link} (0 of 1)" in dropped[0] and "Geometry tag" in dropped[0]
    assert sum("console line" in w for w in warnings) == 1
    desc = read_urdf(urdf)
    raw = ET.fromstring(desc.xml)
    for mat in raw.findall("link/visual/material"):
        del mat.attrib["name"]
    desc.xml = ET.tostring(raw, encoding="unicode")
    with pytest.raises(URDFError, match=r"loaded none of the 19 <collision>.*Visual material must contain a name"):
        compare_with_urdf(desc, *build_models(desc))


def test_empty_geometry_is_dropped_by_passo_with_a_warning(tmp_path: Path) -> None:
    root = ET.fromstring(clean_text())
    link = root.findall("link")[1]
    geom = link.find("visual/geometry")
    assert geom is not None
    for child in list(geom):
        geom.remove(child)
    urdf = tmp_path / "r.urdf"
    urdf.write_text(ET.tostring(root, encoding="unicode"))
    robot = load_robot(urdf)
    assert robot.collision_model.ngeoms == n_collision(clean_text())  # the link's collision kept
    (w,) = [w for w in robot.description.warnings if "without a shape" in w]
    assert f"{link.get('name')} (visual)" in w


def test_urdfdom_refusal_is_one_line_with_its_reason(tmp_path: Path, capfd: pytest.CaptureFixture[str]) -> None:
    text = clean_text().replace("</joint>", '<dynamics damping="abc"/></joint>', 1)
    urdf = tmp_path / "r.urdf"
    urdf.write_text(text)
    capfd.readouterr()
    with pytest.raises(URDFError) as info:
        load_robot(urdf)
    assert capfd.readouterr().err == ""
    msg = str(info.value)
    assert "\n" not in msg and "damping value (abc) is not a valid float" in msg


def test_missing_mesh_names_the_link_and_the_path_searched(tmp_path: Path) -> None:
    urdf = write_variant(tmp_path, "relative")
    gone = urdf.parent / "meshes" / "l_foot_0.stl"
    gone.unlink()
    with pytest.raises(FileMissing) as info:
        load_robot(urdf)
    msg = str(info.value)
    assert "\n" not in msg and "link 'l_foot'" in msg and str(gone) in msg


def test_foot_without_any_geometry_is_a_clear_error(tmp_path: Path) -> None:
    root = ET.fromstring(clean_text())
    (foot,) = [link for link in root.findall("link") if link.get("name") == "l_foot"]
    for el in foot.findall("collision") + foot.findall("visual"):
        foot.remove(el)
    urdf = tmp_path / "r.urdf"
    urdf.write_text(ET.tostring(root, encoding="unicode"))
    with pytest.raises(NotAHumanoid) as info:
        load_robot(urdf)
    msg = str(info.value)
    assert "\n" not in msg and "'l_foot'" in msg and "no <collision> and no <visual>" in msg
