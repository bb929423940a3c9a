"""Reading and checking a URDF (or xacro) file before pinocchio sees it.

pinocchio's URDF parser builds the model; this module runs first so that a user's mistake
gets a message that names the problem (pinocchio's own errors are terse or crash): malformed
XML, unknown joint types, a missing parent or child link, two root links or a loop, a lower
limit above the upper, a non-positive mass or an inertia that is not positive definite or
breaks the triangle inequality, a ``package://`` that cannot be found, a missing mesh.
It rewrites the XML once as every stage reads it (:mod:`passo.robot.urdf_normalize`: named
materials, meshes as absolute paths to the files on disk): ``URDFDescription.urdf_xml``, which
MuJoCo's import reads too; and, for pinocchio, ``URDFDescription.xml``, where ``continuous``
joints also become ``revolute`` joints limited to [-π, π] — so that every one-DoF joint has
exactly one entry in ``q`` (pinocchio would otherwise use (cos θ, sin θ)).
"""

from __future__ import annotations

import math
import os
import xml.etree.ElementTree as ET
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from passo.errors import FileMissing, URDFError
from passo.progress import note
from passo.robot.packages import package_search_roots
from passo.robot.urdf_normalize import MESH_FORMATS, normalize_urdf
from passo.robot.urdf_values import check_joint_origin, check_link_values
from passo.robot.xacro_expand import expand_xacro, expanded_file

JOINT_TYPES = ("revolute", "continuous", "prismatic", "fixed", "floating", "planar")
__all__ = ["JOINT_TYPES", "MESH_FORMATS", "URDFDescription", "URDFJoint", "URDFLink", "read_urdf"]


@dataclass(frozen=True)
class URDFJoint:
    """One ``<joint>`` as written in the file (``type`` is the original, e.g. ``continuous``)."""

    name: str
    type: str
    parent: str
    child: str
    xyz: tuple[float, float, float]
    rpy: tuple[float, float, float]
    axis: tuple[float, float, float]
    lower: float
    upper: float
    velocity: float
    effort: float


@dataclass(frozen=True)
class URDFLink:
    """One ``<link>``: whether it has collision/visual geometry, and its mass [kg] (0 if none)."""

    name: str
    n_collision: int
    n_visual: int
    mass: float


@dataclass
class URDFDescription:
    """A checked URDF: the tree of links and joints and the XML texts the stages read.

    ``urdf_xml`` is the normalized URDF (:mod:`passo.robot.urdf_normalize`), for any URDF
    reader (MuJoCo's import); ``xml`` the same with ``continuous`` joints made revolute, for
    pinocchio. ``links[name].n_collision`` / ``n_visual`` count the geometry in them.
    ``fixes``: what was made acceptable to every reader; ``warnings``: what was dropped,
    guessed or is suspicious.
    """

    name: str
    path: Path
    source: Path
    xml: str
    links: dict[str, URDFLink]
    joints: dict[str, URDFJoint]
    root: str
    package_roots: list[Path]
    meshes: list[Path] = field(default_factory=list)
    warnings: list[str] = field(default_factory=list)
    urdf_xml: str = ""
    fixes: list[str] = field(default_factory=list)

    @property
    def children(self) -> dict[str, list[URDFJoint]]:
        """Link name → the joints whose parent it is, in file order."""
        out: dict[str, list[URDFJoint]] = {n: [] for n in self.links}
        for j in self.joints.values():
            out[j.parent].append(j)
        return out

    @property
    def parent_joint(self) -> dict[str, URDFJoint]:
        """Link name → the joint whose child it is (every link but the root)."""
        return {j.child: j for j in self.joints.values()}

    def path_to_root(self, link: str) -> list[URDFJoint]:
        """The joints from the root down to ``link``, root first."""
        pj = self.parent_joint
        out = []
        while link in pj:
            out.append(pj[link])
            link = pj[link].parent
        return out[::-1]


def _floats(text: str | None, n: int, default: tuple[float, ...], where: str) -> tuple[float, ...]:
    if text is None:
        return default
    try:
        vals = tuple(float(t) for t in text.split())
    except ValueError as e:
        raise URDFError(f"{where}: expected {n} numbers, got {text!r}") from e
    if len(vals) != n or not all(math.isfinite(v) for v in vals):
        raise URDFError(f"{where}: expected {n} finite numbers, got {text!r}")
    return vals


def _attr_float(el: ET.Element, key: str, default: float | None, where: str) -> float:
    text = el.get(key)
    if text is None:
        if default is None:
            raise URDFError(f"{where}: missing attribute {key!r}")
        return default
    try:
        v = float(text)
    except ValueError as e:
        raise URDFError(f"{where}: {key}={text!r} is not a number") from e
    if not math.isfinite(v):
        raise URDFError(f"{where}: {key}={text!r} is not finite")
    return v


def _check_inertial(link: str, el: ET.Element, warnings: list[str]) -> float:
    """The link's mass [kg], after checking it and its inertia.

    Errors: a negative mass; a zero mass with a non-zero inertia; an inertia with a negative
    principal moment. Accepted as real URDFs write them: a massless frame (mass and inertia
    all zero) and a point mass (positive mass, zero inertia). A breach of the triangle
    inequality (``I₁ + I₂ ≥ I₃``, which every rigid body meets) is common in CAD exports, so
    it is kept as a warning in ``URDFDescription.warnings`` rather than refused.
    """
    where = f"link {link!r} <inertial>"
    mass_el = el.find("mass")
    if mass_el is None:
        raise URDFError(f"{where}: missing <mass>; give the link a positive mass")
    mass = _attr_float(mass_el, "value", None, where + " <mass>")
    inn = el.find("inertia")
    if inn is None:
        raise URDFError(f"{where}: missing <inertia>")
    keys = ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")
    ixx, ixy, ixz, iyy, iyz, izz = (_attr_float(inn, k, 0.0, where + " <inertia>") for k in keys)
    inertia = np.array([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]])
    zero_inertia = float(np.abs(inertia).max()) < 1e-15  # below any real body's moments
    if mass < 0.0 or (mass == 0.0 and not zero_inertia):
        raise URDFError(f"{where}: mass {mass} kg is not positive; give every link with an "
                        "<inertial> a positive mass (or drop the <inertial>)")
    eig = np.linalg.eigvalsh(inertia)
    scale = float(np.abs(eig).max())
    if eig[0] < -max(1e-9 * scale, 1e-15):
        raise URDFError(f"{where}: inertia is not positive definite (principal moments "
                        f"{', '.join(f'{e:.3g}' for e in eig)}); every principal moment must be > 0")
    a, b, c = eig
    if not zero_inertia and a + b < c - max(1e-6 * scale, 1e-15):
        warnings.append(f"{where}: principal moments {a:.3g}, {b:.3g}, {c:.3g} break the triangle "
                        "inequality (no rigid body has such an inertia)")
    return mass


def _parse_joint(el: ET.Element, links: Mapping[str, ET.Element], warnings: list[str]) -> URDFJoint:
    name = el.get("name")
    if not name:
        raise URDFError("a <joint> has no name")
    where = f"joint {name!r}"
    jtype = el.get("type", "")
    if jtype not in JOINT_TYPES:
        raise URDFError(f"{where}: unknown type {jtype!r}; use one of " + ", ".join(JOINT_TYPES))
    ends = []
    for tag in ("parent", "child"):
        sub = el.find(tag)
        if sub is None or not sub.get("link"):
            raise URDFError(f"{where}: missing <{tag} link=...>")
        if sub.get("link") not in links:
            raise URDFError(f"{where}: {tag} link {sub.get('link')!r} is not a <link> of the robot")
        ends.append(str(sub.get("link")))
    origin = el.find("origin")
    xyz = _floats(origin.get("xyz") if origin is not None else None, 3, (0.0, 0.0, 0.0), where + " origin xyz")
    rpy = _floats(origin.get("rpy") if origin is not None else None, 3, (0.0, 0.0, 0.0), where + " origin rpy")
    axis_el = el.find("axis")
    axis = _floats(axis_el.get("xyz") if axis_el is not None else None, 3, (1.0, 0.0, 0.0), where + " axis")
    if jtype in ("revolute", "continuous", "prismatic") and np.linalg.norm(axis) < 1e-9:
        raise URDFError(f"{where}: axis is zero; give a unit axis such as xyz='0 0 1'")
    limit = el.find("limit")
    lower, upper, vel, eff = -math.inf, math.inf, math.inf, math.inf
    if jtype in ("revolute", "prismatic") and limit is None:
        raise URDFError(f"{where}: a {jtype} joint needs <limit lower upper effort velocity>")
    if jtype == "continuous":
        lower, upper = -math.pi, math.pi
    if limit is not None:
        vel = _attr_float(limit, "velocity", math.inf, where + " <limit>")
        eff = _attr_float(limit, "effort", math.inf, where + " <limit>")
        if jtype in ("revolute", "prismatic"):
            lower = _attr_float(limit, "lower", 0.0, where + " <limit>")
            upper = _attr_float(limit, "upper", 0.0, where + " <limit>")
            if lower > upper:
                raise URDFError(f"{where}: lower limit {lower} is above the upper limit {upper}; "
                                "swap them")
        if vel < 0 or eff < 0:
            raise URDFError(f"{where}: velocity and effort limits must be ≥ 0 "
                            f"(got velocity={vel}, effort={eff})")
        if vel == 0 and jtype != "fixed":
            warnings.append(f"{where}: velocity limit 0 (the joint cannot move in a timed trajectory)")
    return URDFJoint(name, jtype, ends[0], ends[1], xyz, rpy, axis, lower, upper, vel, eff)  # type: ignore[arg-type]


def _find_root(name: str, links: Mapping[str, ET.Element], joints: Mapping[str, URDFJoint]) -> str:
    parent_of: dict[str, str] = {}
    for j in joints.values():
        if j.child in parent_of:
            raise URDFError(f"link {j.child!r} is the child of two joints ({parent_of[j.child]!r} and "
                            f"{j.name!r}): a URDF is a tree, so the joints form a loop; remove one")
        parent_of[j.child] = j.name
    roots = [n for n in links if n not in parent_of]
    if not roots:
        raise URDFError(f"robot {name!r} has no root link: the joints form a loop; "
                        "a URDF must be a tree")
    if len(roots) > 1:
        raise URDFError(f"robot {name!r} has {len(roots)} root links ({', '.join(roots[:8])}); "
                        "connect them with joints so that exactly one link has no parent")
    # every link must be reachable from the root (otherwise a detached loop exists)
    kids: dict[str, list[str]] = {}
    for j in joints.values():
        kids.setdefault(j.parent, []).append(j.child)
    seen, stack = {roots[0]}, [roots[0]]
    while stack:
        for c in kids.get(stack.pop(), []):
            if c not in seen:
                seen.add(c)
                stack.append(c)
    if len(seen) != len(links):
        loop = sorted(set(links) - seen)
        raise URDFError("links " + ", ".join(loop[:8]) + " form a loop detached from the root "
                        f"{roots[0]!r}; a URDF must be a tree")
    return roots[0]


def read_urdf(
    source: str | os.PathLike[str],
    *,
    package_paths: Sequence[str | os.PathLike[str]] = (),
    xacro_args: Mapping[str, str] | None = None,
) -> URDFDescription:
    """Read, check and prepare a URDF or xacro file.

    Args:
        source: a ``.urdf`` or ``.xacro`` (``.urdf.xacro``) file.
        package_paths: folders for ``package://`` lookup, searched before ``ROS_PACKAGE_PATH``
            and the folders above the file.
        xacro_args: values of ``xacro:arg`` arguments.

    Returns:
        The checked description; ``.xml`` is what to give pinocchio; ``.path`` the URDF file
        used (the expanded file for a xacro source).

    Raises:
        FileMissing, URDFError, PackageNotFound: with what was wrong and how to fix it.
    """
    src = Path(source).expanduser()
    if not src.is_file():
        raise FileMissing(src, what="robot file")
    src = src.resolve()
    text = src.read_text(errors="replace")
    is_xacro = src.suffix == ".xacro" or "http://www.ros.org/wiki/xacro" in text
    path = src
    roots = package_search_roots(src.parent, package_paths)
    if is_xacro:
        text = expand_xacro(src, xacro_args, roots)
    try:
        root_el = ET.fromstring(text)
    except ET.ParseError as e:
        raise URDFError(f"{src} is not well-formed XML ({e}); fix the file") from e
    if root_el.tag != "robot":
        raise URDFError(f"{src}: the top element is <{root_el.tag}>, a URDF starts with <robot name=...>")
    name = root_el.get("name") or src.stem
    link_els: dict[str, ET.Element] = {}
    for el in root_el.findall("link"):
        lname = el.get("name")
        if not lname:
            raise URDFError(f"{src}: a <link> has no name")
        if lname in link_els:
            raise URDFError(f"{src}: two links are named {lname!r}")
        link_els[lname] = el
    if not link_els:
        raise URDFError(f"{src}: the robot has no <link>")
    joints: dict[str, URDFJoint] = {}
    warnings: list[str] = []
    for el in root_el.findall("joint"):
        j = _parse_joint(el, link_els, warnings)
        if j.name in joints:
            raise URDFError(f"{src}: two joints are named {j.name!r}")
        joints[j.name] = j
    root = _find_root(name, link_els, joints)
    for jel in root_el.findall("joint"):
        check_joint_origin(jel.get("name", "?"), jel)
    links: dict[str, URDFLink] = {}
    for lname, el in link_els.items():
        check_link_values(lname, el)  # finite origins, positive sizes (passo.robot.urdf_values)
        inertial = el.find("inertial")
        mass = _check_inertial(lname, inertial, warnings) if inertial is not None else 0.0
        links[lname] = URDFLink(lname, 0, 0, mass)
    normalized = normalize_urdf(root_el, src.parent, roots)
    for line in normalized.warnings:  # dropped or guessed: said once per load
        note(line)
    for lname, el in link_els.items():
        links[lname] = URDFLink(lname, len(el.findall("collision")), len(el.findall("visual")),
                                links[lname].mass)
    urdf_xml = ET.tostring(root_el, encoding="unicode")
    if is_xacro:  # the expansion kept as a file, normalized: its meshes found from anywhere
        path = expanded_file(src, urdf_xml)
    for el in root_el.findall("joint"):
        if el.get("type") == "continuous":  # one q entry per one-DoF joint (see module docstring)
            el.set("type", "revolute")
            lim = el.find("limit")
            if lim is None:
                lim = ET.SubElement(el, "limit", effort="1e6", velocity="1e6")
            lim.set("lower", repr(-math.pi))
            lim.set("upper", repr(math.pi))
    xml = ET.tostring(root_el, encoding="unicode")
    return URDFDescription(name, path, src, xml, links, joints, root, roots, normalized.meshes,
                           warnings + normalized.warnings, urdf_xml, normalized.fixes)
