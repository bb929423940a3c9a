"""Small URDF texts for tests: links, joints, and whole toy robots."""

from __future__ import annotations

from pathlib import Path

INERTIAL = ('<inertial><mass value="{m}"/><inertia ixx="{i}" ixy="0" ixz="0" iyy="{i}" iyz="0" '
            'izz="{i}"/></inertial>')


def link(name: str, box: tuple[float, float, float] | None = (0.1, 0.1, 0.1),
         xyz: tuple[float, float, float] = (0.0, 0.0, 0.0), mass: float = 0.1, mesh: str | None = None) -> str:
    body = INERTIAL.format(m=mass, i=1e-4)
    if mesh is not None:
        geom = f'<geometry><mesh filename="{mesh}"/></geometry>'
    elif box is not None:
        geom = f'<geometry><box size="{box[0]} {box[1]} {box[2]}"/></geometry>'
    else:
        geom = ""
    if geom:
        o = f'<origin xyz="{xyz[0]} {xyz[1]} {xyz[2]}"/>'
        body += f"<visual>{o}{geom}</visual><collision>{o}{geom}</collision>"
    return f'<link name="{name}">{body}</link>'


def joint(name: str, parent: str, child: str, kind: str = "revolute", xyz: tuple[float, float, float] = (0, 0, 0),
          axis: str = "0 1 0", lower: float = -1.0, upper: float = 1.0, rpy: str = "0 0 0") -> str:
    lim = f'<limit lower="{lower}" upper="{upper}" effort="1" velocity="1"/>' if kind in ("revolute", "prismatic") else ""
    ax = f'<axis xyz="{axis}"/>' if kind != "fixed" else ""
    return (f'<joint name="{name}" type="{kind}"><origin xyz="{xyz[0]} {xyz[1]} {xyz[2]}" rpy="{rpy}"/>'
            f'<parent link="{parent}"/><child link="{child}"/>{ax}{lim}</joint>')


def robot(name: str, *parts: str) -> str:
    return f'<?xml version="1.0"?>\n<robot name="{name}">' + "".join(parts) + "</robot>\n"


def biped(name: str = "toy_biped", foot: str | None = None, extra: str = "", *, thigh: float = 0.1,
          shin: float = 0.1, hip_y: float = 0.05, sole: tuple[float, float] = (0.1, 0.06),
          foot_dx: float = 0.01, pelvis_mass: float = 0.1) -> str:
    """A minimal biped: pelvis, two 4-joint legs with box (or ``foot`` mesh) soles, and ``extra``."""
    parts = [link("pelvis", (0.08, 2 * hip_y + 0.02, 0.04), mass=pelvis_mass)]
    for side, s in (("l", 1), ("r", -1)):
        parts += [
            link(f"{side}_hip", (0.02, 0.02, 0.02)),
            link(f"{side}_thigh", (0.03, 0.03, thigh), (0, 0, -thigh / 2)),
            link(f"{side}_shin", (0.03, 0.03, shin), (0, 0, -shin / 2)),
            link(f"{side}_foot", (sole[0], sole[1], 0.01), (foot_dx, 0, -0.025), mesh=foot),
            joint(f"{side}_hip_roll", "pelvis", f"{side}_hip", xyz=(0, s * hip_y, -0.03), axis="1 0 0"),
            joint(f"{side}_hip_pitch", f"{side}_hip", f"{side}_thigh"),
            joint(f"{side}_knee", f"{side}_thigh", f"{side}_shin", xyz=(0, 0, -thigh), lower=0.0, upper=2.0),
            joint(f"{side}_ankle", f"{side}_shin", f"{side}_foot", xyz=(0, 0, -shin)),
        ]
    return robot(name, *parts, extra)


def write(tmp: Path, text: str, name: str = "robot.urdf") -> Path:
    p = tmp / name
    p.write_text(text)
    return p
