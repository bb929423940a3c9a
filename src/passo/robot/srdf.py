"""The planning description: groups, named states, the virtual joint and the self-collision
matrix, written and read as MoveIt's SRDF.

What the Arm Navigation Wizard / MoveIt Setup Assistant produce for a robot, made
automatically from the humanoid description: a chain group per leg (pelvis → foot) and arm
(shoulder's parent → hand), the ``head`` group, and ``whole_body`` with every actuated
joint; the ``standing`` group state; a floating ``virtual_joint`` from ``world`` to the root
link; ``disable_collisions`` entries with their reasons (:mod:`passo.robot.self_collision`).
The SRDF elements used are MoveIt's: ``group`` (``chain``, ``joint``, ``link``),
``group_state``, ``virtual_joint``, ``disable_collisions``.
"""

from __future__ import annotations

import os
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from passo._io import write_text
from passo.errors import FileMissing, FrameNotFound, URDFError
from passo.robot.self_collision import (
    REASONS,
    SelfCollisionMatrix,
    compute_self_collision_matrix,
    pair,
)

if TYPE_CHECKING:
    from passo.robot.robot import Robot

__all__ = [
    "PlanningDescription",
    "PlanningGroup",
    "SelfCollisionMatrix",
    "VirtualJoint",
    "chain_joints",
    "planning_description",
    "planning_groups",
    "read_srdf",
    "write_srdf",
]


@dataclass(frozen=True)
class PlanningGroup:
    """A planning group: its actuated joints in order, and the chain it was made from, if any."""

    name: str
    joints: tuple[str, ...]
    chain: tuple[str, str] | None = None  # (base link, tip link)


@dataclass(frozen=True)
class VirtualJoint:
    """MoveIt's virtual joint between a fixed frame and the robot's root link."""

    name: str = "virtual_joint"
    type: str = "floating"
    parent_frame: str = "world"
    child_link: str = ""


@dataclass
class PlanningDescription:
    """What an SRDF holds."""

    robot_name: str
    groups: dict[str, PlanningGroup]
    group_states: dict[str, tuple[str, dict[str, float]]]  # name → (group, {joint: value})
    virtual_joint: VirtualJoint
    matrix: SelfCollisionMatrix = field(default_factory=lambda: SelfCollisionMatrix(()))


def chain_joints(robot: Robot, base: str, tip: str) -> tuple[str, ...]:
    """The actuated joints from link ``base`` down to link ``tip``."""
    desc = robot.description
    for lk in (base, tip):
        if lk not in desc.links:
            raise FrameNotFound(lk, desc.links, kind="link")
    path = desc.path_to_root(tip)
    names = [j.name for j in path]
    parents = [j.parent for j in path]
    if base != tip and base not in parents:
        raise URDFError(f"link {base!r} is not above {tip!r}; a chain goes from a base link down to a tip")
    start = parents.index(base) if base != tip else len(path)
    return tuple(n for n in names[start:] if n in robot.joint_names)


def planning_groups(robot: Robot) -> dict[str, PlanningGroup]:
    """The groups of a humanoid: ``left_leg``, ``right_leg``, ``left_arm``, ``right_arm``,
    ``head`` (those that exist) and ``whole_body``."""
    spec = robot.humanoid
    groups: dict[str, PlanningGroup] = {}
    if spec is not None:
        for name in ("left_leg", "right_leg", "left_arm", "right_arm", "head"):
            if name not in spec.chains:
                continue
            base, tip = spec.chains[name]
            joints = chain_joints(robot, base, tip)
            if joints:
                groups[name] = PlanningGroup(name, joints, (base, tip))
    groups["whole_body"] = PlanningGroup("whole_body", tuple(robot.joint_names))
    return groups


def planning_description(
    robot: Robot, *, samples: int = 10_000, rng: np.random.Generator | None = None
) -> PlanningDescription:
    """The full planning description of ``robot`` (runs the self-collision sampling)."""
    states = {}
    if robot.humanoid is not None:
        states["standing"] = ("whole_body", dict(robot.humanoid.standing))
    return PlanningDescription(
        robot_name=robot.name,
        groups=planning_groups(robot),
        group_states=states,
        virtual_joint=VirtualJoint(child_link=robot.description.root),
        matrix=compute_self_collision_matrix(robot, samples=samples, rng=rng),
    )


def srdf_text(pd: PlanningDescription) -> str:
    """The SRDF XML of a planning description."""
    root = ET.Element("robot", name=pd.robot_name)
    root.append(ET.Comment(" written by passo: groups, states, virtual joint and the "
                           f"self-collision matrix ({pd.matrix.samples} random samples) "))
    for g in pd.groups.values():
        el = ET.SubElement(root, "group", name=g.name)
        if g.chain is not None:
            ET.SubElement(el, "chain", base_link=g.chain[0], tip_link=g.chain[1])
        else:
            for j in g.joints:
                ET.SubElement(el, "joint", name=j)
    for name, (group, values) in pd.group_states.items():
        el = ET.SubElement(root, "group_state", name=name, group=group)
        for j, v in values.items():
            ET.SubElement(el, "joint", name=j, value=repr(float(v)))
    vj = pd.virtual_joint
    ET.SubElement(root, "virtual_joint", name=vj.name, type=vj.type, parent_frame=vj.parent_frame,
                  child_link=vj.child_link)
    for (a, b), reason in sorted(pd.matrix.disabled.items()):
        ET.SubElement(root, "disable_collisions", link1=a, link2=b, reason=reason)
    ET.indent(root, space="    ")
    return '<?xml version="1.0" ?>\n' + ET.tostring(root, encoding="unicode") + "\n"


def write_srdf(path: str | os.PathLike[str], pd: PlanningDescription) -> None:
    """Write ``pd`` as an SRDF file (atomically)."""
    write_text(path, srdf_text(pd))


def read_srdf(path: str | os.PathLike[str], robot: Robot | None = None) -> PlanningDescription:
    """Read an SRDF file; with ``robot``, chains become joint lists and names are checked.

    Raises:
        FileMissing: no such file.
        URDFError: malformed XML or an element without a required attribute.
        FrameNotFound: (with ``robot``) a link or joint the robot does not have.
    """
    p = Path(path)
    if not p.is_file():
        raise FileMissing(p, what="SRDF file")
    try:
        parser = ET.XMLParser(target=ET.TreeBuilder(insert_comments=True))
        root = ET.fromstring(p.read_text(), parser=parser)
    except ET.ParseError as e:
        raise URDFError(f"{p} is not well-formed XML ({e}); fix the SRDF") from e
    if root.tag != "robot":
        raise URDFError(f"{p}: the top element is <{root.tag}>, an SRDF starts with <robot name=...>")

    def need(el: ET.Element, key: str) -> str:
        v = el.get(key)
        if v is None:
            raise URDFError(f"{p}: <{el.tag}> has no {key!r} attribute")
        return v

    groups: dict[str, PlanningGroup] = {}
    for g in root.findall("group"):
        name = need(g, "name")
        chain_el = g.find("chain")
        chain = (need(chain_el, "base_link"), need(chain_el, "tip_link")) if chain_el is not None else None
        joints = [need(j, "name") for j in g.findall("joint")]
        if robot is not None:
            if chain is not None:
                joints = list(chain_joints(robot, *chain)) + joints
            for sub in g.findall("group"):
                joints += list(groups[need(sub, "name")].joints) if need(sub, "name") in groups else []
            for j in joints:
                if j not in robot.joint_names:
                    raise FrameNotFound(j, robot.joint_names, kind="joint")
        groups[name] = PlanningGroup(name, tuple(joints), chain)
    states = {}
    for s in root.findall("group_state"):
        states[need(s, "name")] = (need(s, "group"), {need(j, "name"): float(need(j, "value").split()[0])
                                                       for j in s.findall("joint")})
    vj_el = root.find("virtual_joint")
    vj = VirtualJoint() if vj_el is None else VirtualJoint(
        need(vj_el, "name"), need(vj_el, "type"), need(vj_el, "parent_frame"), need(vj_el, "child_link"))
    disabled = {}
    links: set[str] = set()
    for d in root.findall("disable_collisions"):
        a, b = need(d, "link1"), need(d, "link2")
        reason = d.get("reason", "User")
        disabled[pair(a, b)] = reason if reason in REASONS else "User"
        links.update((a, b))
    if robot is not None:
        geom_links = set(robot.geometry_link())
        for lk in links:
            if lk not in robot.description.links:
                raise FrameNotFound(lk, robot.description.links, kind="link")
        links = geom_links | links
    samples = 0
    for c in root.iter():
        if c.tag is ET.Comment and c.text and "random samples" in c.text:
            digits = c.text.rsplit("(", 1)[-1].split()[0]
            samples = int(digits) if digits.isdigit() else 0
    matrix = SelfCollisionMatrix(tuple(sorted(links)), disabled, samples)
    return PlanningDescription(need(root, "name"), groups, states, vj, matrix)
