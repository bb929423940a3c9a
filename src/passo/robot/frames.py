"""Frames: the transform between any two frames at any configuration, and the frame tree.

What ROS' tf gave the thesis (``tf_echo`` for a transform, ``view_frames`` for the tree),
from pinocchio's frame placements. ``world`` is the fixed frame; the robot's root link hangs
from it through the virtual floating joint. The tree is drawn with Graphviz ``dot``.
"""

from __future__ import annotations

import os
import shutil
import subprocess
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
import pinocchio as pin

from passo._io import atomic_path, write_text
from passo.errors import FrameNotFound, InvalidArgument, OutputError

if TYPE_CHECKING:
    from passo.robot.robot import Robot

WORLD = "world"


def frame_names(robot: Robot) -> list[str]:
    """Every frame name: ``world``, the links and the joints."""
    return [WORLD, *robot.link_names, *(j for j in robot.description.joints)]


def _check_q(robot: Robot, q: np.ndarray) -> np.ndarray:
    q = np.asarray(q, float).ravel()
    if q.shape != (robot.nq,):
        raise InvalidArgument(f"configuration has {q.size} values, the robot needs nq = {robot.nq}")
    return q


def world_pose(robot: Robot, q: np.ndarray, frame: str, data: pin.Data | None = None) -> pin.SE3:
    """``T_world_frame`` at configuration ``q``."""
    if frame == WORLD:
        return pin.SE3.Identity()
    if not robot.model.existFrame(frame):
        raise FrameNotFound(frame, frame_names(robot))
    data = data if data is not None else robot.new_data()
    pin.forwardKinematics(robot.model, data, _check_q(robot, q))
    return pin.updateFramePlacement(robot.model, data, robot.model.getFrameId(frame)).copy()


def transform(robot: Robot, q: np.ndarray, frame_a: str, frame_b: str) -> pin.SE3:
    """``T_a_b``: the pose of ``frame_b`` in ``frame_a`` at ``q`` (maps b coordinates to a).

    ``T_a_b = T_world_a⁻¹ · T_world_b``.
    """
    data = robot.new_data()
    return world_pose(robot, q, frame_a, data).actInv(world_pose(robot, q, frame_b, data))


def frame_tree_dot(robot: Robot, q: np.ndarray | None = None) -> str:
    """The link tree as Graphviz dot (like tf's ``view_frames``), each edge labelled with its
    joint, type and the child's offset from its parent at ``q`` (default: standing)."""
    q = robot.q_standing if q is None else _check_q(robot, q)
    data = robot.new_data()
    pin.forwardKinematics(robot.model, data, q)
    pin.updateFramePlacements(robot.model, data)
    desc = robot.description

    def pose(link: str) -> pin.SE3:
        return data.oMf[robot.model.getFrameId(link)]

    lines = [f'digraph "{robot.name}" {{', '  rankdir=TB;',
             '  node [shape=ellipse, style=filled, fillcolor="#e8eef7", fontname="Helvetica"];',
             '  edge [fontname="Helvetica", fontsize=9];',
             f'  "{WORLD}" [fillcolor="#f7e8c8"];']
    root_xyz = [round(float(v), 3) + 0.0 for v in pose(desc.root).translation]
    lines.append(f'  "{WORLD}" -> "{desc.root}" [label="virtual_joint (floating)\\n'
                 f'xyz {root_xyz[0]:.3f} {root_xyz[1]:.3f} {root_xyz[2]:.3f}"];')
    for j in desc.joints.values():
        T = pose(j.parent).actInv(pose(j.child))
        x, y, z = (round(float(v), 3) + 0.0 for v in T.translation)
        lines.append(f'  "{j.parent}" -> "{j.child}" [label="{j.name} ({j.type})\\n'
                     f'xyz {x:.3f} {y:.3f} {z:.3f}"];')
    lines.append("}")
    return "\n".join(lines) + "\n"


def write_frame_tree(robot: Robot, path: str | os.PathLike[str], q: np.ndarray | None = None) -> Path:
    """Write the frame tree as ``.dot``, or render it with Graphviz as ``.png``/``.svg``/``.pdf``."""
    out = Path(path)
    dot_text = frame_tree_dot(robot, q)
    fmt = out.suffix.lower().lstrip(".")
    if fmt in ("dot", "gv"):
        write_text(out, dot_text)
        return out
    if fmt not in ("png", "svg", "pdf"):
        raise InvalidArgument(f"frame tree output {out} must end in .dot, .png, .svg or .pdf")
    exe = shutil.which("dot")
    if exe is None:
        raise OutputError("Graphviz 'dot' is not installed; install graphviz or write a .dot file")
    with atomic_path(out) as tmp:
        proc = subprocess.run([exe, f"-T{fmt}", "-o", str(tmp)], input=dot_text, text=True,
                              capture_output=True, check=False)
        if proc.returncode != 0:
            raise OutputError(f"Graphviz dot failed: {proc.stderr.strip()}")
    return out
