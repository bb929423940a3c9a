"""Exact collision checks of a robot against itself and the world (coal through pinocchio).

The robot's collision geometry (a ``pin.GeometryModel`` of coal shapes and meshes) gets one
more object, the world's occupied voxels as a ``coal.OcTree`` fixed to the universe. The pairs
tested are

* **self**: every two geometries on different links whose link pair the allowed-collision
  matrix does not disable (:mod:`passo.collision.acm`);
* **world**: every robot geometry against the octree.

``pin.computeCollisions`` runs forward kinematics, places the geometries and runs coal's
narrow phase (GJK/EPA, octree traversal) for all pairs in C++; ``pin.computeDistances`` gives the
separation and closest points of each pair — I-COLLIDE's answer for the pairs that do not touch
(Cohen et al. 1995; coal is the FCL line: Pan, Chitta & Manocha 2012).
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pinocchio as pin

from passo.collision.acm import disabled_link_pairs, geometry_links, robot_acm
from passo.collision.report import WORLD, CollisionReport, DistanceReport, PairDistance
from passo.collision.world_geometry import WorldGeometry
from passo.errors import InvalidArgument


class RobotCollisionChecker:
    """Exact self- and world-collision checks of one robot.

    Args:
        robot: a :class:`passo.robot.Robot` (anything with ``.model`` and ``.collision_model``).
        world: a :class:`passo.world.World` or :class:`WorldGeometry`, or ``None`` (self only).
        acm: the allowed-collision matrix (see :func:`~passo.collision.acm.disabled_link_pairs`);
            ``None`` takes ``robot.self_collision_matrix`` when the robot has one, else
            disables adjacent links only.
        floor_z: drop world voxels whose centre is below this height [m] (the floor the robot
            stands on); ``None`` keeps all.
        security_margin: pairs closer than this count as colliding [m].

    Attributes:
        model, geom_model: pinocchio models (the octree is the last geometry when a world is set).
        self_pairs, world_pairs: ``(link_a, link_b)`` of each tested pair, by kind.
        disabled: link pairs the self check skips.
    """

    def __init__(
        self,
        robot: Any,
        world: Any = None,
        acm: Any = None,
        *,
        floor_z: float | None = None,
        security_margin: float = 0.0,
    ) -> None:
        if not np.isfinite(security_margin) or security_margin < 0:
            raise InvalidArgument(f"security_margin must be ≥ 0 [m], got {security_margin}")
        self.robot = robot
        self.model: pin.Model = robot.model
        self.data = self.model.createData()
        self.geom_model: pin.GeometryModel = robot.collision_model.copy()
        n_robot = self.geom_model.ngeoms
        self.links = geometry_links(self.model, self.geom_model)
        acm = robot_acm(robot, acm)
        self.disabled = disabled_link_pairs(acm, self.model, self.geom_model)

        self.world: WorldGeometry | None = None
        self._voxel_tree: Any = None
        if world is not None:
            wg = WorldGeometry.from_world(world)
            if floor_z is not None:
                wg = wg.above(floor_z)
            self.world = wg
        octree = self.world.coal_octree() if self.world is not None else None

        pairs: list[tuple[int, int]] = []
        for i in range(n_robot):
            for j in range(i + 1, n_robot):
                a, b = self.links[i], self.links[j]
                if a != b and frozenset((a, b)) not in self.disabled:
                    pairs.append((i, j))
        self._n_self = len(pairs)
        if octree is not None:
            w = self.geom_model.addGeometryObject(
                pin.GeometryObject(WORLD, 0, 0, pin.SE3.Identity(), octree)
            )
            pairs.extend((i, w) for i in range(n_robot))
        for i, j in pairs:
            self.geom_model.addCollisionPair(pin.CollisionPair(i, j))
        self.geom_data = self.geom_model.createData()
        for req in self.geom_data.collisionRequests:
            req.security_margin = float(security_margin)
        names = [*self.links, WORLD]
        self._pair_links = [(names[i], names[min(j, n_robot)]) for i, j in pairs]
        self.self_pairs = tuple(self._pair_links[: self._n_self])
        self.world_pairs = tuple(self._pair_links[self._n_self:])

    # --- configuration handling ------------------------------------------------------------

    def _q(self, q: Any) -> np.ndarray:
        qa = np.asarray(q, dtype=float).reshape(-1)
        if qa.shape != (self.model.nq,):
            raise InvalidArgument(
                f"configuration has {qa.size} values; the robot needs nq = {self.model.nq}"
            )
        if not np.all(np.isfinite(qa)):
            raise InvalidArgument("configuration has NaN or infinite values")
        return qa

    def _place(self, q: np.ndarray) -> None:
        pin.updateGeometryPlacements(self.model, self.data, self.geom_model, self.geom_data, q)

    def _collide(self, indices: range) -> list[tuple[str, str]]:
        hits: list[tuple[str, str]] = []
        for k in indices:
            if pin.computeCollision(self.geom_model, self.geom_data, k):
                hits.append(self._pair_links[k])
        return hits

    def _on_world(self, p: np.ndarray) -> float:
        """Distance [m] from ``p`` to the nearest occupied voxel's centre."""
        if self._voxel_tree is None:
            from scipy.spatial import cKDTree

            assert self.world is not None
            self._voxel_tree = cKDTree(self.world.centers)
        return float(self._voxel_tree.query(p)[0])

    # --- the checks ------------------------------------------------------------------------

    def check(self, q: Any) -> CollisionReport:
        """Every tested pair (self under the matrix, and world) at ``q``: which ones touch."""
        qa = self._q(q)
        pin.computeCollisions(self.model, self.data, self.geom_model, self.geom_data, qa, False)
        results = self.geom_data.collisionResults
        hits = [self._pair_links[k] for k in range(len(self._pair_links)) if results[k].isCollision()]
        return CollisionReport.from_pairs(hits)

    def is_free(self, q: Any) -> bool:
        """True when no tested pair touches (stops at the first collision: the fast question)."""
        qa = self._q(q)
        return not pin.computeCollisions(
            self.model, self.data, self.geom_model, self.geom_data, qa, True
        )

    def check_batch(self, Q: Any) -> np.ndarray:
        """``(N,)`` bool, True where the configuration collides: :meth:`is_free` row by row.

        The same answer shape as :meth:`SphereCollisionChecker.check_batch`, exactly; use the
        sphere check first and this one on its ``True`` rows to be both fast and exact.
        """
        Qa = np.asarray(Q, dtype=float)
        Qa = Qa[None] if Qa.ndim == 1 else Qa
        return np.array([not self.is_free(q) for q in Qa], dtype=bool)

    def self_collision(self, q: Any) -> CollisionReport:
        """The robot against itself only, under the allowed-collision matrix."""
        self._place(self._q(q))
        return CollisionReport.from_pairs(self._collide(range(self._n_self)))

    def world_collision(self, q: Any) -> CollisionReport:
        """The robot against the world's octree only (no pairs when there is no world)."""
        self._place(self._q(q))
        return CollisionReport.from_pairs(self._collide(range(self._n_self, len(self._pair_links))))

    def distance(self, q: Any) -> DistanceReport:
        """Separation distance and closest points (world frame) of every tested pair at ``q``.

        For pairs that touch, coal reports a distance ≤ 0 (a penetration estimate for convex
        shapes). Pairs come sorted by distance; :attr:`DistanceReport.min_distance` is the
        clearance of the configuration.
        """
        qa = self._q(q)
        pin.computeDistances(self.model, self.data, self.geom_model, self.geom_data, qa)
        out = []
        for k, res in enumerate(self.geom_data.distanceResults):
            a, b = self._pair_links[k]
            pa = np.array(res.getNearestPoint1(), dtype=float)
            pb = np.array(res.getNearestPoint2(), dtype=float)
            if k >= self._n_self and self._on_world(pa) < self._on_world(pb):
                pa, pb = pb, pa  # coal 3 gives shape–octree points in octree–shape order
            out.append(PairDistance(a, b, float(res.min_distance), pa, pb))
        out.sort(key=lambda p: p.distance)
        return DistanceReport(tuple(out))
