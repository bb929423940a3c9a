"""URDF variants as real robots' makers write them, made from a built-in robot's URDF.

Each variant keeps the robot's geometry (its collision boxes become box meshes of the same
size) and changes only how the file says it: unnamed materials, relative mesh paths, mesh file
names whose upper/lower case differs from the files, ``file://`` and ``package://`` URIs.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path

import trimesh

from passo.robot.builtin import builtin_robot_path

VARIANTS = ("unnamed_materials", "relative", "case", "file_uri", "package", "all")


def clean_text(robot: str = "robovie-x") -> str:
    return builtin_robot_path(robot).read_text()


def n_collision(text: str) -> int:
    return len(ET.fromstring(text).findall("link/collision"))


def _unname_materials(root: ET.Element) -> None:
    """Visual materials as exporters write them: without a name (urdfdom: "Visual material must
    contain a name attribute") and with their colour; naming a material defined nowhere, with no
    colour; without a name and with a ``<color>`` lacking ``rgba`` (MuJoCo refuses it)."""
    colours = {m.get("name"): m.find("color") for m in root.findall("material")}
    for k, mat in enumerate(root.findall("link/visual/material")):
        colour = colours.get(mat.get("name"))
        if k % 3 == 1:
            mat.set("name", f"undefined_{k}")
            continue
        del mat.attrib["name"]
        if k % 3 == 2:
            ET.SubElement(mat, "color")
        elif colour is not None:
            ET.SubElement(mat, "color", rgba=str(colour.get("rgba")))


def _boxes_as_meshes(root: ET.Element, folder: Path, style: str) -> None:
    """Every collision ``<box>`` becomes an STL box mesh of the same size in ``folder``."""
    folder.mkdir(parents=True, exist_ok=True)
    for link in root.findall("link"):
        for k, box in enumerate(link.findall("collision/geometry/box")):
            size = [float(v) for v in str(box.get("size")).split()]
            name = f"{link.get('name')}_{k}"
            on_disk = folder / (f"{name}.STL" if style == "case" else f"{name}.stl")
            trimesh.creation.box(extents=size).export(on_disk)
            if style == "relative":
                uri = f"meshes/{name}.stl"
            elif style == "case":
                uri = f"meshes/{name}.stl"  # the file on disk is NAME.STL
            elif style == "file_uri":
                uri = on_disk.as_uri()
            else:  # package
                uri = f"package://lenient_bot/meshes/{name}.stl"
            geom = link.find("collision/geometry")
            assert geom is not None
            geom.remove(box)
            ET.SubElement(geom, "mesh", filename=uri)


def write_variant(tmp_path: Path, variant: str, robot: str = "robovie-x") -> Path:
    """The URDF of ``variant`` under ``tmp_path/lenient_bot/`` (a ROS-like package folder)."""
    root = ET.fromstring(clean_text(robot))
    pkg = tmp_path / "lenient_bot"
    urdf = pkg / "robot.urdf"
    styles = {"relative": "relative", "case": "case", "file_uri": "file_uri", "package": "package",
              "all": "case"}
    if variant in ("unnamed_materials", "all"):
        _unname_materials(root)
    if variant in styles:
        _boxes_as_meshes(root, pkg / "meshes", styles[variant])
    urdf.parent.mkdir(parents=True, exist_ok=True)
    urdf.write_text(ET.tostring(root, encoding="unicode"))
    return urdf
