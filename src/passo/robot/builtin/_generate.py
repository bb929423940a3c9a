"""Writes the built-in robots' URDF files from their dimensions (run it to regenerate them).

The URDFs are ordinary, hand-readable files shipped beside this script; this script only
keeps their numbers consistent (box inertias from the masses and sizes, mirrored left/right
sides). Run ``python -m passo.robot.builtin._generate`` after changing a dimension.

Built-in robots, written by us from public specifications:

* ``robovie-x`` — Vstone Robovie-X: about 0.34 m tall, 1.3 kg, 17 joints (head yaw; per
  arm shoulder pitch, shoulder roll, elbow pitch; per leg hip roll, hip pitch, knee pitch,
  ankle pitch, ankle roll — five-DoF legs without hip yaw).
* ``passo-mini`` — a small humanoid with the 12-DoF legs of Kajita's book (hip yaw, roll,
  pitch with intersecting axes; knee; ankle pitch and roll with intersecting axes), arms
  (shoulder pitch, roll, elbow) and a head (yaw, pitch): 20 joints, about 0.43 m, 1.75 kg.

Joint axes: pitch about +y, roll about +x, yaw about +z. At q = 0 the legs hang straight
down and the arms hang beside the torso. Positive knee pitch bends the knee (shin backward).
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from pathlib import Path

HERE = Path(__file__).resolve().parent

Vec = tuple[float, float, float]


@dataclass
class Box:
    """A box collision/visual primitive: size (x, y, z) [m] centred at ``xyz`` in the link."""

    size: Vec
    xyz: Vec = (0.0, 0.0, 0.0)


@dataclass
class Link:
    name: str
    mass: float
    box: Box  # collision geometry and the inertia's shape
    color: str = "body"
    extra_visual: list[tuple[str, Vec, Vec, str]] = field(default_factory=list)
    # (kind "cyl:r,l" | "sph:r" | "box:x,y,z", xyz, rpy, color)


@dataclass
class Joint:
    name: str
    parent: str
    child: str
    kind: str
    xyz: Vec
    axis: Vec = (0.0, 1.0, 0.0)
    lower: float = 0.0
    upper: float = 0.0
    velocity: float = 6.0
    effort: float = 1.5


def _fmt(v: tuple[float, ...]) -> str:
    return " ".join(f"{x:.6g}" for x in v)


def _box_inertia(m: float, s: Vec) -> tuple[float, float, float]:
    x, y, z = s
    return (m * (y * y + z * z) / 12.0, m * (x * x + z * z) / 12.0, m * (x * x + y * y) / 12.0)


def _origin(parent: ET.Element, xyz: Vec, rpy: Vec = (0.0, 0.0, 0.0)) -> None:
    ET.SubElement(parent, "origin", xyz=_fmt(xyz), rpy=_fmt(rpy))


def build_urdf(name: str, links: list[Link], joints: list[Joint], colors: dict[str, str]) -> str:
    """The URDF text of a robot made of box links."""
    robot = ET.Element("robot", name=name)
    for cname, rgba in colors.items():
        mat = ET.SubElement(robot, "material", name=cname)
        ET.SubElement(mat, "color", rgba=rgba)
    for link in links:
        el = ET.SubElement(robot, "link", name=link.name)
        inertial = ET.SubElement(el, "inertial")
        _origin(inertial, link.box.xyz)
        ET.SubElement(inertial, "mass", value=f"{link.mass:.6g}")
        ixx, iyy, izz = _box_inertia(link.mass, link.box.size)
        ET.SubElement(inertial, "inertia", ixx=f"{ixx:.6g}", ixy="0", ixz="0", iyy=f"{iyy:.6g}",
                      iyz="0", izz=f"{izz:.6g}")
        vis = ET.SubElement(el, "visual")
        _origin(vis, link.box.xyz)
        ET.SubElement(ET.SubElement(vis, "geometry"), "box", size=_fmt(link.box.size))
        ET.SubElement(vis, "material", name=link.color)
        for kind, xyz, rpy, color in link.extra_visual:
            vis = ET.SubElement(el, "visual")
            _origin(vis, xyz, rpy)
            geom = ET.SubElement(vis, "geometry")
            shape, _, args = kind.partition(":")
            vals = [float(a) for a in args.split(",")]
            if shape == "cyl":
                ET.SubElement(geom, "cylinder", radius=f"{vals[0]:.6g}", length=f"{vals[1]:.6g}")
            elif shape == "box":
                ET.SubElement(geom, "box", size=_fmt(tuple(vals)))
            else:
                ET.SubElement(geom, "sphere", radius=f"{vals[0]:.6g}")
            ET.SubElement(vis, "material", name=color)
        col = ET.SubElement(el, "collision")
        _origin(col, link.box.xyz)
        ET.SubElement(ET.SubElement(col, "geometry"), "box", size=_fmt(link.box.size))
    for j in joints:
        el = ET.SubElement(robot, "joint", name=j.name, type=j.kind)
        _origin(el, j.xyz)
        ET.SubElement(el, "parent", link=j.parent)
        ET.SubElement(el, "child", link=j.child)
        if j.kind != "fixed":
            ET.SubElement(el, "axis", xyz=_fmt(j.axis))
            ET.SubElement(el, "limit", lower=f"{j.lower:.6g}", upper=f"{j.upper:.6g}",
                          effort=f"{j.effort:.6g}", velocity=f"{j.velocity:.6g}")
    ET.indent(robot, space="  ")
    return '<?xml version="1.0"?>\n' + ET.tostring(robot, encoding="unicode") + "\n"


X: Vec = (1.0, 0.0, 0.0)
Y: Vec = (0.0, 1.0, 0.0)
Z: Vec = (0.0, 0.0, 1.0)
SERVO_X = ("cyl:0.009,0.036", (0.0, 0.0, 0.0), (0.0, math.pi / 2, 0.0), "servo")
SERVO_Y = ("cyl:0.009,0.036", (0.0, 0.0, 0.0), (math.pi / 2, 0.0, 0.0), "servo")


def _mirror(lo: float, hi: float, sign: float) -> tuple[float, float]:
    """Limits of a roll/yaw joint on the side ``sign`` (+1 left, -1 right), mirrored about 0."""
    return (lo, hi) if sign > 0 else (-hi, -lo)


@dataclass(frozen=True)
class Dims:
    """The dimensions [m] and masses [kg] of one of our small humanoids."""

    name: str
    hip_y: float
    hip_z: float
    thigh: float
    shin: float
    ankle_to_sole: float
    sole: tuple[float, float]
    sole_offset: tuple[float, float]  # x forward, y outward of the sole centre from the ankle
    pelvis: Vec
    torso: Vec
    torso_z: float
    neck_z: float
    head: float
    shoulder_y: float
    shoulder_z: float
    upper_arm: float
    forearm: float
    limb: float  # the limbs' square cross-section
    masses: dict[str, float]
    hip_yaw: bool
    head_pitch: bool
    colors: dict[str, str]


def humanoid(d: Dims) -> str:
    """The URDF text of a humanoid with the dimensions ``d``."""
    m = d.masses
    w = d.limb
    bracket = Box((0.6 * w, 0.6 * w, 0.6 * w))
    tx, ty, tz = d.torso
    chest_panel = (f"box:0.004,{0.6 * ty:.6g},{0.45 * tz:.6g}", (tx / 2, 0.0, 0.62 * tz), (0.0, 0.0, 0.0), "limb")
    belt = (f"box:{d.pelvis[0] + 0.002:.6g},{d.pelvis[1] + 0.002:.6g},{0.3 * d.pelvis[2]:.6g}",
            (0.0, 0.0, 0.0), (0.0, 0.0, 0.0), "servo")
    links = [
        Link("base_link", m["pelvis"], Box(d.pelvis), "body", [belt]),
        Link("torso", m["torso"], Box(d.torso, (0.0, 0.0, d.torso[2] / 2)), "body", [chest_panel]),
    ]
    joints = [Joint("torso_fixed", "base_link", "torso", "fixed", (0.0, 0.0, d.torso_z))]
    head_parent = "torso"
    if d.head_pitch:
        links.append(Link("neck", m["neck"], bracket, "servo"))
        joints.append(Joint("head_yaw", "torso", "neck", "revolute", (0.0, 0.0, d.neck_z), Z, -1.6, 1.6))
        joints.append(Joint("head_pitch", "neck", "head", "revolute", (0.0, 0.0, 0.0), Y, -0.6, 0.9))
        head_parent = "neck"
    else:
        joints.append(Joint("head_yaw", "torso", "head", "revolute", (0.0, 0.0, d.neck_z), Z, -1.6, 1.6))
    eyes = [("sph:0.006", (d.head / 2, s * d.head / 4, 0.6 * d.head), (0.0, 0.0, 0.0), "eye")
            for s in (1.0, -1.0)]
    links.append(Link("head", m["head"], Box((d.head, d.head, d.head), (0.0, 0.0, d.head / 2 + 0.004)),
                      "head", eyes))
    del head_parent
    for side, s in (("l", 1.0), ("r", -1.0)):
        # arm
        sh = f"{side}_shoulder"
        links += [
            Link(sh, m["shoulder"], Box((w, 0.8 * w, w), (0.0, s * 0.4 * w, 0.0)), "servo", [SERVO_Y]),
            Link(f"{side}_upper_arm", m["upper_arm"], Box((w, w, d.upper_arm), (0.0, 0.0, -d.upper_arm / 2)),
                 "limb", [SERVO_X]),
            Link(f"{side}_forearm", m["forearm"], Box((w, w, d.forearm), (0.0, 0.0, -d.forearm / 2)),
                 "limb2", [SERVO_Y, (f"sph:{0.55 * w:.6g}", (0.0, 0.0, -d.forearm), (0.0, 0.0, 0.0), "servo")]),
        ]
        joints += [
            Joint(f"{side}_shoulder_pitch", "torso", sh, "revolute", (0.0, s * d.shoulder_y, d.shoulder_z),
                  Y, -3.0, 3.0),
            Joint(f"{side}_shoulder_roll", sh, f"{side}_upper_arm", "revolute", (0.0, s * 0.8 * w, 0.0), X,
                  *_mirror(-0.15, 2.8, s)),
            Joint(f"{side}_elbow_pitch", f"{side}_upper_arm", f"{side}_forearm", "revolute",
                  (0.0, 0.0, -d.upper_arm), Y, -2.3, 0.05),
        ]
        # leg
        hip = (0.0, s * d.hip_y, -d.hip_z)
        chain_parent = "base_link"
        if d.hip_yaw:
            links.append(Link(f"{side}_hip_yaw_link", m["hip_yaw"], bracket, "servo", [SERVO_X]))
            joints.append(Joint(f"{side}_hip_yaw", "base_link", f"{side}_hip_yaw_link", "revolute", hip, Z,
                                *_mirror(-0.5, 0.8, s)))
            chain_parent, hip = f"{side}_hip_yaw_link", (0.0, 0.0, 0.0)
        sole_z = -d.ankle_to_sole + 0.005
        links += [
            Link(f"{side}_hip_roll_link", m["hip_roll"], bracket, "servo", [SERVO_Y]),
            # the thigh starts one hip bracket below the hip: a box reaching up to the hip axes
            # would swing its top corners into the pelvis under combined hip roll and pitch
            Link(f"{side}_thigh", m["thigh"],
                 Box((w, 1.15 * w, d.thigh - 0.6 * w), (0.0, 0.0, -(d.thigh + 0.6 * w) / 2)), "limb",
                 [SERVO_Y]),
            Link(f"{side}_shin", m["shin"], Box((w, 1.15 * w, d.shin), (0.0, 0.0, -d.shin / 2)), "limb2",
                 [SERVO_Y]),
            Link(f"{side}_ankle_link", m["ankle"], bracket, "servo", [SERVO_X]),
            Link(f"{side}_foot", m["foot"],
                 Box((d.sole[0], d.sole[1], 0.01), (d.sole_offset[0], s * d.sole_offset[1], sole_z)), "foot",
                 [("cyl:0.009,0.036", (0.0, 0.0, 0.5 * sole_z), (0.0, math.pi / 2, 0.0), "servo")]),
        ]
        joints += [
            Joint(f"{side}_hip_roll", chain_parent, f"{side}_hip_roll_link", "revolute", hip, X,
                  *_mirror(-0.35, 0.7, s)),
            Joint(f"{side}_hip_pitch", f"{side}_hip_roll_link", f"{side}_thigh", "revolute", (0.0, 0.0, 0.0),
                  Y, -1.9, 0.6),
            Joint(f"{side}_knee_pitch", f"{side}_thigh", f"{side}_shin", "revolute", (0.0, 0.0, -d.thigh), Y,
                  -0.05, 2.3),
            Joint(f"{side}_ankle_pitch", f"{side}_shin", f"{side}_ankle_link", "revolute", (0.0, 0.0, -d.shin),
                  Y, -1.2, 1.2),
            Joint(f"{side}_ankle_roll", f"{side}_ankle_link", f"{side}_foot", "revolute", (0.0, 0.0, 0.0), X,
                  *_mirror(-0.6, 0.6, s)),
        ]
    return build_urdf(d.name, links, joints, d.colors)


ROBOVIE_X = Dims(
    name="robovie-x", hip_y=0.033, hip_z=0.025, thigh=0.07, shin=0.07, ankle_to_sole=0.028,
    sole=(0.09, 0.055), sole_offset=(0.008, 0.006), pelvis=(0.05, 0.075, 0.03), torso=(0.06, 0.09, 0.085),
    torso_z=0.015, neck_z=0.087, head=0.046, shoulder_y=0.06, shoulder_z=0.07, upper_arm=0.06,
    forearm=0.065, limb=0.025,
    masses={"pelvis": 0.12, "torso": 0.28, "head": 0.08, "shoulder": 0.03, "upper_arm": 0.05,
            "forearm": 0.05, "hip_roll": 0.02, "thigh": 0.09, "shin": 0.08, "ankle": 0.02, "foot": 0.07},
    hip_yaw=False, head_pitch=False,
    colors={"body": "0.92 0.92 0.95 1", "head": "0.95 0.95 0.98 1", "limb": "0.15 0.35 0.75 1",
            "limb2": "0.85 0.87 0.9 1", "servo": "0.12 0.12 0.14 1", "foot": "0.15 0.35 0.75 1",
            "eye": "0.1 0.6 1.0 1"},
)

PASSO_MINI = Dims(
    name="passo-mini", hip_y=0.04, hip_z=0.03, thigh=0.09, shin=0.09, ankle_to_sole=0.032,
    sole=(0.10, 0.06), sole_offset=(0.01, 0.006), pelvis=(0.06, 0.10, 0.035), torso=(0.065, 0.10, 0.10),
    torso_z=0.0175, neck_z=0.11, head=0.055, shoulder_y=0.068, shoulder_z=0.085, upper_arm=0.07,
    forearm=0.075, limb=0.028,
    masses={"pelvis": 0.18, "torso": 0.40, "neck": 0.02, "head": 0.10, "shoulder": 0.03, "upper_arm": 0.06,
            "forearm": 0.06, "hip_yaw": 0.02, "hip_roll": 0.03, "thigh": 0.11, "shin": 0.10, "ankle": 0.02,
            "foot": 0.09},
    hip_yaw=True, head_pitch=True,
    colors={"body": "0.25 0.27 0.3 1", "head": "0.95 0.55 0.15 1", "limb": "0.95 0.55 0.15 1",
            "limb2": "0.8 0.8 0.82 1", "servo": "0.1 0.1 0.1 1", "foot": "0.25 0.27 0.3 1",
            "eye": "0.2 0.9 0.4 1"},
)

FILES = {"robovie_x.urdf": ROBOVIE_X, "passo_mini.urdf": PASSO_MINI}


def main() -> None:
    for fname, dims in FILES.items():
        text = "<!-- generated by passo.robot.builtin._generate from its dimensions; edit there -->\n"
        (HERE / fname).write_text(humanoid(dims).replace("?>\n", "?>\n" + text, 1))
        print("wrote", HERE / fname)


if __name__ == "__main__":
    main()
