"""The robot: a URDF/xacro loaded into pinocchio and coal, with its humanoid description.

``load_robot`` reads and checks the file (:mod:`passo.robot.urdf`), builds the pinocchio
model with a free-flyer root joint (the virtual floating joint between the world and the
URDF's root link: the thesis' ``multi_dof_joints``, MoveIt's ``virtual_joint``), the coal
collision and visual geometry, and finds the humanoid description
(:mod:`passo.robot.humanoid`) and the standing configuration (:mod:`passo.robot.standing`).
"""

from __future__ import annotations

import math
import os
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np
import pinocchio as pin

from passo.errors import FrameNotFound, InvalidArgument, NotAHumanoid
from passo.progress import note
from passo.robot.humanoid import HumanoidSpec
from passo.robot.loaded_check import ROOT_JOINT, build_models, compare_with_urdf
from passo.robot.mesh_axes import apply_up_axis, has_turned_collada
from passo.robot.urdf import URDFDescription, read_urdf

__all__ = ["ROOT_JOINT", "Robot", "load_robot"]


@dataclass
class Robot:
    """A loaded robot (see ``docs/interfaces.md``); build it with :func:`load_robot`."""

    name: str
    urdf_path: Path
    description: URDFDescription
    model: pin.Model
    collision_model: pin.GeometryModel
    visual_model: pin.GeometryModel
    joint_names: list[str]
    joint_types: dict[str, str]
    lower: np.ndarray
    upper: np.ndarray
    velocity_limit: np.ndarray
    effort_limit: np.ndarray
    package_paths: list[Path] = field(default_factory=list)
    collada_up_axis: bool = False  # True: y-up/x-up COLLADA meshes were turned z-up (passo.robot.mesh_axes)
    humanoid: HumanoidSpec | None = None  # set by load_robot (None with humanoid=False)
    q_standing: np.ndarray = field(default_factory=lambda: np.zeros(0))
    _matrices: dict[tuple[int, int], Any] = field(default_factory=dict, repr=False)
    _index_cache: dict[str, np.ndarray] = field(default_factory=dict, repr=False)

    def self_collision_matrix(self, *, samples: int = 10_000, seed: int = 0) -> Any:
        """The self-collision matrix (:class:`passo.robot.srdf.SelfCollisionMatrix`),
        computed once per ``(samples, seed)`` and cached on the robot."""
        from passo.robot.self_collision import compute_self_collision_matrix

        key = (int(samples), int(seed))
        if key not in self._matrices:
            self._matrices[key] = compute_self_collision_matrix(
                self, samples=samples, rng=np.random.default_rng(seed))
        return self._matrices[key]

    def __repr__(self) -> str:
        return (f"Robot({self.name!r}, {len(self.joint_names)} joints, nq={self.nq}, "
                f"urdf={str(self.urdf_path)!r})")

    # --- indices ------------------------------------------------------------------------

    @property
    def nq(self) -> int:
        return int(self.model.nq)

    @property
    def nv(self) -> int:
        return int(self.model.nv)

    @property
    def link_names(self) -> list[str]:
        """Every URDF link name (each is a pinocchio BODY frame)."""
        return list(self.description.links)

    def joint_q_index(self, name: str) -> int:
        """Index in ``q`` of a one-DoF joint."""
        if not self.model.existJointName(name) or name == ROOT_JOINT:
            raise FrameNotFound(name, self.joint_names, kind="joint")
        return int(self.model.joints[self.model.getJointId(name)].idx_q)

    def joint_v_index(self, name: str) -> int:
        """Index in ``v`` of a one-DoF joint."""
        if not self.model.existJointName(name) or name == ROOT_JOINT:
            raise FrameNotFound(name, self.joint_names, kind="joint")
        return int(self.model.joints[self.model.getJointId(name)].idx_v)

    def frame_id(self, name: str) -> int:
        """The pinocchio frame id of a link, joint or other frame name."""
        if not self.model.existFrame(name):
            raise FrameNotFound(name, [f.name for f in self.model.frames])
        return int(self.model.getFrameId(name))

    def geometry_link(self, geom_model: pin.GeometryModel | None = None) -> list[str]:
        """For each geometry object (in order), the name of the link it belongs to."""
        gm = geom_model if geom_model is not None else self.collision_model
        return [self.model.frames[o.parentFrame].name for o in gm.geometryObjects]

    # --- configurations -----------------------------------------------------------------

    def new_data(self) -> pin.Data:
        """A fresh ``pin.Data`` for this model."""
        return self.model.createData()

    def neutral(self) -> np.ndarray:
        """Root at the origin, every joint at 0 clipped into its limits."""
        q = pin.neutral(self.model)
        return np.clip(q, self.model.lowerPositionLimit, self.model.upperPositionLimit) if self.nq > 7 else q

    def joints_vector(self, q: np.ndarray) -> np.ndarray:
        """The actuated joints' values of ``q``, in :attr:`joint_names` order."""
        return np.asarray(q)[self._iq]

    def q_from(self, base_pose: Sequence[float] | np.ndarray,
               joints: Mapping[str, float] | Sequence[float] | np.ndarray | None = None) -> np.ndarray:
        """A configuration from a base pose and joint values.

        Args:
            base_pose: ``(x, y, yaw)`` — the robot standing with its feet' midpoint at (x, y)
                on the floor z = 0, turned by yaw [rad] (the standing height); or
                ``(x, y, z, qx, qy, qz, qw)`` — the root link's world pose.
            joints: a ``{joint: value}`` dict (joints not named keep their standing value) or
                a vector in :attr:`joint_names` order; ``None`` keeps the standing joints.
        """
        pose = np.asarray(base_pose, float).ravel()
        q = self.q_standing.copy()
        if pose.size == 3:
            x, y, yaw = pose
            R = pin.utils.rpyToMatrix(0.0, 0.0, float(yaw))
            M0 = pin.XYZQUATToSE3(self.q_standing[:7])
            M = pin.SE3(R, np.array([x, y, 0.0])) * M0
            q[:7] = pin.SE3ToXYZQUAT(M)
        elif pose.size == 7:
            quat = pose[3:]
            n = np.linalg.norm(quat)
            if not math.isfinite(n) or n < 1e-9:
                raise InvalidArgument(f"base quaternion {quat.tolist()} is not a rotation")
            q[:3] = pose[:3]
            q[3:7] = quat / n
        else:
            raise InvalidArgument(f"base pose needs 3 (x, y, yaw) or 7 (x, y, z, qx, qy, qz, qw) "
                                  f"numbers, got {pose.size}")
        if joints is None:
            return q
        if isinstance(joints, Mapping):
            for name, value in joints.items():
                q[self.joint_q_index(name)] = float(value)
            return q
        vals = np.asarray(joints, float).ravel()
        if vals.size != len(self.joint_names):
            raise InvalidArgument(f"{len(self.joint_names)} joint values needed "
                                  f"({', '.join(self.joint_names)}), got {vals.size}")
        q[self._iq] = vals
        return q

    @property
    def _iq(self) -> np.ndarray:
        """The ``q`` indices of :attr:`joint_names` (computed once)."""
        cached = self._index_cache.get("q")
        if cached is None or len(cached) != len(self.joint_names):
            cached = np.array([self.joint_q_index(n) for n in self.joint_names], dtype=int)
            self._index_cache["q"] = cached
        return cached

    @property
    def joint_q_indices(self) -> np.ndarray:
        """``(n,)`` indices in ``q`` of the actuated joints, in :attr:`joint_names` order."""
        return self._iq.copy()

    @property
    def joint_v_indices(self) -> np.ndarray:
        """``(n,)`` indices in ``v`` of the actuated joints, in :attr:`joint_names` order."""
        return np.array([self.joint_v_index(n) for n in self.joint_names], dtype=int)


def _build(desc: URDFDescription, package_paths: list[Path], *, collada_up_axis: bool = False) -> Robot:
    model, collision, visual, noise = build_models(desc)
    if not collada_up_axis:  # the second build (COLLADA turned) loads the same elements
        for line in compare_with_urdf(desc, model, collision, visual, noise):
            desc.warnings.append(line)
            note(line)
    if collision.ngeoms == 0 and visual.ngeoms > 0:
        # a URDF with visuals only (Alexander's lower body, the human model): check collisions
        # with what it shows rather than with nothing
        collision = visual.copy()
    turned = 0
    if collada_up_axis:  # COLLADA meshes declared y-up / x-up turned z-up (see load_robot)
        turned = sum(apply_up_axis(geom) for geom in (collision, visual))
    names, lower, upper, vel, eff = [], [], [], [], []
    for jid in range(2, model.njoints):
        jm = model.joints[jid]
        if jm.nq != 1:
            continue  # planar/floating joints inside the robot: kept in q, not "actuated joints"
        name = model.names[jid]
        names.append(name)
        lower.append(model.lowerPositionLimit[jm.idx_q])
        upper.append(model.upperPositionLimit[jm.idx_q])
        vel.append(model.velocityLimit[jm.idx_v])
        eff.append(model.effortLimit[jm.idx_v])
    types = {n: j.type for n, j in desc.joints.items()}
    return Robot(
        name=desc.name, urdf_path=desc.path, description=desc, model=model, collision_model=collision,
        visual_model=visual, joint_names=names, joint_types=types, lower=np.array(lower),
        upper=np.array(upper), velocity_limit=np.array(vel), effort_limit=np.array(eff),
        package_paths=package_paths, collada_up_axis=turned > 0,
    )


def load_robot(
    source: str | os.PathLike[str],
    *,
    package_paths: Sequence[str | os.PathLike[str]] = (),
    overrides: Mapping[str, Any] | str | os.PathLike[str] | None = None,
    xacro_args: Mapping[str, str] | None = None,
    humanoid: bool = True,
) -> Robot:
    """Load a robot from a URDF or xacro file or a built-in name.

    Args:
        source: a ``.urdf``/``.xacro`` path or a name from
            :data:`passo.robot.builtin.BUILTIN_ROBOTS`.
        package_paths: folders for ``package://`` URIs (before ``ROS_PACKAGE_PATH`` and the
            folders above the file).
        overrides: what the humanoid description cannot infer, as a dict or a TOML file
            (see :mod:`passo.robot.overrides`).
        xacro_args: values for a xacro file's ``xacro:arg`` arguments.
        humanoid: find the humanoid description (set ``False`` for arms, test rigs…; then
            ``robot.humanoid`` is ``None`` and ``q_standing`` is the neutral configuration).

    Raises:
        UnknownName, FileMissing, URDFError, PackageNotFound, NotAHumanoid.
    """
    from passo.robot.builtin import BUILTIN_ROBOTS, builtin_robot_path
    from passo.robot.description import describe_humanoid
    from passo.robot.overrides import load_overrides

    text = os.fspath(source)
    path = Path(text).expanduser()
    if not path.exists() and text in BUILTIN_ROBOTS:
        path = builtin_robot_path(text)
    elif not path.exists() and "/" not in text and not path.suffix:
        from passo.errors import UnknownName

        raise UnknownName("robot (not a file, nor a built-in robot)", text, BUILTIN_ROBOTS)
    pkg = [Path(p).expanduser().resolve() for p in package_paths]
    desc = read_urdf(path, package_paths=pkg, xacro_args=xacro_args)
    robot = _build(desc, pkg)
    if humanoid:
        over = load_overrides(overrides)
        spec: HumanoidSpec | None = None
        q: np.ndarray | None = None
        error: NotAHumanoid | None = None
        try:
            spec, q = describe_humanoid(robot, over)
        except NotAHumanoid as e:
            error = e
            spec, q = _describe_turned(robot, over)
            if spec is not None:
                error = None
        if (spec is None or _feet_turned(spec)) and has_turned_collada(robot.collision_model, robot.visual_model):
            # ROS tools draw COLLADA meshes raw (their declared up axis ignored) and most files
            # are made for that; some (iCub's) are only right turned as declared: take that
            # reading when the raw one gives no humanoid or feet wider than long.
            turned = _build(desc, pkg, collada_up_axis=True)
            try:
                spec2, q2 = describe_humanoid(turned, over)
            except NotAHumanoid:
                spec2 = None
            if spec2 is not None and not _feet_turned(spec2):
                desc.warnings.append("COLLADA meshes turned to z up as their files declare (<up_axis>): "
                                     "read raw, the robot's feet would be wider than long")
                robot, spec, q, error = turned, spec2, q2, None
        if error is not None:
            raise _without_geometry(desc, error)
        assert spec is not None and q is not None
        from passo.robot.leg_clearance import LegClearance

        robot.humanoid, robot.q_standing = replace(spec, leg_clearance=LegClearance(robot)), q
    else:
        robot.q_standing = robot.neutral()
    return robot


def _without_geometry(desc: URDFDescription, error: NotAHumanoid) -> NotAHumanoid:
    """``error``, or a clearer one when chain ends that could be feet have no geometry at all.

    A rigid body is an actuated joint's child link with the links fixed to it; one that ends a
    chain of ≥ 3 actuated joints from the root (no actuated joint below it) and has neither
    collision nor visual geometry cannot be found as a foot, since feet and soles are read
    from geometry.
    """
    moving = {j.child: j for j in desc.joints.values() if j.type != "fixed"}
    kids = desc.children

    def body(link: str) -> tuple[list[str], bool]:
        links, ends = [link], True
        stack = [link]
        while stack:
            for j in kids[stack.pop()]:
                if j.type == "fixed":
                    links.append(j.child)
                    stack.append(j.child)
                else:
                    ends = False
        return links, ends

    bare = []
    for link in moving:
        links, ends = body(link)
        depth = sum(j.type != "fixed" for j in desc.path_to_root(link))
        if ends and depth >= 3 and not any(desc.links[n].n_collision or desc.links[n].n_visual for n in links):
            bare.append(link)
    if not bare:
        return error
    which = ", ".join(repr(n) for n in sorted(bare))
    return NotAHumanoid(
        f"link(s) {which} end a chain of 3 or more moving joints from the root but have no "
        "<collision> and no <visual> geometry, so passo cannot find them as feet (feet and soles "
        "are read from their geometry); give each foot a <collision> shaped like its sole")


def _feet_turned(spec: HumanoidSpec) -> bool:
    """A sole wider than long: the foot's geometry lies across the heading."""
    return any(leg.sole_size[0] < leg.sole_size[1] for leg in spec.legs.values())


UP_AXES = {"+y": pin.utils.rotate("x", np.pi / 2), "-y": pin.utils.rotate("x", -np.pi / 2),
           "+x": pin.utils.rotate("y", -np.pi / 2), "-x": pin.utils.rotate("y", np.pi / 2),
           "-z": pin.utils.rotate("x", np.pi)}
"""World ← root rotations that put each other root axis up, tried when z-up finds no humanoid."""


def _describe_turned(robot: Robot, over: dict[str, Any]) -> tuple[HumanoidSpec | None, np.ndarray | None]:
    """The humanoid read with another root axis up (a model drawn y-up), or ``(None, None)``."""
    from passo.robot.description import describe_humanoid

    for up, R in UP_AXES.items():
        try:
            spec, q = describe_humanoid(robot, over, base_rotation=R)
        except NotAHumanoid:
            continue
        robot.description.warnings.append(f"the legs do not hang along the root's -z at q = 0: the "
                                          f"robot is read with its root's {up} axis up")
        return spec, q
    return None, None
