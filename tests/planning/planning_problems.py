"""Test problems with analytic validity: a 2D narrow passage, a planar arm around a table, a
rod through a hole in a wall (SE(3)), and an infeasible one.

The planners see obstacles inflated by a margin larger than half a motion-check step plus
half the body sampling step, so that the independent check — true obstacles, bodies sampled
5× denser, motions checked at a 10× finer resolution — must accept every path they return.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from passo.planning import (
    JointGroupSpace,
    MotionProblem,
    MotionValidator,
    RealVectorSpace,
    SE3Space,
)
from passo.planning.spaces.so3 import quat_from_axis_angle


@dataclass
class Case:
    problem: MotionProblem
    exact: object  # (N, d) -> (N,) bool on the true obstacles, dense bodies
    time_limit: float


def boxes_free(p: np.ndarray, boxes: np.ndarray, margin: float) -> np.ndarray:
    """``(...,)`` points ``p (..., k)`` outside every box ``(B, 2k)`` = lo, hi, grown by margin."""
    k = p.shape[-1]
    lo, hi = boxes[:, :k] - margin, boxes[:, k:] + margin
    inside = np.all((p[..., None, :] > lo) & (p[..., None, :] < hi), axis=-1)
    return ~np.any(inside, axis=-1)


# --- 2D narrow passage ----------------------------------------------------------------------

PASSAGE = np.array([[0.45, -0.1, 0.55, 0.46], [0.45, 0.54, 0.55, 1.1]])  # wall, gap 0.46..0.54


def narrow_passage(margin: float = 0.015) -> Case:
    sp = RealVectorSpace([0, 0], [1, 1])

    def valid(x: np.ndarray) -> np.ndarray:
        return boxes_free(np.atleast_2d(x), PASSAGE, margin)

    def exact(x: np.ndarray) -> np.ndarray:
        return boxes_free(np.atleast_2d(x), PASSAGE, 0.0)

    return Case(MotionProblem(sp, valid, [0.1, 0.1], [0.9, 0.9], cost_threshold=np.inf,
                              name="narrow_passage"), exact, 5.0)


def infeasible() -> Case:
    """The goal is walled in."""
    sp = RealVectorSpace([0, 0], [1, 1])
    cage = np.array([[0.6, 0.6, 1.1, 0.65], [0.6, 0.6, 0.65, 1.1]])

    def valid(x: np.ndarray) -> np.ndarray:
        return boxes_free(np.atleast_2d(x), cage, 0.0)

    return Case(MotionProblem(sp, valid, [0.1, 0.1], [0.9, 0.9], cost_threshold=np.inf,
                              name="infeasible"), valid, 0.3)


# --- planar arm around a table ---------------------------------------------------------------

LINKS = np.array([0.4, 0.35, 0.25])
TABLE = np.array([[0.3, -0.04, 1.5, 0.04], [1.3, -1.0, 1.5, 0.04]])  # top, far leg


def arm_points(q: np.ndarray, step: float) -> np.ndarray:
    """``(N, P, 2)`` points along the three links for joint angles ``q (N, 3)``."""
    q = np.atleast_2d(q)
    ang = np.cumsum(q, axis=1)
    dirs = np.stack([np.cos(ang), np.sin(ang)], axis=-1) * LINKS[None, :, None]
    joints = np.concatenate([np.zeros((len(q), 1, 2)), np.cumsum(dirs, axis=1)], axis=1)
    pts = []
    for i, length in enumerate(LINKS):
        t = np.linspace(0, 1, int(np.ceil(length / step)) + 1)
        pts.append(joints[:, i, None, :] + t[None, :, None] * dirs[:, i, None, :])
    return np.concatenate(pts, axis=1)


def arm_table(margin: float = 0.03) -> Case:
    sp = JointGroupSpace(["shoulder", "elbow", "wrist"], [-np.pi, -2.6, -2.6], [np.pi, 2.6, 2.6],
                         continuous=[True, False, False])

    def valid(q: np.ndarray) -> np.ndarray:
        return np.all(boxes_free(arm_points(q, 0.02), TABLE, margin), axis=1)

    def exact(q: np.ndarray) -> np.ndarray:
        return np.all(boxes_free(arm_points(q, 0.004), TABLE, 0.0), axis=1)

    start = [0.6, -0.5, -0.3]  # above the table
    goal = [-0.35, 0.0, 0.0]  # under the table top, in front of the leg
    return Case(MotionProblem(sp, valid, start, goal, cost_threshold=np.inf, name="arm_table"),
                exact, 5.0)


# --- SE(3) rod through a hole ------------------------------------------------------------------

WALL = np.array([[-0.05, -2, -2, 0.05, 2, 2]])
HOLE = 0.32


def rod_points(x: np.ndarray, step: float) -> np.ndarray:
    x = np.atleast_2d(x)
    s = np.linspace(-0.15, 0.15, round(0.3 / step) + 1)
    qv, qw = x[:, 3:6], x[:, 6:7]
    local = np.zeros((len(s), 3))
    local[:, 0] = s
    # rotate (v' = v + 2w(u×v) + 2u×(u×v))
    u = qv[:, None, :]
    v = local[None, :, :]
    t = 2.0 * np.cross(u, v)
    rotated = v + qw[:, None, :] * t + np.cross(u, t)
    return x[:, None, :3] + rotated


def rod_free(x: np.ndarray, step: float, margin: float) -> np.ndarray:
    p = rod_points(x, step)
    in_slab = np.abs(p[..., 0]) < 0.05 + margin
    in_hole = (np.abs(p[..., 1]) < HOLE - margin) & (np.abs(p[..., 2]) < HOLE - margin)
    return ~np.any(in_slab & ~in_hole, axis=1)


def rod_hole(margin: float = 0.06) -> Case:
    sp = SE3Space([-1, -1, -1], [1, 1, 1])
    q0 = quat_from_axis_angle(np.array([0.0, 0.0, 1.0]), np.pi / 2)
    q1 = quat_from_axis_angle(np.array([0.0, 1.0, 0.0]), np.pi / 2)
    start = np.concatenate([[-0.6, 0.3, 0.0], q0])
    goal = np.concatenate([[0.6, -0.3, 0.2], q1])
    return Case(
        MotionProblem(sp, lambda x: rod_free(x, 0.05, margin), start, goal, cost_threshold=np.inf,
                      name="rod_hole"),
        lambda x: rod_free(x, 0.01, 0.0),
        8.0,
    )


def exactly_valid(case: Case, path: np.ndarray) -> bool:
    """The independent check: true obstacles, dense bodies, 10× finer motions."""
    p = case.problem
    v = MotionValidator(p.space, case.exact, resolution=p.resolution / 10, first_chunk=None)
    return v.path_valid(path)
