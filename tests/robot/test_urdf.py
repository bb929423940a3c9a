"""Reading URDF and xacro files: every joint type, and every bad input with a clear error."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from tests.robot.urdf_snippets import INERTIAL, biped, joint, link, robot, write

from passo.errors import FileMissing, NotAHumanoid, PackageNotFound, UnknownName, URDFError
from passo.robot import load_robot


def test_every_joint_type_loads(tmp_path: Path) -> None:
    text = robot(
        "all_types",
        link("base"),
        link("a"), joint("rev", "base", "a", "revolute", lower=-0.5, upper=0.5),
        link("b"), joint("cont", "a", "b", "continuous", axis="0 0 1"),
        link("c"), joint("pri", "b", "c", "prismatic", axis="1 0 0", lower=0.0, upper=0.2),
        link("d"), joint("fix", "c", "d", "fixed"),
        link("e"), joint("flo", "d", "e", "floating"),
        link("f"), joint("pla", "e", "f", "planar", axis="0 0 1"),
    )
    r = load_robot(write(tmp_path, text), humanoid=False)
    assert r.joint_names == ["rev", "cont", "pri"]  # one-DoF joints, one q entry each
    assert r.joint_types == {"rev": "revolute", "cont": "continuous", "pri": "prismatic", "fix": "fixed",
                             "flo": "floating", "pla": "planar"}
    assert r.model.nq == 7 + 3 + 7 + 4  # free-flyer root, three 1-DoF, floating, planar
    assert r.lower.tolist() == pytest.approx([-0.5, -math.pi, 0.0])
    assert r.upper.tolist() == pytest.approx([0.5, math.pi, 0.2])
    assert r.model.existFrame("d")  # the fixed joint's child link is a frame


def test_xacro_with_arguments(tmp_path: Path) -> None:
    body = biped().split("?>", 1)[1]
    text = body.replace('<robot name="toy_biped">',
                        '<robot name="toy_biped" xmlns:xacro="http://www.ros.org/wiki/xacro">'
                        '<xacro:arg name="sole_len" default="0.1"/>'
                        '<xacro:property name="L" value="$(arg sole_len)"/>', 1)
    text = text.replace('<box size="0.1 0.06 0.01"/>', '<box size="${L} 0.06 0.01"/>')
    p = write(tmp_path, text, "toy.urdf.xacro")
    r = load_robot(p, xacro_args={"sole_len": "0.12"})
    assert r.humanoid.legs["left"].sole_size == pytest.approx((0.12, 0.06))
    assert r.urdf_path.suffix == ".urdf" and r.urdf_path.is_file()


def test_xacro_find_and_include(tmp_path: Path) -> None:
    """``$(find pkg)`` resolves through passo's package search (no ROS needed)."""
    pkg = tmp_path / "pkgs" / "toy_description"
    (pkg / "urdf").mkdir(parents=True)
    body = biped().split("?>", 1)[1].replace('<robot name="toy_biped">', "").replace("</robot>", "")
    (pkg / "urdf" / "legs.xacro").write_text(
        '<robot xmlns:xacro="http://www.ros.org/wiki/xacro">' + body + "</robot>")
    main = tmp_path / "main.urdf.xacro"
    main.write_text('<robot name="toy" xmlns:xacro="http://www.ros.org/wiki/xacro">'
                    '<xacro:include filename="$(find toy_description)/urdf/legs.xacro"/></robot>')
    r = load_robot(main, package_paths=[tmp_path / "pkgs"])
    assert r.humanoid.legs["left"].foot_frame == "l_foot"
    with pytest.raises(PackageNotFound, match="toy_description"):
        load_robot(main)


def test_xacro_missing_argument(tmp_path: Path) -> None:
    text = ('<robot name="x" xmlns:xacro="http://www.ros.org/wiki/xacro">'
            '<link name="a"><visual><geometry><box size="$(arg size) 1 1"/></geometry></visual></link></robot>')
    with pytest.raises(URDFError, match="xacro could not expand.*size"):
        load_robot(write(tmp_path, text, "bad.xacro"))


@pytest.mark.parametrize(
    ("text", "error", "pattern"),
    [
        ("<robot name='x'><link name='a'></robot>", URDFError, "not well-formed XML"),
        ("<robo name='x'/>", URDFError, "top element"),
        (robot("x", link("a"), link("b")), URDFError, "2 root links"),
        (robot("x", link("a"), link("b"), link("c"), joint("j1", "a", "b"), joint("j2", "b", "c"),
               joint("j3", "c", "b")), URDFError, "child of two joints"),
        (robot("x", link("a"), link("b"), link("c"), joint("j1", "b", "c"), joint("j2", "c", "b")),
         URDFError, "child of two joints|loop"),
        (robot("x", link("a"), link("b"), joint("j", "a", "b", lower=1.0, upper=-1.0)), URDFError,
         "lower limit 1.0 is above the upper limit -1.0"),
        (robot("x", link("a"), link("b", mass=0.0), joint("j", "a", "b")), URDFError, "mass 0.0 kg is not positive"),  # with an inertia
        (robot("x", link("a"), link("b", mass=-1.0), joint("j", "a", "b")), URDFError, "not positive"),
        (robot("x", link("a"), link("b"), '<joint name="j" type="revolute"><parent link="a"/><child link="b"/>'
               '<limit lower="0" upper="1" effort="1" velocity="-2"/></joint>'), URDFError, "velocity and effort limits must be ≥ 0"),
        (robot("x", '<link name="a"><inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" '
               'iyz="0" izz="-1"/></inertial></link>'), URDFError, "not positive definite"),
        (robot("x", link("a"), link("b"), joint("j", "a", "zz")), URDFError, "'zz' is not a <link>"),
        (robot("x", link("a"), link("b"), '<joint name="j" type="hinge"><parent link="a"/><child link="b"/></joint>'),
         URDFError, "unknown type 'hinge'"),
        (robot("x", link("a"), link("b"), '<joint name="j" type="revolute"><parent link="a"/><child link="b"/></joint>'),
         URDFError, "needs <limit"),
    ],
)
def test_bad_urdf(tmp_path: Path, text: str, error: type[Exception], pattern: str) -> None:
    with pytest.raises(error, match=pattern):
        load_robot(write(tmp_path, text), humanoid=False)


def test_missing_file_and_unknown_name(tmp_path: Path) -> None:
    with pytest.raises(FileMissing, match="robot file not found"):
        load_robot(tmp_path / "nothing.urdf")
    with pytest.raises(UnknownName, match="robovie-x"):
        load_robot("robovie")


def test_unknown_package(tmp_path: Path) -> None:
    text = robot("x", link("a", mesh="package://no_such_pkg/meshes/a.stl"))
    with pytest.raises(PackageNotFound, match="no_such_pkg.*--package-path"):
        load_robot(write(tmp_path, text), humanoid=False)


def test_missing_mesh_names_file_and_paths(tmp_path: Path) -> None:
    (tmp_path / "pkg" / "meshes").mkdir(parents=True)
    text = robot("x", link("a", mesh="package://pkg/meshes/gone.stl"))
    with pytest.raises(FileMissing) as info:
        load_robot(write(tmp_path, text), package_paths=[tmp_path], humanoid=False)
    msg = str(info.value)
    assert "package://pkg/meshes/gone.stl" in msg and str(tmp_path / "pkg" / "meshes" / "gone.stl") in msg
    with pytest.raises(FileMissing, match="missing.obj"):
        load_robot(write(tmp_path, robot("x", link("a", mesh="meshes/missing.obj"))), humanoid=False)


def test_non_bipeds_say_what_was_looked_for(tmp_path: Path) -> None:
    arm = robot("arm", link("base", (0.2, 0.2, 0.05)),
                link("l1", (0.05, 0.05, 0.3), (0, 0, 0.15)), joint("j1", "base", "l1", axis="0 0 1"),
                link("l2", (0.05, 0.05, 0.3), (0, 0, 0.15)), joint("j2", "l1", "l2", xyz=(0, 0, 0.3)),
                link("l3", (0.05, 0.05, 0.2), (0, 0, 0.1)), joint("j3", "l2", "l3", xyz=(0, 0, 0.3)))
    with pytest.raises(NotAHumanoid, match="looks for two legs"):
        load_robot(write(tmp_path, arm, "arm.urdf"))
    parts = [link("body", (0.4, 0.2, 0.05))]
    for name, x, y in (("fl", 0.15, 0.08), ("fr", 0.15, -0.08), ("hl", -0.15, 0.08), ("hr", -0.15, -0.08)):
        parts += [link(f"{name}_hip", (0.02, 0.02, 0.02)), link(f"{name}_thigh", (0.02, 0.02, 0.1), (0, 0, -0.05)),
                  link(f"{name}_foot", (0.03, 0.03, 0.1), (0, 0, -0.05)),
                  joint(f"{name}_j1", "body", f"{name}_hip", xyz=(x, y, 0), axis="1 0 0"),
                  joint(f"{name}_j2", f"{name}_hip", f"{name}_thigh"),
                  joint(f"{name}_j3", f"{name}_thigh", f"{name}_foot", xyz=(0, 0, -0.1))]
    with pytest.raises(NotAHumanoid, match="found 4 foot-like"):
        load_robot(write(tmp_path, robot("dog", *parts), "dog.urdf"))


def test_real_world_inertials_are_accepted_or_warned(tmp_path: Path) -> None:
    """What real URDFs write: massless frames, point masses, CAD inertias that break the
    triangle inequality (a warning), a zero velocity limit on a passive joint (a warning)."""
    text = robot(
        "x", link("a"),
        '<link name="frame"><inertial><mass value="0"/><inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>'
        "</inertial></link>", joint("j1", "a", "frame", "fixed"),
        '<link name="point"><inertial><mass value="0.01"/><inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" '
        'izz="0"/></inertial></link>', joint("j2", "a", "point", "fixed"),
        '<link name="cad"><inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" '
        'izz="1"/></inertial></link>',
        '<joint name="j3" type="revolute"><parent link="a"/><child link="cad"/><axis xyz="0 0 1"/>'
        '<limit lower="-1" upper="1" effort="0" velocity="0"/></joint>',
    )
    r = load_robot(write(tmp_path, text), humanoid=False)
    warnings = " | ".join(r.description.warnings)
    assert "triangle inequality" in warnings and "'cad'" in warnings
    assert "velocity limit 0" in warnings
    assert r.velocity_limit.tolist() == [0.0]


def test_inertial_is_optional(tmp_path: Path) -> None:
    text = robot("x", '<link name="a"/>', link("b"), joint("j", "a", "b"))
    r = load_robot(write(tmp_path, text), humanoid=False)
    assert r.model.nq == 8
    assert INERTIAL  # the helper's template is what the other links use
    assert np.isfinite(r.model.inertias[1].mass)
