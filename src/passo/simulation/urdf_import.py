"""A URDF into a MuJoCo ``MjSpec``, with its meshes found and in formats MuJoCo reads.

MuJoCo parses URDF itself, but it strips mesh paths to their file names by default, knows
nothing of ``package://`` URIs, refuses unnamed materials and reads only STL, OBJ and MSH
meshes. So it reads the URDF as passo's robot loader normalized it
(:mod:`passo.robot.urdf_normalize`: ``URDFDescription.urdf_xml``, or the same normalization
of a file given by path): every mesh ``filename`` an absolute path to the file on disk
(``package://NAME/…`` through the package search paths, ``file://`` and relative paths from the
URDF's folder, upper/lower case as on disk), every material named; meshes in other formats
(COLLADA ``.dae``, ``.ply``…) are converted to OBJ in memory with trimesh and handed to MuJoCo
as assets.
A ``<mujoco><compiler …/></mujoco>`` element keeps visual geoms (``discardvisual="false"``),
keeps every link a body (``fusestatic="false"``, so foot links stay addressable) and keeps the
resolved paths (``strippath="false"``).
"""

from __future__ import annotations

import copy
import os
import xml.etree.ElementTree as ET
from collections.abc import Iterable
from pathlib import Path

import mujoco
import trimesh

from passo.errors import FileMissing, SimulationError, URDFError
from passo.native_output import captured_output
from passo.progress import note
from passo.robot.mesh_axes import up_axis_correction
from passo.robot.packages import package_search_roots
from passo.robot.urdf_normalize import normalize_urdf

MUJOCO_MESH_SUFFIXES = (".stl", ".obj", ".msh")


def _mesh_as_obj(path: Path, turn_collada: bool = False) -> bytes:
    """A mesh file in any format trimesh reads, as OBJ bytes (geometry only).

    With ``turn_collada`` a COLLADA file declared y-up or x-up is turned z-up, as
    :func:`passo.robot.load_robot` turned it for pinocchio and coal (``Robot.collada_up_axis``),
    so that MuJoCo's robot has the same geometry as passo's.
    """
    try:
        loaded = trimesh.load(str(path), force="mesh")
    except Exception as e:  # trimesh raises many kinds on corrupt files
        raise SimulationError(f"mesh {path} cannot be read ({e}); convert it to STL or OBJ") from e
    if not isinstance(loaded, trimesh.Trimesh) or len(loaded.faces) == 0:
        raise SimulationError(f"mesh {path} holds no triangles; fix or replace it")
    turn = up_axis_correction(str(path)) if turn_collada else None
    if turn is not None:
        loaded.apply_transform(turn.homogeneous)
    data = loaded.export(file_type="obj")
    return data.encode() if isinstance(data, str) else bytes(data)


def prepare_urdf(urdf_path: str | os.PathLike[str],
                 package_paths: Iterable[str | os.PathLike[str]] = (), *,
                 collada_up_axis: bool = False, text: str | None = None) -> tuple[str, dict[str, bytes]]:
    """The URDF text MuJoCo can parse, and the converted mesh assets it refers to.

    ``text``: the URDF already normalized by passo's loader (``URDFDescription.urdf_xml``);
    without it the file ``urdf_path`` is read and normalized the same way.
    ``collada_up_axis``: turn COLLADA meshes declared y-up / x-up to z up (pass the robot's
    ``Robot.collada_up_axis``: passo's own model of the robot did so).

    Raises:
        URDFError: the file is not XML or has no ``<robot>`` root.
        PackageNotFound, FileMissing: a mesh cannot be found (``passo.robot.packages``).
    """
    urdf = Path(urdf_path)
    if text is None and not urdf.exists():
        raise FileMissing(urdf, "URDF")
    try:
        root = ET.fromstring(text) if text is not None else ET.parse(urdf).getroot()
    except ET.ParseError as e:
        raise URDFError(f"{urdf} is not valid XML ({e}); fix the file") from e
    if root.tag != "robot":
        raise URDFError(f"{urdf}: root element is <{root.tag}>, a URDF needs <robot>")
    search = package_search_roots(urdf.parent, list(package_paths))
    normalize_urdf(root, urdf.parent, search)  # a no-op on passo's normalized text
    assets: dict[str, bytes] = {}
    converted: dict[Path, str] = {}
    if root.find("link/collision") is None:
        # no link has collision geometry (e.g. Alexander's lower-body URDF): MuJoCo would let
        # the robot fall through the floor, so its visual geometry collides instead
        for link in root.findall("link"):
            for vis in link.findall("visual"):
                col = ET.SubElement(link, "collision")
                for child in vis:
                    if child.tag in ("origin", "geometry"):
                        col.append(copy.deepcopy(child))
    for mesh in root.iter("mesh"):
        path = Path(str(mesh.get("filename")))  # absolute and on disk (normalize_urdf)
        if path.suffix.lower() in MUJOCO_MESH_SUFFIXES:
            continue
        if path not in converted:
            name = f"passo_mesh_{len(converted)}_{path.stem}.obj"
            assets[name] = _mesh_as_obj(path, collada_up_axis)
            converted[path] = name
        mesh.set("filename", converted[path])
    for old in root.findall("mujoco"):
        root.remove(old)
    extension = ET.Element("mujoco")
    ET.SubElement(extension, "compiler", {
        "discardvisual": "false", "fusestatic": "false", "strippath": "false",
        "balanceinertia": "true", "angle": "radian", "boundinertia": "1e-9",
    })
    root.insert(0, extension)
    return ET.tostring(root, encoding="unicode"), assets


def urdf_to_spec(urdf_path: str | os.PathLike[str],
                 package_paths: Iterable[str | os.PathLike[str]] = (), *,
                 collada_up_axis: bool = False, text: str | None = None) -> mujoco.MjSpec:
    """Parse a URDF into an editable ``mujoco.MjSpec`` (no free joint yet); ``collada_up_axis``
    and ``text`` as for :func:`prepare_urdf`. What trimesh and MuJoCo print meanwhile is
    summarised in one ``passo: note:`` line.

    Raises:
        SimulationError: MuJoCo rejects the URDF (its message is kept).
    """
    with captured_output() as noise:
        text, assets = prepare_urdf(urdf_path, package_paths, collada_up_axis=collada_up_axis, text=text)
        try:
            spec = mujoco.MjSpec.from_string(text, assets=assets)
        except Exception as e:  # mujoco raises ValueError with the parser's message
            err: Exception | None = e
        else:
            err = None
    if err is not None:
        raise SimulationError(
            f"MuJoCo cannot read the robot {urdf_path}: {' '.join(str(err).split())}; fix the URDF"
        ) from err
    line = noise.summary("the MuJoCo import (trimesh, MuJoCo)")
    if line is not None:
        note(line)
    return spec
