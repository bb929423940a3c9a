"""Generated humanoid URDFs, one per leg-structure class passo must read without names.

A child-sized humanoid (about 1.1 m, 30 kg) of boxes and cylinders with inertias from their
shapes: pelvis, a waist yaw, torso, a two-joint neck and head, three-joint arms, and legs of a
chosen structure:

* ``"6"``: hip yaw, hip roll, hip pitch, knee, ankle pitch, ankle roll;
* ``"5_no_ankle_roll"``: hip yaw, hip roll, hip pitch, knee, ankle pitch (the foot's roll
  follows the leg);
* ``"5_no_hip_yaw"``: hip roll, hip pitch, knee, ankle pitch, ankle roll;
* ``"7"``: hip yaw, hip roll, hip pitch, knee, a shank twist (yaw along the shank), ankle
  pitch, ankle roll (redundant: numerical IK).

``facing`` turns the whole robot in its root frame (``"+y"``: forward is the root's +y, as some
CAD exports have it); ``mirrored`` gives the right leg the left leg's axes mirrored (knee axis
−y with the limits negated, hip roll about −x), as most real robots have them. The joint
names are arbitrary (``j00`` …) so nothing can be recognized by name.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pinocchio as pin

LEGS = {
    # name → joint kinds, hip to ankle
    "6": ("yaw", "roll", "pitch", "knee", "apitch", "aroll"),
    "5_no_ankle_roll": ("yaw", "roll", "pitch", "knee", "apitch"),
    "5_no_hip_yaw": ("roll", "pitch", "knee", "apitch", "aroll"),
    "7": ("yaw", "roll", "pitch", "knee", "twist", "apitch", "aroll"),
}
AXIS = {"yaw": (0, 0, 1), "roll": (1, 0, 0), "pitch": (0, 1, 0), "knee": (0, 1, 0),
        "apitch": (0, 1, 0), "aroll": (1, 0, 0), "twist": (0, 0, 1)}
LIMITS = {"yaw": (-0.6, 0.6), "roll": (-0.35, 0.6), "pitch": (-1.6, 0.8), "knee": (0.0, 2.3),
          "apitch": (-1.0, 0.8), "aroll": (-0.5, 0.5), "twist": (-0.5, 0.5)}
THIGH, SHANK, ANKLE_H = 0.3, 0.3, 0.06  # [m]
HIP_Y, HIP_Z = 0.07, -0.06  # hip centres in the pelvis [m]
FOOT = (0.2, 0.1, 0.04)  # foot box length, width, height [m]
NARROW = {"5_no_ankle_roll": (0.055, 0.09)}
"""Hip offset and foot width [m] of the legs without ankle roll: their CoM sways only as far as
the pelvis roll carries the torso, so the soles' inner edges lie near the middle (as on real
robots of that class: wide feet under close hips)."""


def _box_inertia(m: float, size: tuple[float, float, float]) -> tuple[float, float, float]:
    x, y, z = size
    return m * (y * y + z * z) / 12, m * (x * x + z * z) / 12, m * (x * x + y * y) / 12


def _cyl_inertia(m: float, r: float, length: float) -> tuple[float, float, float]:
    i = m * (3 * r * r + length * length) / 12
    return i, i, m * r * r / 2


def _link(name: str, mass: float, shape: str = "", xyz: tuple[float, ...] = (0, 0, 0),
          inertia: tuple[float, float, float] | None = None) -> str:
    ixx, iyy, izz = inertia or (1e-4 * mass,) * 3
    c = " ".join(f"{v:.6g}" for v in xyz)
    body = (f'<inertial><origin xyz="{c}"/><mass value="{mass}"/>'
            f'<inertia ixx="{ixx:.6g}" iyy="{iyy:.6g}" izz="{izz:.6g}" ixy="0" ixz="0" iyz="0"/></inertial>')
    if shape:
        body += (f'<visual><origin xyz="{c}"/><geometry>{shape}</geometry>'
                 f'<material name="grey"><color rgba="0.6 0.6 0.6 1"/></material></visual>'
                 f'<collision><origin xyz="{c}"/><geometry>{shape}</geometry></collision>')
    return f'<link name="{name}">{body}</link>'


def _box(m: float, size: tuple[float, float, float]) -> tuple[str, tuple[float, float, float]]:
    return f'<box size="{size[0]} {size[1]} {size[2]}"/>', _box_inertia(m, size)


def _cyl(m: float, r: float, length: float) -> tuple[str, tuple[float, float, float]]:
    return f'<cylinder radius="{r}" length="{length}"/>', _cyl_inertia(m, r, length)


class _Writer:
    def __init__(self, facing: str) -> None:
        self.links: list[str] = []
        self.joints: list[str] = []
        self.n = 0
        yaw = {"+x": 0.0, "+y": np.pi / 2, "-x": np.pi, "-y": -np.pi / 2}[facing]
        self.R_root = pin.rpy.rpyToMatrix(0.0, 0.0, yaw)

    def joint(self, parent: str, child: str, xyz: tuple[float, ...], axis: tuple[float, ...] | None,
              limits: tuple[float, float] = (-1.0, 1.0), *, from_root: bool = False) -> None:
        """A revolute joint (``axis``) or a fixed one (``None``), named ``j00``, ``j01`` …"""
        p, R = np.asarray(xyz, float), np.eye(3)
        if from_root:  # the robot turned in its root frame
            p, R = self.R_root @ p, self.R_root
        rpy = pin.rpy.matrixToRpy(R)
        kind = "fixed" if axis is None else "revolute"
        text = (f'<joint name="j{self.n:02d}" type="{kind}"><parent link="{parent}"/><child link="{child}"/>'
                f'<origin xyz="{p[0]:.9g} {p[1]:.9g} {p[2]:.9g}" rpy="{rpy[0]:.12g} {rpy[1]:.12g} {rpy[2]:.12g}"/>')
        if axis is not None:
            text += (f'<axis xyz="{axis[0]} {axis[1]} {axis[2]}"/>'
                     f'<limit lower="{limits[0]}" upper="{limits[1]}" effort="60" velocity="8"/>')
        self.joints.append(text + "</joint>")
        self.n += 1


def humanoid_urdf(leg: str = "6", *, facing: str = "+x", mirrored: bool = False,
                  shank: float = SHANK, right_shank: float | None = None, leg_joints: int | None = None,
                  hip_y: float | None = None, foot_width: float | None = None) -> str:
    """URDF text of a generated humanoid (see the module docstring).

    ``right_shank`` makes the right shank another length (a robot whose feet cannot both touch
    the ground); ``leg_joints`` keeps only the first joints of each leg (a leg of two joints);
    ``hip_y`` is each hip's lateral offset and ``foot_width`` the foot box's width [m] (defaults:
    :data:`NARROW` for legs without ankle roll, else :data:`HIP_Y` and the :data:`FOOT` box's).
    """
    hip_y, foot_width = NARROW.get(leg, (HIP_Y, FOOT[1])) if hip_y is None else (hip_y, foot_width or FOOT[1])
    foot_width = foot_width or FOOT[1]
    kinds = LEGS[leg][: leg_joints or None]
    w = _Writer(facing)
    root = "body0"
    shape, inertia = _box(4.0, (0.14, 0.22, 0.1))
    pelvis_link = _link(root, 4.0, shape, inertia=inertia)
    if facing != "+x":  # the pelvis box turned with the robot
        size = (0.22, 0.14, 0.1) if facing in ("+y", "-y") else (0.14, 0.22, 0.1)
        shape, inertia = _box(4.0, size)
        pelvis_link = _link(root, 4.0, shape, inertia=inertia)
    w.links.append(pelvis_link)
    # waist, torso, neck, head
    w.links.append(_link("body1", 0.5))
    w.joint(root, "body1", (0, 0, 0.05), (0, 0, 1), (-0.8, 0.8), from_root=True)
    shape, inertia = _box(8.0, (0.14, 0.24, 0.3))
    w.links.append(_link("body2", 8.0, shape, (0, 0, 0.17), inertia))
    w.joint("body1", "body2", (0, 0, 0.0), None)
    w.links.append(_link("body3", 0.3))
    w.joint("body2", "body3", (0, 0, 0.34), (0, 0, 1), (-1.0, 1.0))
    shape, inertia = _box(1.5, (0.12, 0.12, 0.12))
    w.links.append(_link("body4", 1.5, shape, (0, 0, 0.08), inertia))
    w.joint("body3", "body4", (0, 0, 0.0), (0, 1, 0), (-0.5, 0.5))
    # arms
    k = 5
    for sy in (1.0, -1.0):
        w.links.append(_link(f"body{k}", 0.3))
        w.joint("body2", f"body{k}", (0, 0.16 * sy, 0.28), (0, 1, 0), (-2.0, 2.0))
        w.links.append(_link(f"body{k + 1}", 0.3))
        lim = (-0.2, 1.5) if sy > 0 else (-1.5, 0.2)
        w.joint(f"body{k}", f"body{k + 1}", (0, 0, 0), (1, 0, 0), lim)
        shape, inertia = _cyl(1.2, 0.03, 0.2)
        w.links.append(_link(f"body{k + 2}", 1.2, shape, (0, 0.0, -0.12), inertia))
        w.joint(f"body{k + 1}", f"body{k + 2}", (0, 0.02 * sy, 0), None)
        shape, inertia = _cyl(0.8, 0.025, 0.2)
        w.links.append(_link(f"body{k + 3}", 0.8, shape, (0, 0, -0.11), inertia))
        w.joint(f"body{k + 2}", f"body{k + 3}", (0, 0, -0.24), (0, 1, 0), (-2.0, 0.0))
        k += 4
    # legs
    for sy in (1.0, -1.0):
        mirror = mirrored and sy < 0
        parent = root
        for i, kind in enumerate(kinds):
            child = f"body{k}"
            k += 1
            xyz: tuple[float, ...] = (0, 0, 0)
            if i == 0:
                xyz = (0, hip_y * sy, HIP_Z)
            elif kind == "knee":
                xyz = (0, 0, -THIGH)
            elif kind == "twist":
                xyz = (0, 0, -0.1)
            elif kind == "apitch":
                xyz = (0, 0, -(shank if sy > 0 or right_shank is None else right_shank) + (0.1 if "twist" in kinds else 0))
            axis, lim = AXIS[kind], LIMITS[kind]
            if mirror and kind in ("knee", "roll", "aroll", "apitch"):
                axis, lim = tuple(-a for a in axis), (-lim[1], -lim[0])
            elif not mirrored and sy < 0 and kind == "roll":
                lim = (-lim[1], -lim[0])  # the right hip's roll outward is negative about +x
            mass, shape, com, inertia = 0.3, "", (0.0, 0.0, 0.0), None
            if kind == "pitch":  # the thigh hangs from the hip pitch
                mass = 2.5
                shape, inertia = _cyl(mass, 0.045, THIGH - 0.06)
                com = (0, 0, -THIGH / 2)
            elif kind == "knee":
                mass = 1.5
                length = shank if sy > 0 or right_shank is None else right_shank
                shape, inertia = _cyl(mass, 0.04, 0.1 if "twist" in kinds else length - 0.08)
                com = (0, 0, -0.05 if "twist" in kinds else -length / 2)
            elif kind == "twist":
                mass = 0.8
                length = (shank if sy > 0 or right_shank is None else right_shank) - 0.1
                shape, inertia = _cyl(mass, 0.035, length - 0.08)
                com = (0, 0, -length / 2)
            w.links.append(_link(child, mass, shape, com, inertia))
            w.joint(parent, child, xyz, axis, lim, from_root=i == 0)
            parent = child
        if len(kinds) < 3:  # a stub leg: its last link carries the foot box
            shape, inertia = _box(0.6, (FOOT[0], foot_width, FOOT[2]))
            w.links.append(_link(f"body{k}", 0.6, shape, (0, 0, -0.3), inertia))
            w.joint(parent, f"body{k}", (0, 0, 0), None)
            k += 1
            continue
        shape, inertia = _box(0.6, (FOOT[0], foot_width, FOOT[2]))
        w.links.append(_link(f"body{k}", 0.6, shape, (0.03, 0, -ANKLE_H + FOOT[2] / 2), inertia))
        w.joint(parent, f"body{k}", (0, 0, 0), None)
        k += 1
    return f'<robot name="gen_{leg}">' + "".join(w.links) + "".join(w.joints) + "</robot>"


def write_humanoid(folder: Path, leg: str = "6", **kw: object) -> Path:
    """:func:`humanoid_urdf` written to ``folder`` (a name from its arguments)."""
    tag = "_".join(f"{k}{v}" for k, v in sorted(kw.items())).replace("+", "p").replace("-", "m")
    path = Path(folder) / f"gen_{leg}{'_' + tag if tag else ''}.urdf"
    path.write_text(humanoid_urdf(leg, **kw))  # type: ignore[arg-type]
    return path


BOX_ROUTE = ((0.0, 0.0, 0.0), (4.0, 0.0, 0.0))
"""The box route's start and goal stances (x [m], y [m], yaw [rad]): 4 m round one box."""


def write_box_route(folder: Path) -> Path:
    """An OBJ of a 6 m × 3 m floor slab (top at z = 0) with a 0.4 × 0.6 × 0.5 m box at (2, 0):
    the walk from :data:`BOX_ROUTE`'s start to its goal must go round it."""
    import trimesh

    floor = trimesh.creation.box((6.0, 3.0, 0.05))
    floor.apply_translation((2.0, 0.0, -0.025))
    box = trimesh.creation.box((0.4, 0.6, 0.5))
    box.apply_translation((2.0, 0.0, 0.25))
    path = Path(folder) / "box_route.obj"
    trimesh.util.concatenate([floor, box]).export(path)
    return path
