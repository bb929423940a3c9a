"""What pinocchio built from a URDF, compared with what the URDF declares.

pinocchio's URDF reader (urdfdom) drops what it cannot parse and says so only on the console:
a link's geometry, sometimes every link's. :func:`build_models` builds the model and the
collision and visual geometry with that console output captured (one summary line), and
:func:`compare_with_urdf` counts, per link, the geometry pinocchio loaded against the
``<collision>``/``<visual>`` elements of the (normalized) URDF, and checks that every link and
joint made it. A loss that leaves a usable robot is a warning naming the links; a robot with
none of its declared collision geometry, or without a link or joint, is a :class:`URDFError`.
"""

from __future__ import annotations

from collections import Counter

import numpy as np
import pinocchio as pin

from passo.errors import URDFError
from passo.native_output import Captured, captured_output
from passo.robot.urdf import URDFDescription

ROOT_JOINT = "root_joint"


def _why(noise: Captured) -> str:
    msgs = noise.messages()
    return f" (urdfdom said: {msgs[0][:200]!r})" if msgs else ""


def build_models(desc: URDFDescription) -> tuple[pin.Model, pin.GeometryModel, pin.GeometryModel, Captured]:
    """pinocchio's model (free-flyer root) and collision and visual geometry of ``desc.xml``,
    and what the C++ libraries printed meanwhile.

    Raises:
        URDFError: pinocchio refuses the model or its geometry (with urdfdom's first message).
    """
    dirs = [str(p) for p in desc.package_roots]
    what = "build"
    err: Exception | None = None
    with captured_output() as noise:
        try:
            model = pin.buildModelFromXML(desc.xml, pin.JointModelFreeFlyer(), ROOT_JOINT)
            what = "load the geometry of"
            collision = pin.buildGeomFromUrdfString(model, desc.xml, pin.GeometryType.COLLISION, None, dirs)
            visual = pin.buildGeomFromUrdfString(model, desc.xml, pin.GeometryType.VISUAL, None, dirs)
        except Exception as e:  # pinocchio raises ValueError/RuntimeError with urdfdom's message
            err = e
    if err is not None:
        raise URDFError(f"pinocchio could not {what} {desc.source}: {' '.join(str(err).split())}"
                        f"{_why(noise)}; fix the URDF") from err
    return model, collision, visual, noise


def _lost(declared: dict[str, int], loaded: Counter[str]) -> list[str]:
    return [f"{link} ({loaded.get(link, 0)} of {n})" for link, n in declared.items()
            if loaded.get(link, 0) < n]


def compare_with_urdf(desc: URDFDescription, model: pin.Model, collision: pin.GeometryModel,
                      visual: pin.GeometryModel, noise: Captured) -> list[str]:
    """Warnings for what pinocchio dropped of ``desc`` (empty when it loaded everything).

    Raises:
        URDFError: a link or a moving joint is missing from the model, or none of the URDF's
            ``<collision>`` elements was loaded.
    """
    missing_links = [n for n in desc.links if not model.existFrame(n)]
    missing_joints = [j.name for j in desc.joints.values()
                      if j.type != "fixed" and not model.existJointName(j.name)]
    if missing_links or missing_joints:
        parts = ([f"links {', '.join(missing_links[:8])}"] if missing_links else []) + \
                ([f"joints {', '.join(missing_joints[:8])}"] if missing_joints else [])
        raise URDFError(f"pinocchio's model of {desc.source} lacks the URDF's {' and '.join(parts)}"
                        f"{_why(noise)}; fix the URDF")
    check_mesh_vertices(model, collision)
    out: list[str] = []
    for kind, gm in (("collision", collision), ("visual", visual)):
        declared = {n: (link.n_collision if kind == "collision" else link.n_visual)
                    for n, link in desc.links.items()}
        total = sum(declared.values())
        loaded = Counter(model.frames[o.parentFrame].name for o in gm.geometryObjects)
        lost = _lost(declared, loaded)
        if not lost:
            continue
        if kind == "collision" and sum(loaded.values()) == 0:
            raise URDFError(f"pinocchio loaded none of the {total} <collision> elements of "
                            f"{desc.source}{_why(noise)}; fix the URDF")
        shown = ", ".join(lost[:8]) + (f", … ({len(lost)} links)" if len(lost) > 8 else "")
        out.append(f"pinocchio dropped {kind} geometry of {len(lost)} link(s): {shown}"
                   f"{_why(noise)}; the robot is checked without it")
    line = noise.summary("pinocchio/urdfdom")
    if line is not None:
        out.append(line)
    return out


def check_mesh_vertices(model: pin.Model, collision: pin.GeometryModel) -> None:
    """Every collision mesh's vertices finite: a NaN or an infinity in a mesh file (which
    assimp reads as it is) would make every distance to that link NaN, and a collision check
    answer "free" where the link is.

    Raises:
        URDFError: naming the link and the mesh file.
    """
    for o in collision.geometryObjects:
        geom = o.geometry
        if not callable(getattr(geom, "vertices", None)) or getattr(geom, "num_vertices", 0) == 0:
            continue
        v = np.asarray(geom.vertices(), dtype=float)
        if not np.isfinite(v).all():
            bad = int((~np.isfinite(v).all(axis=-1)).sum()) if v.ndim == 2 else int((~np.isfinite(v)).sum())
            raise URDFError(f"link {model.frames[o.parentFrame].name!r}: the collision mesh "
                            f"{o.meshPath or o.name} has {bad} vertices that are not finite numbers "
                            "(NaN or inf); fix or re-export the mesh")
