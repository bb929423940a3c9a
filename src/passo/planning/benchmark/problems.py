"""The built-in benchmark problems (``passo bench --list``) and problem files.

Each :class:`BenchProblem` carries the problem with its *exact* validity function (used by
passo's planners and, one state at a time, by OMPL's), and optionally passo's default set-up
(``default``: the batched sphere check while planning, then the exact re-check of the path).

* ``narrow_passage``: 2D point through a 0.08-wide gap in a wall (analytic check).
* ``rod_hole``: SE(3) rod through a square hole in a wall (analytic check, 31 body points).
* ``arm_box``: the built-in passo-mini humanoid, left arm reaching around a box, the rest of the
  robot standing still; exact coal check (self-collision under the matrix and the box).

A problem file is JSON ``{"world", "robot", "pose": [x, y, yaw], "group", "start", "goal"}``.
"""

from __future__ import annotations

import json
import os
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from passo.errors import FileMissing, InvalidArgument, UnknownName
from passo.planning.problem import MotionProblem
from passo.planning.spaces import RealVectorSpace, SE3Space
from passo.planning.spaces.so3 import quat_from_axis_angle, quat_multiply


@dataclass
class BenchProblem:
    """A benchmark problem.

    Attributes:
        name: its name; problem: with the exact (batch) validity function;
        one: the same validity function for one state (what OMPL calls);
        default: passo's default solve ``(planner, time_limit, seed) -> (solved, time_s,
            checks)``, when it differs from planning with the exact function;
        one_full: the plain exact check of the whole robot (every pair of the matrix, no
            margin), one state: what a straightforward OMPL set-up calls.
    """

    name: str
    problem: MotionProblem
    one: Callable[[np.ndarray], bool]
    default: Callable[[str, float, int], tuple[bool, float, int]] | None = None
    one_full: Callable[[np.ndarray], bool] | None = None
    info: dict[str, Any] = field(default_factory=dict)


def _boxes_free(p: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
    inside = np.all((p[..., None, :] > lo) & (p[..., None, :] < hi), axis=-1)
    return ~np.any(inside, axis=-1)


def narrow_passage() -> BenchProblem:
    lo = np.array([[0.435, -0.1], [0.435, 0.555]])
    hi = np.array([[0.565, 0.445], [0.565, 1.1]])

    def valid(x: np.ndarray) -> np.ndarray:
        return _boxes_free(np.atleast_2d(x), lo, hi)

    sp = RealVectorSpace([0, 0], [1, 1])
    p = MotionProblem(sp, valid, [0.1, 0.1], [0.9, 0.9], cost_threshold=np.inf, name="narrow_passage")
    return BenchProblem("narrow_passage", p, lambda s: bool(valid(s[None])[0]))


def _rod_valid(x: np.ndarray) -> np.ndarray:
    x = np.atleast_2d(x)
    s = np.linspace(-0.15, 0.15, 31)
    v = np.zeros((len(s), 3))
    v[:, 0] = s
    u = x[:, None, 3:6]
    t = 2.0 * np.cross(u, v[None])
    pts = x[:, None, :3] + v[None] + x[:, None, 6:7] * t + np.cross(u, t)
    slab = np.abs(pts[..., 0]) < 0.11
    hole = (np.abs(pts[..., 1]) < 0.26) & (np.abs(pts[..., 2]) < 0.26)
    return ~np.any(slab & ~hole, axis=1)


def rod_hole() -> BenchProblem:
    sp = SE3Space([-1, -1, -1], [1, 1, 1])
    qz = quat_from_axis_angle(np.array([0.0, 0.0, 1.0]), np.pi / 2)
    qy = quat_from_axis_angle(np.array([0.0, 1.0, 0.0]), np.pi / 2)
    start = np.concatenate([[-0.6, 0.6, 0.5], qz])
    goal = np.concatenate([[0.6, 0.6, -0.5], quat_multiply(qy, qz)])  # the straight line hits the wall
    p = MotionProblem(sp, _rod_valid, start, goal, cost_threshold=np.inf, name="rod_hole")
    return BenchProblem("rod_hole", p, lambda s: bool(_rod_valid(s[None])[0]))


ARM_START = (0.0, 0.25, -0.2)
ARM_GOAL = (-2.2, 0.25, -0.6)


def limb_problem(
    robot: Any, world: Any, group: str, pose: Any, start: Any, goal: Any, name: str
) -> BenchProblem:
    """A limb benchmark problem with the exact check and passo's default set-up."""
    from passo.planning.limb import LimbOptions, LimbSetup, plan_limb_motion

    setup = LimbSetup(robot, world, group, base_pose=pose)
    p = setup.problem(start, goal, "exact")
    p.name = name

    def default(planner: str, time_limit: float, seed: int) -> tuple[bool, float, int]:
        plan = plan_limb_motion(setup, start, goal, LimbOptions(
            planner=planner, time_limit=time_limit, simplify=False), rng=seed)
        # to the re-checked path (an OMPL solve has no time parameterization either)
        return plan.status.value == "exact", plan.path_time_s, plan.result.stats.state_checks

    def one_full(x: np.ndarray) -> bool:
        return bool(setup.full.is_free(setup.to_q(x)[0]))

    return BenchProblem(name, p, setup.valid_exact_one, default, one_full,
                        {"robot": robot.name, "group": group, "dof": len(setup.joint_names),
                         "setup_time": setup.setup_time})


def arm_box() -> BenchProblem:
    import pinocchio as pin

    from passo.collision import WorldGeometry
    from passo.planning.limb import group_joints
    from passo.robot import load_robot

    robot = load_robot("passo-mini")
    joints = group_joints(robot, "left_arm")
    mid = 0.5 * (np.array(ARM_START) + np.array(ARM_GOAL))
    d = robot.new_data()
    pin.framesForwardKinematics(robot.model, d, robot.q_from((0, 0, 0), dict(zip(joints, mid))))
    c = d.oMf[robot.frame_id("l_forearm")].translation
    world = WorldGeometry.from_boxes(np.array([[c[0] + 0.03, c[1], c[2], 0.06, 0.16, 0.03]]), 0.01)
    return limb_problem(robot, world, "left_arm", (0.0, 0.0, 0.0), ARM_START, ARM_GOAL, "arm_box")


BUILTIN_PROBLEMS: dict[str, Callable[[], BenchProblem]] = {
    "narrow_passage": narrow_passage,
    "rod_hole": rod_hole,
    "arm_box": arm_box,
}

DESCRIPTIONS = {
    "narrow_passage": "2D point, wall with a 0.08-wide gap (analytic check)",
    "rod_hole": "SE(3) rod through a square hole (analytic check)",
    "arm_box": "passo-mini left arm (3 DoF) around a box, exact coal check",
}


def load_problem(name_or_file: str) -> BenchProblem:
    """A built-in problem by name, or a JSON problem file."""
    if name_or_file in BUILTIN_PROBLEMS:
        return BUILTIN_PROBLEMS[name_or_file]()
    path = Path(name_or_file)
    if path.suffix.lower() != ".json":
        raise UnknownName("benchmark problem", name_or_file, BUILTIN_PROBLEMS)
    if not path.exists():
        raise FileMissing(path, "problem file")
    keys = ("world", "robot", "pose", "group", "start", "goal")
    try:
        d = json.loads(path.read_text(encoding="utf-8"))
    except (json.JSONDecodeError, UnicodeDecodeError) as e:
        raise InvalidArgument(f"{path}: not a JSON problem file ({e})") from e
    if not isinstance(d, dict):
        raise InvalidArgument(f"{path}: a problem file is a JSON object with {', '.join(keys)}")
    missing = [k for k in keys if k not in d]
    if missing:
        raise InvalidArgument(f"{path}: missing {', '.join(missing)}; a problem file has {', '.join(keys)}")
    from passo.validate import FINITE, check_type, check_value

    for k in ("world", "robot", "group"):
        check_type(d[k], f"{path}: {k}", str, "a name or a path (a string)")
    for k, n in (("pose", 3), ("start", None), ("goal", None)):
        v = check_type(d[k], f"{path}: {k}", list, "a list of numbers")
        if n is not None and len(v) != n:
            raise InvalidArgument(f"{path}: {k} must hold {n} numbers (x, y, yaw), got {len(v)}")
        for i, x in enumerate(v):
            check_value(x, f"{path}: {k}[{i}]", FINITE)
    from passo.planning.limb_world import resolve_world
    from passo.robot import load_robot

    robot = load_robot(d["robot"])
    world = resolve_world(d["world"])
    return limb_problem(robot, world, d["group"], d["pose"], d["start"], d["goal"],
                        os.path.splitext(path.name)[0])


def mesh_robot(robot: Any, subdivisions: int = 3) -> Any:
    """``robot`` with every box collision geometry replaced by a triangle mesh of the same box
    (``4^subdivisions × 12`` triangles, a coal ``BVHModelOBBRSS``): the exact check then costs
    what it costs on a robot with mesh collision geometry, as in the issue's anchor."""
    import dataclasses

    import coal
    import trimesh

    gm = robot.collision_model.copy()
    for go in gm.geometryObjects:
        g = go.geometry
        if not isinstance(g, coal.Box):
            continue
        m = trimesh.creation.box(extents=2.0 * np.asarray(g.halfSide))
        for _ in range(subdivisions):
            m = m.subdivide()
        bvh = coal.BVHModelOBBRSS()
        bvh.beginModel(len(m.faces), len(m.vertices))
        bvh.addVertices(np.asarray(m.vertices, dtype=float))
        bvh.addTriangles(np.asarray(m.faces, dtype=np.int64))
        bvh.endModel()
        go.geometry = bvh
    return dataclasses.replace(robot, collision_model=gm, _matrices=robot._matrices)


def arm_box_mesh() -> BenchProblem:
    """``arm_box`` with the robot's collision boxes as triangle meshes (768 triangles each)."""
    base = arm_box()
    setup = base.problem.is_valid.__self__  # type: ignore[attr-defined]
    robot = mesh_robot(setup.robot)
    world = setup.exact.world
    bp = limb_problem(robot, world, "left_arm", (0.0, 0.0, 0.0), ARM_START, ARM_GOAL,
                      "arm_box_mesh")
    return bp


BUILTIN_PROBLEMS["arm_box_mesh"] = arm_box_mesh
DESCRIPTIONS["arm_box_mesh"] = "arm_box with the robot's collision boxes as triangle meshes"


def example_robot_data_dir() -> Path | None:
    """The ``robots`` folder of the PyPI package ``example-robot-data`` (cmeel), if installed."""
    import sys

    for p in sys.path:
        cand = Path(p) / "cmeel.prefix" / "share" / "example-robot-data" / "robots"
        if cand.is_dir():
            return cand
    return None


TALOS_URDF = "talos_data/robots/talos_reduced.urdf"
TALOS_JOINTS = ("arm_left_1_joint", "arm_left_2_joint", "arm_left_3_joint", "arm_left_4_joint")
TALOS_START = (0.0, 0.3, 0.0, -1.6)
TALOS_GOAL = (-1.3, 0.3, 0.0, -1.6)


def talos_arm_box() -> BenchProblem:
    """PAL's Talos (``example-robot-data``: 32 joints, mesh collision geometry) standing, its
    left arm's first four joints (the forearm held forward) swinging across the chest
    around a 12 cm box; the anchor's kind of problem (a mesh humanoid, a 4-DoF arm, a box)."""
    import pinocchio as pin

    from passo.collision import WorldGeometry
    from passo.robot import load_robot

    root = example_robot_data_dir()
    if root is None or not (root / TALOS_URDF).is_file():
        raise FileMissing(Path(TALOS_URDF), "Talos URDF (pip install example-robot-data)")
    robot = load_robot(root / TALOS_URDF, package_paths=[root])
    mid = 0.5 * (np.array(TALOS_START) + np.array(TALOS_GOAL))
    d = robot.new_data()
    pin.framesForwardKinematics(robot.model, d, robot.q_from((0, 0, 0), dict(zip(TALOS_JOINTS, mid))))
    c = d.oMf[robot.frame_id("arm_left_5_link")].translation
    world = WorldGeometry.from_boxes(np.array([[c[0] + 0.05, c[1], c[2], 0.12, 0.12, 0.12]]), 0.01)
    return limb_problem(robot, world, ",".join(TALOS_JOINTS), (0.0, 0.0, 0.0), TALOS_START,
                        TALOS_GOAL, "talos_arm_box")


BUILTIN_PROBLEMS["talos_arm_box"] = talos_arm_box
DESCRIPTIONS["talos_arm_box"] = ("Talos (example-robot-data, mesh collision geometry) 4-DoF left "
                                 "arm around a box, exact coal check")
