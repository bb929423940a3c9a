"""Writes the ``mesh_bot`` test package: a small biped whose links are STL, OBJ and DAE meshes.

Run from anywhere: ``python tests/robot/data/make_mesh_bot.py``. The meshes are made with
trimesh; the URDF names them with ``package://mesh_bot/...`` URIs.
"""

from __future__ import annotations

import sys
from pathlib import Path

import trimesh

HERE = Path(__file__).resolve().parent
PKG = HERE / "mesh_bot"
sys.path.insert(0, str(HERE.parents[2]))

from tests.robot.urdf_snippets import joint, link, robot  # noqa: E402


def main() -> None:
    (PKG / "meshes").mkdir(parents=True, exist_ok=True)
    (PKG / "urdf").mkdir(parents=True, exist_ok=True)
    foot = trimesh.creation.box((0.1, 0.06, 0.01))
    foot.apply_translation((0.01, 0.0, -0.025))
    foot.export(PKG / "meshes" / "foot.stl")
    shin = trimesh.creation.cylinder(radius=0.015, height=0.1, sections=16)
    shin.apply_translation((0.0, 0.0, -0.05))
    shin.export(PKG / "meshes" / "shin.obj")
    thigh = trimesh.creation.box((0.03, 0.03, 0.1))
    thigh.apply_translation((0.0, 0.0, -0.05))
    thigh.export(PKG / "meshes" / "thigh.dae")
    parts = [link("pelvis", (0.08, 0.12, 0.04))]
    for side, s in (("l", 1), ("r", -1)):
        parts += [
            link(f"{side}_hip", (0.02, 0.02, 0.02)),
            link(f"{side}_thigh", mesh="package://mesh_bot/meshes/thigh.dae"),
            link(f"{side}_shin", mesh="package://mesh_bot/meshes/shin.obj"),
            link(f"{side}_foot", mesh="package://mesh_bot/meshes/foot.stl"),
            joint(f"{side}_hip_roll", "pelvis", f"{side}_hip", xyz=(0, s * 0.05, -0.03), axis="1 0 0"),
            joint(f"{side}_hip_pitch", f"{side}_hip", f"{side}_thigh"),
            joint(f"{side}_knee", f"{side}_thigh", f"{side}_shin", xyz=(0, 0, -0.1), lower=0.0, upper=2.0),
            joint(f"{side}_ankle", f"{side}_shin", f"{side}_foot", xyz=(0, 0, -0.1)),
        ]
    (PKG / "urdf" / "mesh_bot.urdf").write_text(robot("mesh_bot", *parts))
    (PKG / "package.xml").write_text('<?xml version="1.0"?>\n<package format="2"><name>mesh_bot</name>'
                                     "<version>0.0.0</version><description>passo test robot</description>"
                                     "<maintainer email='x@example.com'>passo</maintainer>"
                                     "<license>BSD</license></package>\n")


if __name__ == "__main__":
    main()
