"""Batched, conservative collision checks of many configurations with the sphere model.

``check_batch(Q)`` answers, for each row of ``Q (N, nq)``, "may this configuration be in
collision?". A ``False`` is a guarantee: the spheres cover the geometry, the distance field is
a lower bound, so the exact check (:class:`~passo.collision.checker.RobotCollisionChecker`)
finds it free too. A ``True`` may be a false alarm (the spheres are fatter than the links).

Per batch, all in numpy with the batch as the last axis:

1. joint placements of every configuration (:class:`~passo.collision.batch_fk.BatchKinematics`);
2. per link one bounding sphere around its spheres; against the world, a link whose bounding
   sphere clears the distance field is free, otherwise its own spheres are looked up — only
   for the configurations that need it;
3. self-collision for the link pairs the allowed-collision matrix keeps: bounding spheres
   first, then sphere against sphere, ``|c_a − c_b| < r_a + r_b``, for the configurations whose
   bounding spheres overlap.

This two-level culling is the sphere-tree idea of Quinlan (1994) and Hubbard (1996) kept to two
levels, which is what makes a vectorized check cheap.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from passo.collision.acm import disabled_link_pairs, robot_acm
from passo.collision.batch_fk import BatchKinematics
from passo.collision.distance_field import VoxelDistanceField
from passo.collision.sphere_model import SphereModel, SphereModelOptions
from passo.collision.world_geometry import WorldGeometry
from passo.errors import InvalidArgument

#: Configurations handled per chunk (bounds the memory of one pass).
CHUNK = 8192

#: Radius added for float32 round-off [m].
EPS = 1e-5


class SphereCollisionChecker:
    """Batched conservative collision check of a robot against itself and a world.

    Args:
        robot: a :class:`passo.robot.Robot` (``.model``, ``.collision_model``).
        world: a :class:`passo.world.World` or :class:`WorldGeometry`, or ``None``.
        acm: the allowed-collision matrix (as for the exact checker); ``None`` takes
            ``robot.self_collision_matrix`` when present, else adjacent links only.
        spheres: a ready :class:`SphereModel` (default: built from the robot with ``options``).
        floor_z: drop world voxels whose centre lies below this height [m].
        region: ``(lo, hi)`` box [m] the robot's spheres stay in; outside it a configuration
            counts as colliding. ``None`` = the whole world.
        max_cell: finest distance-field cell [m].
        options: :class:`SphereModelOptions` for building the sphere model.

    Attributes:
        spheres: the sphere model; ``field``: the distance field (``None`` without a world);
        link_pairs: ``(a, b)`` link-index pairs tested for self-collision.
    """

    def __init__(
        self,
        robot: Any,
        world: Any = None,
        acm: Any = None,
        *,
        spheres: SphereModel | None = None,
        floor_z: float | None = None,
        region: tuple[Any, Any] | None = None,
        max_cell: float = 0.01,
        options: SphereModelOptions | None = None,
    ) -> None:
        self.model = robot.model
        self.spheres = spheres if spheres is not None else SphereModel.from_robot(robot, options)
        sm = self.spheres
        self.fk = BatchKinematics(self.model, np.float32)
        acm = robot_acm(robot, acm)
        disabled = disabled_link_pairs(acm, self.model, robot.collision_model)
        names = sm.link_names
        self.link_pairs = [
            (a, b) for a in range(len(names)) for b in range(a + 1, len(names))
            if frozenset((names[a], names[b])) not in disabled
        ]
        self._bj, self._bc, self._br = sm.link_bounds()
        # float32 kinematics are off by ~1e-6 m: radii grow by EPS to stay conservative
        self._bc = self._bc.astype(np.float32)
        self._br = (self._br + EPS).astype(np.float32)
        self._link_spheres = [np.flatnonzero(sm.link == li) for li in range(len(names))]
        self._lc = [sm.center_joint[s].astype(np.float32) for s in self._link_spheres]
        self._lr = [(sm.radius[s] + EPS).astype(np.float32) for s in self._link_spheres]
        self.field: VoxelDistanceField | None = None
        if world is not None:
            wg = WorldGeometry.from_world(world)
            if floor_z is not None:
                wg = wg.above(floor_z)
            pad = float(sm.radius.max()) + 4 * max_cell + 0.02
            self.field = VoxelDistanceField(wg, region, pad=pad, max_cell=max_cell)

    # ------------------------------------------------------------------------------------

    def _validate(self, Q: Any) -> np.ndarray:
        Qa = np.asarray(Q, dtype=float)
        if Qa.ndim == 1:
            Qa = Qa[None]
        if Qa.ndim != 2 or Qa.shape[1] != self.model.nq:
            raise InvalidArgument(
                f"configurations must be (N, nq = {self.model.nq}), got shape {np.shape(Q)}"
            )
        if not np.all(np.isfinite(Qa)):
            raise InvalidArgument("configurations hold NaN or infinite values")
        return Qa

    def check_batch(self, Q: Any) -> np.ndarray:
        """``(N,)`` bool: True where the configuration may collide, False where it is surely free."""
        Qa = self._validate(Q)
        out = np.empty(len(Qa), dtype=bool)
        for s in range(0, len(Qa), CHUNK):
            out[s:s + CHUNK] = self._chunk(Qa[s:s + CHUNK])
        return out

    def free_batch(self, Q: Any) -> np.ndarray:
        """``(N,)`` bool: True where the configuration is surely free (``~check_batch``)."""
        return ~self.check_batch(Q)

    def _chunk(self, Q: np.ndarray) -> np.ndarray:
        R, p = self.fk.joint_placements(Q)
        N = len(Q)
        hit = np.zeros(N, dtype=bool)
        L = len(self._bj)
        # link bounding spheres: (3, L, N)
        bc = np.empty((3, L, N), dtype=np.float32)
        for li in range(L):
            j = self._bj[li]
            bc[:, li] = BatchKinematics.transform(R[j], p[j], self._bc[li:li + 1])[:, 0]

        def link_centres(li: int, rows: np.ndarray) -> np.ndarray:
            j = self._bj[li]
            return BatchKinematics.transform(R[j][:, :, rows], p[j][:, rows], self._lc[li])

        if self.field is not None:
            lb = self.field.lower_bound(bc)  # (L, N)
            near = lb <= self._br[:, None]
            for li in np.flatnonzero(near.any(axis=1)):
                rows = np.flatnonzero(near[li] & ~hit)
                if len(rows) == 0:
                    continue
                X = link_centres(li, rows)  # (3, S, n)
                d = self.field.lower_bound(X)
                hit[rows[np.any(d <= self._lr[li][:, None], axis=0)]] = True
        for a, b in self.link_pairs:
            gap = np.sqrt(((bc[:, a] - bc[:, b]) ** 2).sum(axis=0))
            rows = np.flatnonzero((gap < self._br[a] + self._br[b]) & ~hit)
            if len(rows) == 0:
                continue
            Xa, Xb = link_centres(a, rows), link_centres(b, rows)  # (3, Sa, n), (3, Sb, n)
            d2 = ((Xa[:, :, None, :] - Xb[:, None, :, :]) ** 2).sum(axis=0)  # (Sa, Sb, n)
            lim = (self._lr[a][:, None] + self._lr[b][None, :]) ** 2
            hit[rows[np.any(d2 < lim[:, :, None], axis=(0, 1))]] = True
        return hit
