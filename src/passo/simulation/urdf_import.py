"""A URDF into a MuJoCo ``MjSpec``, with its meshes found and in formats MuJoCo reads.

MuJoCo parses URDF itself, but it strips mesh paths to their file names by default, knows
nothing of ``package://`` URIs and reads only STL, OBJ and MSH meshes. So before parsing, every
mesh ``filename`` is resolved to an absolute path (``package://NAME/…`` through the package
search paths, ``file://`` and relative paths beside the URDF); meshes in other formats (COLLADA
``.dae``, ``.ply``…) are converted to OBJ in memory with trimesh and handed to MuJoCo as assets.
A ``<mujoco><compiler …/></mujoco>`` element keeps visual geoms (``discardvisual="false"``),
keeps every link a body (``fusestatic="false"``, so foot links stay addressable) and keeps the
resolved paths (``strippath="false"``).
"""

from __future__ import annotations

import os
import xml.etree.ElementTree as ET
from collections.abc import Iterable
from pathlib import Path

import mujoco
import trimesh

from passo.errors import FileMissing, SimulationError, URDFError
from passo.robot.packages import package_search_roots, resolve_uri

MUJOCO_MESH_SUFFIXES = (".stl", ".obj", ".msh")


def _mesh_as_obj(path: Path) -> bytes:
    """A mesh file in any format trimesh reads, as OBJ bytes (geometry only)."""
    try:
        loaded = trimesh.load(str(path), force="mesh")
    except Exception as e:  # trimesh raises many kinds on corrupt files
        raise SimulationError(f"mesh {path} cannot be read ({e}); convert it to STL or OBJ") from e
    if not isinstance(loaded, trimesh.Trimesh) or len(loaded.faces) == 0:
        raise SimulationError(f"mesh {path} holds no triangles; fix or replace it")
    data = loaded.export(file_type="obj")
    return data.encode() if isinstance(data, str) else bytes(data)


def prepare_urdf(urdf_path: str | os.PathLike[str],
                 package_paths: Iterable[str | os.PathLike[str]] = ()) -> tuple[str, dict[str, bytes]]:
    """The URDF text MuJoCo can parse, and the converted mesh assets it refers to.

    Raises:
        URDFError: the file is not XML or has no ``<robot>`` root.
        PackageNotFound, FileMissing: a mesh cannot be found (``passo.robot.packages``).
    """
    urdf = Path(urdf_path)
    if not urdf.exists():
        raise FileMissing(urdf, "URDF")
    try:
        root = ET.parse(urdf).getroot()
    except ET.ParseError as e:
        raise URDFError(f"{urdf} is not valid XML ({e}); fix the file") from e
    if root.tag != "robot":
        raise URDFError(f"{urdf}: root element is <{root.tag}>, a URDF needs <robot>")
    search = package_search_roots(urdf.parent, list(package_paths))
    assets: dict[str, bytes] = {}
    converted: dict[Path, str] = {}
    for mesh in root.iter("mesh"):
        uri = mesh.get("filename")
        if not uri:
            raise URDFError(f"{urdf}: a <mesh> has no filename attribute")
        path = resolve_uri(uri, urdf, search)
        if path.suffix.lower() in MUJOCO_MESH_SUFFIXES:
            mesh.set("filename", str(path))
            continue
        if path not in converted:
            name = f"passo_mesh_{len(converted)}_{path.stem}.obj"
            assets[name] = _mesh_as_obj(path)
            converted[path] = name
        mesh.set("filename", converted[path])
    for old in root.findall("mujoco"):
        root.remove(old)
    extension = ET.Element("mujoco")
    ET.SubElement(extension, "compiler", {
        "discardvisual": "false", "fusestatic": "false", "strippath": "false",
        "balanceinertia": "true", "angle": "radian",
    })
    root.insert(0, extension)
    return ET.tostring(root, encoding="unicode"), assets


def urdf_to_spec(urdf_path: str | os.PathLike[str],
                 package_paths: Iterable[str | os.PathLike[str]] = ()) -> mujoco.MjSpec:
    """Parse a URDF into an editable ``mujoco.MjSpec`` (no free joint yet).

    Raises:
        SimulationError: MuJoCo rejects the URDF (its message is kept).
    """
    text, assets = prepare_urdf(urdf_path, package_paths)
    try:
        spec = mujoco.MjSpec.from_string(text, assets=assets)
    except Exception as e:  # mujoco raises ValueError with the parser's message
        raise SimulationError(
            f"MuJoCo cannot read the robot {urdf_path}: {' '.join(str(e).split())}; fix the URDF"
        ) from e
    return spec
