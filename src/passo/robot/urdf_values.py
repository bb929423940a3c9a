"""The numbers of a URDF link that the loaders would otherwise take on trust.

pinocchio and coal read a NaN origin, an ``inf`` or negative box size without complaint, and
the collision shape is then silently dropped (a check-pose that should collide answers
``free``). :func:`check_link_values` refuses them first, naming the link, the element and the
value: every ``<origin>`` (of ``<inertial>``, ``<visual>``, ``<collision>``) finite, every
primitive size finite and > 0 (box ``size``, cylinder ``radius``/``length``, sphere
``radius``), a mesh ``scale`` finite and non-zero. The inertial's mass and inertia are
checked by :func:`passo.robot.urdf._check_inertial`.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET

from passo.errors import URDFError

#: Each primitive's size attributes and how many numbers each holds.
PRIMITIVE_SIZES = {"box": (("size", 3),), "cylinder": (("radius", 1), ("length", 1)),
                   "sphere": (("radius", 1),), "capsule": (("radius", 1), ("length", 1))}


def _numbers(text: str | None, n: int, where: str) -> tuple[float, ...] | None:
    if text is None:
        return None
    try:
        vals = tuple(float(t) for t in text.split())
    except ValueError as e:
        raise URDFError(f"{where}: expected {n} number(s), got {text!r}; fix the URDF") from e
    if len(vals) != n:
        raise URDFError(f"{where}: expected {n} number(s), got {text!r}; fix the URDF")
    return vals


def check_origin(el: ET.Element | None, where: str) -> None:
    """An ``<origin xyz rpy>`` (absent: identity) must hold finite numbers."""
    if el is None:
        return
    for key in ("xyz", "rpy"):
        vals = _numbers(el.get(key), 3, f"{where} <origin {key}>")
        if vals is not None and not all(math.isfinite(v) for v in vals):
            raise URDFError(f"{where} <origin {key}=\"{el.get(key)}\">: not finite; give "
                            "finite numbers [m, rad]")


def check_geometry(geom: ET.Element | None, where: str) -> None:
    """A ``<geometry>``'s primitive sizes finite and > 0, a mesh's scale finite and non-zero."""
    if geom is None:
        return
    for shape in geom:
        tag = shape.tag
        for key, n in PRIMITIVE_SIZES.get(tag, ()):
            vals = _numbers(shape.get(key), n, f"{where} <{tag} {key}>")
            if vals is None:
                raise URDFError(f"{where} <{tag}> has no {key}; give it (in metres)")
            if not all(math.isfinite(v) and v > 0 for v in vals):
                raise URDFError(f"{where} <{tag} {key}=\"{shape.get(key)}\">: sizes must be "
                                "finite and > 0 [m]; fix the URDF")
        if tag == "mesh":
            vals = _numbers(shape.get("scale"), 3, f"{where} <mesh scale>")
            if vals is not None and not all(math.isfinite(v) and v != 0 for v in vals):
                raise URDFError(f"{where} <mesh scale=\"{shape.get('scale')}\">: must be three "
                                "finite, non-zero numbers; fix the URDF")


def check_link_values(name: str, link: ET.Element) -> None:
    """Raise :class:`~passo.errors.URDFError` naming link ``name`` when one of its origins is
    not finite or one of its shapes has a size that is not finite and positive."""
    inertial = link.find("inertial")
    if inertial is not None:
        check_origin(inertial.find("origin"), f"link {name!r} <inertial>")
    for kind in ("visual", "collision"):
        for i, el in enumerate(link.findall(kind)):
            where = f"link {name!r} <{kind}>" + (f" #{i + 1}" if i else "")
            check_origin(el.find("origin"), where)
            check_geometry(el.find("geometry"), where)


def check_joint_origin(name: str, joint: ET.Element) -> None:
    """A joint's ``<origin>`` finite, and the ``<axis>`` of a moving joint finite and non-zero."""
    check_origin(joint.find("origin"), f"joint {name!r}")
    axis = joint.find("axis")
    if axis is not None and joint.get("type") in ("revolute", "continuous", "prismatic", "planar"):
        # fixed and floating joints ignore <axis> (urdfdom, MuJoCo): a zero one there is harmless
        vals = _numbers(axis.get("xyz"), 3, f"joint {name!r} <axis xyz>")
        if vals is not None and (not all(math.isfinite(v) for v in vals) or not any(vals)):
            raise URDFError(f"joint {name!r} <axis xyz=\"{axis.get('xyz')}\">: must be a finite, "
                            "non-zero direction; fix the URDF")
