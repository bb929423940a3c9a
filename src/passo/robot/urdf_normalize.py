"""The URDF as every stage reads it: what ROS tools, MuJoCo and Isaac accept, made explicit.

urdfdom (under pinocchio) and MuJoCo's URDF parser each reject things the others accept, and
urdfdom's rejections are silent where it matters: a ``<visual>`` whose ``<material>`` has no
name makes it drop *every* link's geometry (hundreds of console lines, then empty geometry
models). :func:`normalize_urdf` rewrites the parsed tree once, in place, so that pinocchio,
coal and MuJoCo all read the same robot:

- a ``<visual>``'s unnamed ``<material>`` gets a name (``passo_material_N``), or is dropped
  when it says nothing (no colour, no texture); an unnamed robot-level material (nothing can
  refer to it) and a second robot-level material of the same name are dropped;
- a ``<color>`` without four numbers in ``rgba`` and a ``<texture>`` without ``filename`` are
  dropped (the material keeps its name; MuJoCo refuses both, urdfdom ignores them);
- a ``<visual>`` or ``<collision>`` whose ``<geometry>`` holds no shape is dropped with a
  warning naming its link (urdfdom drops it and, with it, sometimes its link's other geometry);
- every mesh ``filename`` becomes an absolute path to the file on disk (``package://``,
  ``file://``, relative to the URDF's folder, a file name whose upper/lower case differs
  from the file's: one warning lists those).

What was made acceptable is listed in :attr:`Normalized.fixes`; what was dropped or guessed in
:attr:`Normalized.warnings`.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

from passo.errors import URDFError
from passo.robot.packages import resolve_uri

MESH_FORMATS = (".stl", ".dae", ".obj")
SHAPES = ("box", "cylinder", "sphere", "mesh", "capsule")
MATERIAL_PREFIX = "passo_material_"


@dataclass
class Normalized:
    """What :func:`normalize_urdf` did: the mesh files used, fixes and warnings (one line each)."""

    meshes: list[Path] = field(default_factory=list)
    fixes: list[str] = field(default_factory=list)
    warnings: list[str] = field(default_factory=list)


def _rgba_ok(text: str | None) -> bool:
    try:
        vals = [float(t) for t in (text or "").split()]
    except ValueError:
        return False
    return len(vals) == 4 and all(math.isfinite(v) for v in vals)


def _clean_material(mat: ET.Element) -> bool:
    """Drop a material's unusable ``<color>``/``<texture>``; whether anything is left inside."""
    for color in mat.findall("color"):
        if not _rgba_ok(color.get("rgba")):
            mat.remove(color)
    for tex in mat.findall("texture"):
        if not (tex.get("filename") or "").strip():
            mat.remove(tex)
    return len(mat) > 0


def _shorten(names: Sequence[str], n: int = 6) -> str:
    shown = ", ".join(names[:n])
    return shown + (f", … ({len(names)} in all)" if len(names) > n else "")


def _materials(root: ET.Element, out: Normalized) -> None:
    seen: set[str] = set()
    dropped_unnamed, dropped_dup = 0, []
    for mat in root.findall("material"):
        name = (mat.get("name") or "").strip()
        _clean_material(mat)
        if not name:
            root.remove(mat)
            dropped_unnamed += 1
        elif name in seen:
            root.remove(mat)
            dropped_dup.append(name)
        else:
            seen.add(name)
    if dropped_unnamed:
        out.fixes.append(f"{dropped_unnamed} robot-level <material> without a name dropped "
                         "(no visual can refer to it)")
    if dropped_dup:
        out.fixes.append("robot-level <material> defined twice, the first kept: " + _shorten(dropped_dup))
    named, emptied = [], []
    k = 0
    for link in root.findall("link"):
        for vis in link.findall("visual"):
            for mat in vis.findall("material"):
                has_content = _clean_material(mat)
                if (mat.get("name") or "").strip():
                    continue
                if not has_content:
                    vis.remove(mat)
                    emptied.append(str(link.get("name")))
                    continue
                while f"{MATERIAL_PREFIX}{k}" in seen:
                    k += 1
                mat.set("name", f"{MATERIAL_PREFIX}{k}")
                seen.add(f"{MATERIAL_PREFIX}{k}")
                named.append(str(link.get("name")))
    if named:
        out.fixes.append(f"{len(named)} visual <material> without a name named {MATERIAL_PREFIX}N "
                         f"(links {_shorten(sorted(set(named)))})")
    if emptied:
        out.fixes.append(f"{len(emptied)} empty visual <material> without a name dropped "
                         f"(links {_shorten(sorted(set(emptied)))})")


def _empty_geometry(root: ET.Element, out: Normalized) -> None:
    dropped: list[str] = []
    for link in root.findall("link"):
        for kind in ("visual", "collision"):
            for el in link.findall(kind):
                geom = el.find("geometry")
                if geom is None or not any(child.tag in SHAPES for child in geom):
                    link.remove(el)
                    dropped.append(f"{link.get('name')} ({kind})")
    if dropped:
        out.warnings.append(f"{len(dropped)} <visual>/<collision> without a shape in <geometry> "
                            f"dropped: {_shorten(dropped)}; give each a <box>, <cylinder>, "
                            "<sphere> or <mesh>")


def _meshes(root: ET.Element, urdf_dir: Path, roots: Sequence[Path], out: Normalized) -> None:
    case_fixed: list[tuple[str, Path]] = []
    for link in root.findall("link"):
        lname = link.get("name")
        for kind in ("visual", "collision"):
            for mesh in link.findall(f"{kind}/geometry/mesh"):
                uri = mesh.get("filename")
                if not uri or not uri.strip():
                    raise URDFError(f"link {lname!r} {kind} <mesh> has no filename; give the mesh "
                                    "file's path or package:// URI")
                p = resolve_uri(uri, urdf_dir, roots, what=f"mesh of link {lname!r} ({kind})",
                                case_fixed=case_fixed)
                if p.suffix.lower() not in MESH_FORMATS:
                    raise URDFError(f"link {lname!r}: mesh {p} has format {p.suffix!r}; "
                                    "use one of " + ", ".join(MESH_FORMATS))
                mesh.set("filename", str(p))
                out.meshes.append(p)
    if case_fixed:
        pairs = sorted({f"{uri} → {p.name}" for uri, p in case_fixed})
        out.warnings.append(f"{len(pairs)} mesh file name(s) in the URDF differ from the files on "
                            f"disk in upper/lower case; the files on disk are used: {_shorten(pairs, 4)}")


def normalize_urdf(root: ET.Element, urdf_dir: Path, roots: Sequence[Path]) -> Normalized:
    """Rewrite a parsed ``<robot>`` in place as every stage can read it (see the module doc).

    Args:
        root: the ``<robot>`` element.
        urdf_dir: the folder of the URDF (relative mesh paths start there).
        roots: the package search roots (:func:`passo.robot.packages.package_search_roots`).

    Raises:
        PackageNotFound, FileMissing: a mesh cannot be found (the link and the paths tried).
        URDFError: a mesh without a filename, or in a format nothing reads.
    """
    out = Normalized()
    _materials(root, out)
    _empty_geometry(root, out)
    _meshes(root, urdf_dir, roots, out)
    return out

