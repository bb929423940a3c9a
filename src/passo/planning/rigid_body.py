"""Rigid-body problems, OMPL.app style: a mesh moving in SE(2) or SE(3) among the world's voxels.

The body is a triangle mesh (a coal ``BVHModelOBBRSS``), the world the occupied voxels of a
:class:`passo.world.World` (a ``coal.OcTree``). The batched check first asks a KD-tree of the
voxel centres (scipy) for every state at once whether the body's bounding sphere clears all
voxels — those states are free for sure — and runs coal's exact mesh–octree test only for the
rest, so a batch of states costs one vectorized query plus the few exact tests near obstacles.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from scipy.spatial import cKDTree

from passo.errors import InvalidArgument
from passo.planning.problem import MotionProblem
from passo.planning.spaces.compound import SE2Space, SE3Space


def _bvh(mesh: Any) -> Any:
    import coal

    v = np.asarray(mesh.vertices, dtype=float)
    f = np.asarray(mesh.faces, dtype=np.int64)
    if len(v) == 0 or len(f) == 0:
        raise InvalidArgument("the rigid body mesh is empty; give a mesh with triangles")
    b = coal.BVHModelOBBRSS()
    b.beginModel(len(f), len(v))
    b.addVertices(v)
    b.addTriangles(f)
    b.endModel()
    return b


def _rotation(states: np.ndarray, planar: bool) -> np.ndarray:
    """``(N, 3, 3)`` rotation matrices of SE(2) (yaw) or SE(3) (qx, qy, qz, qw) states."""
    if planar:
        c, s = np.cos(states[:, 2]), np.sin(states[:, 2])
        R = np.zeros((len(states), 3, 3))
        R[:, 0, 0], R[:, 0, 1], R[:, 1, 0], R[:, 1, 1], R[:, 2, 2] = c, -s, s, c, 1.0
        return R
    x, y, z, w = states[:, 3], states[:, 4], states[:, 5], states[:, 6]
    return np.stack([
        np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)], -1),
        np.stack([2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)], -1),
        np.stack([2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)], -1),
    ], axis=1)


class RigidBodySetup:
    """A rigid body among a world's occupied voxels.

    Args:
        body: a ``trimesh.Trimesh`` in the body frame [m].
        world: a :class:`passo.world.World` or :class:`passo.collision.WorldGeometry`.
        low, high: position bounds, ``(2,)`` for SE(2) or ``(3,)`` for SE(3) [m].
        z: the body's height for SE(2) problems [m].
    """

    def __init__(self, body: Any, world: Any, low: Sequence[float], high: Sequence[float],
                 *, z: float = 0.0) -> None:
        import coal

        from passo.collision import WorldGeometry

        self.planar = len(low) == 2
        if len(low) not in (2, 3) or len(high) != len(low):
            raise InvalidArgument("give 2 (SE(2)) or 3 (SE(3)) position bounds for low and high")
        self.space = SE2Space(low, high) if self.planar else SE3Space(low, high)
        self.z = float(z)
        self.geometry = _bvh(body)
        v = np.asarray(body.vertices, dtype=float)
        self.center = 0.5 * (v.min(axis=0) + v.max(axis=0))
        self.radius = float(np.max(np.linalg.norm(v - self.center, axis=1)))
        wg = WorldGeometry.from_world(world)
        self.octree = wg.coal_octree()
        self.half_cell = 0.5 * np.sqrt(3.0) * wg.resolution
        self.kd = cKDTree(wg.centers) if len(wg.centers) else None
        self._identity = coal.Transform3s()
        self.exact_checks = 0

    def poses(self, states: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``(R (N,3,3), p (N,3))`` body poses of states."""
        s = np.atleast_2d(states)
        R = _rotation(s, self.planar)
        p = np.column_stack([s[:, :2], np.full(len(s), self.z)]) if self.planar else s[:, :3].copy()
        return R, p

    def exact_free(self, R: np.ndarray, p: np.ndarray) -> bool:
        """coal's exact mesh–octree test of one pose."""
        import coal

        if self.octree is None:
            return True
        self.exact_checks += 1
        req, res = coal.CollisionRequest(), coal.CollisionResult()
        tf = coal.Transform3s(np.ascontiguousarray(R), np.ascontiguousarray(p))
        return not coal.collide(self.geometry, tf, self.octree, self._identity, req, res)

    def is_valid(self, states: np.ndarray) -> np.ndarray:
        """Batched check: KD-tree clearance of the bounding sphere, exact test for the rest."""
        R, p = self.poses(states)
        if self.kd is None:
            return np.ones(len(p), bool)
        c = p + np.einsum("nij,j->ni", R, self.center)
        d, _ = self.kd.query(c, distance_upper_bound=self.radius + self.half_cell + 1e-9)
        free = np.isinf(d)
        for i in np.nonzero(~free)[0]:
            free[i] = self.exact_free(R[i], p[i])
        return free

    def is_valid_exact(self, states: np.ndarray) -> np.ndarray:
        """The exact test for every state (one at a time)."""
        R, p = self.poses(states)
        return np.array([self.exact_free(R[i], p[i]) for i in range(len(p))], dtype=bool)

    def problem(self, start: Sequence[float], goal: Sequence[float], **kw: Any) -> MotionProblem:
        """The :class:`MotionProblem` (start and goal checked: raises when they collide)."""
        p = MotionProblem(self.space, self.is_valid, np.asarray(start, float),
                          np.asarray(goal, float), cost_threshold=np.inf, name="rigid_body", **kw)
        p.check()
        return p
