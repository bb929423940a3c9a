"""Reading SDFormat 1.4–1.11 into the geometry it places in the world.

What is read: ``<world>`` and ``<model>`` files (a model folder's ``model.sdf``), nested
``<model>``s, ``<include>`` (``<uri>``, ``<name>``, ``<pose>``, ``<static>``; ``model://``
through :mod:`passo.world.sdf.paths`), ``<pose>`` of models, links, frames, joints, collisions
and visuals with ``relative_to`` (SDFormat ≥ 1.7; the ``frame`` attribute of 1.5/1.6 is read
the same way), ``degrees="true"`` and ``rotation_format="quat_xyzw"`` (1.9+), ``<placement_frame>`` (1.8+: the
pose places that frame of the model instead of the model frame), scoped names
(``child::link``), ``<static>``, and each link's ``<collision>`` geometry (or, with
``geometry="visual"``, its ``<visual>`` geometry; a link without the kind asked for gives the other). Links stand at
their initial poses: a non-static model is an obstacle where it starts. Everything else (joints'
motion, physics, plugins, lights, actors, ``<state>``) is left out.

A pose ``x y z roll pitch yaw`` [m, rad] is ``T = Trans(x, y, z) · Rz(yaw) · Ry(pitch) ·
Rx(roll)`` (fixed axes, as SDFormat); an element's pose is relative to its ``relative_to`` frame
or, by default, to its parent (a collision's link, a link's model, a model's parent model or the
world; a joint's child link; a frame's ``attached_to``). An ``<include>``'s ``<pose>`` replaces
the included model's own.
"""

from __future__ import annotations

import os
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from passo.errors import FileMissing, SdfError
from passo.world.sdf.paths import ModelPaths, model_sdf_file, resolve_uri

#: SDFormat versions read: 1.4 to 1.11.
SUPPORTED_VERSIONS = tuple((1, m) for m in range(4, 12))
#: Geometry elements turned into obstacles (a plane becomes the floor; ``empty`` is nothing).
GEOMETRY_KINDS = ("box", "cylinder", "sphere", "capsule", "ellipsoid", "plane", "mesh")


@dataclass(frozen=True)
class SdfGeometry:
    """One collision (or visual) geometry placed in the world.

    Attributes:
        kind: One of :data:`GEOMETRY_KINDS`.
        params: The element's numbers: ``size`` (box, plane), ``radius``, ``length``, ``radii``,
            ``normal``, ``scale``; ``path`` (mesh file).
        T_world_geom: ``(4, 4)`` pose of the geometry frame in the world [m].
        model: Scoped model name (``outer::inner``). link: Link name. element: Collision or visual name.
    """

    kind: str
    params: dict[str, Any]
    T_world_geom: NDArray[np.float64]
    model: str
    link: str
    element: str


@dataclass(frozen=True)
class SdfModel:
    """A model found in the file: its scoped name, world pose, whether static, where it came from."""

    name: str
    T_world_model: NDArray[np.float64]
    static: bool
    file: str
    geometries: int = 0

    def pose(self) -> list[float]:
        """``[x, y, z, roll, pitch, yaw]`` [m, rad] of the model frame in the world."""
        return [v + 0.0 for v in pose_from_matrix(self.T_world_model)]  # no -0.0


@dataclass
class SdfScene:
    """Everything an SDF file places in the world."""

    name: str
    file: Path
    version: str
    models: list[SdfModel] = field(default_factory=list)
    geometries: list[SdfGeometry] = field(default_factory=list)


def rotation_rpy(roll: float, pitch: float, yaw: float) -> NDArray[np.float64]:
    """``Rz(yaw) · Ry(pitch) · Rx(roll)``."""
    cr, sr, cp, sp, cy, sy = np.cos(roll), np.sin(roll), np.cos(pitch), np.sin(pitch), np.cos(yaw), np.sin(yaw)
    return np.array([[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                     [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                     [-sp, cp * sr, cp * cr]])


def pose_from_matrix(T: NDArray[np.float64]) -> list[float]:
    """``[x, y, z, roll, pitch, yaw]`` of a rigid transform (the inverse of :func:`rotation_rpy`)."""
    R = T[:3, :3]
    pitch = float(np.arcsin(np.clip(-R[2, 0], -1.0, 1.0)))
    roll = float(np.arctan2(R[2, 1], R[2, 2]))
    yaw = float(np.arctan2(R[1, 0], R[0, 0]))
    return [float(v) for v in T[:3, 3]] + [roll, pitch, yaw]


def _floats(el: ET.Element | None, n: int, default: str, what: str, file: Path) -> list[float]:
    text = default if el is None or not (el.text or "").strip() else el.text
    try:
        vals = [float(t) for t in str(text).split()]
    except ValueError as e:
        raise SdfError(f"{file}: <{what}> must hold {n} numbers, got {text!r}") from e
    if len(vals) != n or not all(np.isfinite(vals)):
        raise SdfError(f"{file}: <{what}> must hold {n} finite numbers, got {text!r}")
    return vals


def parse_pose(el: ET.Element | None, file: Path) -> tuple[NDArray[np.float64], str | None]:
    """The transform of a ``<pose>`` element and the frame it is relative to (``None``: the default)."""
    T = np.eye(4)
    if el is None:
        return T, None
    rel = el.get("relative_to") or el.get("frame") or None
    text = (el.text or "").split()
    if not text:
        return T, rel
    if el.get("rotation_format", "euler_rpy") == "quat_xyzw":
        x, y, z, qx, qy, qz, qw = _floats(el, 7, "", "pose rotation_format='quat_xyzw'", file)
        q = np.array([qw, qx, qy, qz]) / np.linalg.norm([qw, qx, qy, qz])
        w, a, b, c = q
        T[:3, :3] = [[1 - 2 * (b * b + c * c), 2 * (a * b - c * w), 2 * (a * c + b * w)],
                     [2 * (a * b + c * w), 1 - 2 * (a * a + c * c), 2 * (b * c - a * w)],
                     [2 * (a * c - b * w), 2 * (b * c + a * w), 1 - 2 * (a * a + b * b)]]
    else:
        x, y, z, roll, pitch, yaw = _floats(el, 6, "", "pose", file)
        if el.get("degrees", "false").strip().lower() in ("true", "1"):
            roll, pitch, yaw = np.radians([roll, pitch, yaw])
        T[:3, :3] = rotation_rpy(roll, pitch, yaw)
    T[:3, 3] = (x, y, z)
    return T, rel


def _bool(el: ET.Element | None) -> bool | None:
    if el is None:
        return None
    return (el.text or "").strip().lower() in ("true", "1")


def read_sdf_root(file: Path) -> tuple[ET.Element, str]:
    """The ``<sdf>`` root of a file and its version, checked.

    Raises:
        SdfError: Malformed XML (with its line), no ``<sdf>`` root, an unsupported version.
    """
    try:
        root = ET.parse(file).getroot()
    except ET.ParseError as e:
        line, col = e.position
        raise SdfError(f"{file}: malformed XML at line {line}, column {col + 1}: {e.msg if hasattr(e, 'msg') else e}; "
                       "fix the file") from e
    except OSError as e:
        raise FileMissing(file, "SDF file") from e
    if root.tag != "sdf":
        raise SdfError(f"{file}: the root element is <{root.tag}>, not <sdf version=…>; is it an SDFormat file?")
    version = root.get("version", "").strip()
    parts = version.split(".")
    ok = len(parts) == 2 and all(p.isdigit() for p in parts) and (int(parts[0]), int(parts[1])) in SUPPORTED_VERSIONS
    if not ok:
        raise SdfError(f"{file}: SDFormat version {version or '(none given)'!r} is not supported; passo reads "
                       "1.4 to 1.11 (convert it with `gz sdf -p FILE`)")
    return root, version


@dataclass
class _Child:
    """A nested model: its element, where it came from, its pose in the parent and overrides."""

    name: str
    elem: ET.Element
    file: Path
    pose: tuple[NDArray[np.float64], str | None]
    static: bool | None
    stack: tuple[Path, ...]
    placement: str | None = None  # the frame of the model its pose places (``<placement_frame>``)


class _Scope:
    """The frames of one model (or of the world): resolves a frame name to its pose in the scope."""

    def __init__(self, reader: _Reader, elem: ET.Element, file: Path, stack: tuple[Path, ...], *,
                 world: bool, name: str) -> None:
        self.reader, self.elem, self.file, self.stack, self.name = reader, elem, file, stack, name
        self.root_frame = "world" if world else "__model__"
        self.entries: dict[str, tuple[str, NDArray[np.float64]]] = {}
        self.children: dict[str, _Child] = {}
        self._scopes: dict[str, _Scope] = {}
        self._memo: dict[str, NDArray[np.float64]] = {}
        self._busy: set[str] = set()
        for child in reader.children(elem, file, stack):
            if child.name in self.children:
                raise SdfError(f"{file}: two models named {child.name!r} in "
                               f"{'the world' if world else 'model ' + repr(name)}; give each <include> its own <name>")
            self.children[child.name] = child
            self._add(child.name, child.pose)
        for tag in ("link", "frame", "joint"):
            for el in elem.findall(tag):
                T, rel = parse_pose(el.find("pose"), file)
                if rel is None and tag == "frame":
                    rel = el.get("attached_to") or None
                if rel is None and tag == "joint":
                    rel = (el.findtext("child") or "").strip() or None
                self._add(el.get("name", ""), (T, rel))

    def _add(self, name: str, pose: tuple[NDArray[np.float64], str | None]) -> None:
        T, rel = pose
        self.entries[name] = (rel or self.root_frame, T)

    def scope_of(self, name: str) -> _Scope:
        if name not in self._scopes:
            c = self.children[name]
            self._scopes[name] = _Scope(self.reader, c.elem, c.file, c.stack, world=False, name=name)
        return self._scopes[name]

    def resolve(self, name: str) -> NDArray[np.float64]:
        """``T_scope_frame`` of frame ``name`` (``__model__``/``world``, a link, frame, joint,
        nested model or ``child::frame``)."""
        if name == self.root_frame or (name == "__model__" and self.root_frame == "world"):
            return np.eye(4)
        if name in self._memo:
            return self._memo[name]
        head, sep, tail = name.partition("::")
        if sep and head in self.children and name not in self.entries:
            return self.resolve(head) @ self.scope_of(head).resolve(tail)
        if name not in self.entries:
            known = sorted([self.root_frame, *self.entries])
            raise SdfError(f"{self.file}: frame {name!r} (a relative_to or attached_to) is not in "
                           f"{'the world' if self.root_frame == 'world' else 'model ' + repr(self.name)}; "
                           "its frames: " + ", ".join(known))
        if name in self._busy:
            raise SdfError(f"{self.file}: the poses of {sorted(self._busy)} are relative to each other in a cycle; "
                           "make one relative to the model or the world")
        self._busy.add(name)
        rel, T = self.entries[name]
        out = self.resolve(rel) @ T
        child = self.children.get(name)
        if child is not None and child.placement:  # the pose places that frame, not the model's
            out = out @ np.linalg.inv(self.scope_of(name).resolve(child.placement))
        self._busy.discard(name)
        self._memo[name] = out
        return out


class _Reader:
    def __init__(self, paths: ModelPaths, geometry: str) -> None:
        self.paths, self.geometry = paths, geometry
        self.models: list[SdfModel] = []
        self.geometries: list[SdfGeometry] = []

    def children(self, parent: ET.Element, file: Path, stack: tuple[Path, ...]) -> list[_Child]:
        out = []
        for el in parent:
            if el.tag == "model":
                out.append(_Child(el.get("name", ""), el, file, parse_pose(el.find("pose"), file),
                                  None, stack, (el.findtext("placement_frame") or "").strip() or None))
            elif el.tag == "include":
                child = self._include(el, file, stack)
                if child is not None:
                    out.append(child)
        return out

    def _include(self, el: ET.Element, file: Path, stack: tuple[Path, ...]) -> _Child | None:
        uri = (el.findtext("uri") or "").strip()
        if not uri:
            raise SdfError(f"{file}: an <include> has no <uri>; give model://NAME or a path")
        target = resolve_uri(uri, file.parent, self.paths, "include")
        sdf = model_sdf_file(target, SUPPORTED_VERSIONS) if target.is_dir() else target
        sdf = sdf.resolve()
        if sdf in stack:
            chain = " → ".join(str(p) for p in (*stack[stack.index(sdf):], sdf))
            raise SdfError(f"cyclic <include>: {chain}; remove one of these includes")
        root, _ = read_sdf_root(sdf)
        model = root.find("model")
        if model is None:
            if root.find("world") is not None:
                raise SdfError(f"{file}: <include> {uri} names a world ({sdf}); include models only")
            return None  # a light or an actor: nothing to stand on or hit
        name = (el.findtext("name") or "").strip() or model.get("name", "")
        pose_el = el.find("pose")
        pose = parse_pose(pose_el if pose_el is not None else model.find("pose"), sdf if pose_el is None else file)
        if pose_el is None:
            pose = (pose[0], None)  # the model's own pose is relative to the includer's frame
        placement = (el.findtext("placement_frame") or "").strip() or None
        if pose_el is None:
            placement = (model.findtext("placement_frame") or "").strip() or None
        return _Child(name, model, sdf, pose, _bool(el.find("static")), (*stack, sdf), placement)

    def walk(self, scope: _Scope, T_world_scope: NDArray[np.float64], prefix: str, static: bool) -> None:
        for name, child in scope.children.items():
            sub = scope.scope_of(name)
            own = _bool(child.elem.find("static"))
            is_static = static or bool(child.static if child.static is not None else own)
            T = T_world_scope @ scope.resolve(name)
            scoped = f"{prefix}{name}"
            before = len(self.geometries)
            self._links(sub, T, scoped)
            self.models.append(SdfModel(scoped, T, is_static, str(child.file), len(self.geometries) - before))
            self.walk(sub, T, scoped + "::", is_static)

    def _links(self, scope: _Scope, T_world_model: NDArray[np.float64], model: str) -> None:
        for link in scope.elem.findall("link"):
            lname = link.get("name", "")
            T_link = T_world_model @ scope.resolve(lname)
            cols, vis = link.findall("collision"), link.findall("visual")
            chosen = (vis or cols) if self.geometry == "visual" else (cols or vis)
            for el in chosen:
                T_rel, rel = parse_pose(el.find("pose"), scope.file)
                T = (T_world_model @ scope.resolve(rel) @ T_rel) if rel else T_link @ T_rel
                g = self._geometry(el, scope.file, model, lname)
                if g is not None:
                    kind, params = g
                    self.geometries.append(SdfGeometry(kind, params, T, model, lname, el.get("name", "")))

    def _geometry(self, el: ET.Element, file: Path, model: str, link: str) -> tuple[str, dict[str, Any]] | None:
        geom = el.find("geometry")
        shape = None if geom is None else next(iter(geom), None)
        if shape is None or shape.tag == "empty":
            return None
        kind, f = shape.tag, file
        where = f"model {model!r} link {link!r} {el.tag} {el.get('name', '')!r}"
        if kind == "box":
            return kind, {"size": _floats(shape.find("size"), 3, "1 1 1", "box size", f)}
        if kind in ("cylinder", "capsule"):
            return kind, {"radius": _floats(shape.find("radius"), 1, "0.5", f"{kind} radius", f)[0],
                          "length": _floats(shape.find("length"), 1, "1", f"{kind} length", f)[0]}
        if kind == "sphere":
            return kind, {"radius": _floats(shape.find("radius"), 1, "0.5", "sphere radius", f)[0]}
        if kind == "ellipsoid":
            return kind, {"radii": _floats(shape.find("radii"), 3, "1 1 1", "ellipsoid radii", f)}
        if kind == "plane":
            return kind, {"normal": _floats(shape.find("normal"), 3, "0 0 1", "plane normal", f),
                          "size": _floats(shape.find("size"), 2, "1 1", "plane size", f)}
        if kind == "mesh":
            if shape.find("submesh") is not None:
                raise SdfError(f"{file}: {where}: <mesh><submesh> is not supported; export the submesh as "
                               "its own mesh file")
            uri = (shape.findtext("uri") or "").strip()
            if not uri:
                raise SdfError(f"{file}: {where}: <mesh> has no <uri>")
            path = resolve_uri(uri, file.parent, self.paths, f"mesh of {where}")
            return kind, {"path": path, "uri": uri,
                          "scale": _floats(shape.find("scale"), 3, "1 1 1", "mesh scale", f)}
        raise SdfError(f"{file}: {where}: unsupported geometry <{kind}>; passo reads "
                       + ", ".join(GEOMETRY_KINDS) + " (convert it to a mesh)")


def read_sdf(source: str | os.PathLike[str], *, model_path: Any = None, geometry: str = "collision") -> SdfScene:
    """The models and geometries an SDF file (or a Gazebo model folder) places in the world.

    Args:
        source: A ``.sdf`` / ``.world`` file, or a model folder (``model.config`` + ``model.sdf``).
        model_path: Extra folders for ``model://`` (``--model-path``), searched first.
        geometry: ``"collision"`` (default) or ``"visual"``; a link without the kind asked for
            gives the other.

    Raises:
        SdfError: Malformed XML, an unsupported version or geometry, an include on no search
            folder (the folders are listed), a cyclic include, an unknown ``relative_to`` frame.
        FileMissing: A file named by a URI does not exist.
    """
    if geometry not in ("collision", "visual"):
        raise SdfError(f"geometry must be 'collision' or 'visual', got {geometry!r}")
    p = Path(source).expanduser()
    paths = ModelPaths.from_options(model_path)
    file = (model_sdf_file(p, SUPPORTED_VERSIONS) if p.is_dir() else p).resolve()
    root, version = read_sdf_root(file)
    reader = _Reader(paths, geometry)
    world = root.find("world")
    holder = world if world is not None else root
    name = world.get("name", file.stem) if world is not None else (p.name if p.is_dir() else file.stem)
    scope = _Scope(reader, holder, file, (file,), world=True, name=name)
    if world is None and not scope.children:
        raise SdfError(f"{file}: holds neither a <world> nor a <model>; give a Gazebo world or model file")
    reader.walk(scope, np.eye(4), "", False)
    return SdfScene(name, file, version, reader.models, reader.geometries)
