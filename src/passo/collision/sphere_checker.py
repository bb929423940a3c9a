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
   first, then, for the configurations whose bounding spheres overlap, geometry against
   geometry — sphere against sphere (``|c_a − c_b| < r_a + r_b``), and where a geometry is a
   box the box itself (exact box–box separating axes, box–sphere closest point:
   :mod:`passo.collision.batch_primitives`), because spheres covering two boxes a few
   millimetres apart always overlap (``refine_boxes=False`` keeps spheres only).

This two-level culling is the sphere-tree idea of Quinlan (1994) and Hubbard (1996) kept to two
levels, which is what makes a vectorized check cheap.

The calls run the same tests compiled (:mod:`passo.collision.compiled_sphere_check`): per
configuration, in a learnt order, stopping at the first flag; the numpy path above
(:meth:`SphereCollisionChecker.check_batch_numpy`) is their reference and the fallback for
joint kinds the kernel does not know.
"""

from __future__ import annotations

from typing import Any

import coal
import numpy as np
import pinocchio as pin

from passo.collision._sphere_kernels import scan_batch
from passo.collision.acm import disabled_link_pairs, robot_acm
from passo.collision.batch_fk import BatchKinematics, apply_const, mul_const
from passo.collision.batch_primitives import box_spheres_overlap, obb_overlap
from passo.collision.compiled_sphere_check import CompiledSphereCheck, kinematic_plan
from passo.collision.distance_field import VoxelDistanceField
from passo.collision.sphere_model import SphereModel, SphereModelOptions
from passo.collision.world_geometry import WorldGeometry
from passo.errors import InvalidArgument

#: Configurations handled per chunk (bounds the memory of one pass).
CHUNK = 8192

NOT_FINITE = "configurations hold NaN or infinite values"

#: Radius added for float32 round-off [m].
EPS = 1e-5

#: Geometries found overlapping by their own shapes (boxes grown by EPS, coal with a security
#: margin of EPS) are at most this far apart [m].
TOUCH = 1e-4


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
        refine_boxes: test box geometries of self pairs as boxes (exact) instead of by their
            covering spheres.
        refine_exact: where the covering spheres of a self pair overlap and a geometry of the
            pair is not a box, settle that pair exactly with ``coal.collide`` for the rows in
            question (tens of microseconds a pair and row): a pair whose spheres always
            overlap — concave meshes next to each other, e.g. a shoulder in its torso's
            convex hull — then no longer flags every configuration. Likewise a link whose
            spheres reach into the world is tested against the world's ``coal.OcTree``.
        refine_margin: clearance [m] the coal refinement demands (its security margin, at
            least ``EPS``): geometries closer than this count as colliding.
        world_links: names of the links tested against the world (default: every link). A
            caller that keeps some links still and has checked them exactly (limb planning)
            leaves them out.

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
        refine_boxes: bool = True,
        world_links: Any = None,
        refine_exact: bool = False,
        refine_margin: float = EPS,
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
        m = self.model
        self._q_ranges = [(0, 0)] + [(int(m.joints[j].idx_q), int(m.joints[j].idx_q + m.joints[j].nq))
                                     for j in range(1, m.njoints)]
        self._supports = [set(int(k) for k in m.supports[j]) for j in range(m.njoints)]
        self._refine_exact = bool(refine_exact)
        self._coal_req = coal.CollisionRequest()
        # float32 kinematics: at least EPS, to stay conservative
        self._coal_req.security_margin = max(EPS, float(refine_margin))
        self.touch_distance = max(TOUCH, float(refine_margin))
        self._coal_res = coal.CollisionResult()
        self._geoms = [self._link_geometries(robot.collision_model, li, refine_boxes)
                       for li in range(len(names))]
        self.field: VoxelDistanceField | None = None
        if world is not None:
            wg = WorldGeometry.from_world(world)
            if floor_z is not None:
                wg = wg.above(floor_z)
            pad = float(sm.radius.max()) + 4 * max_cell + 0.02
            self.field = VoxelDistanceField(wg, region, pad=pad, max_cell=max_cell)
        self._octree = None
        if self._refine_exact and self.field is not None:
            self._octree = wg.coal_octree()
            self._octree_tf = coal.Transform3s()
        self._world_link = np.array([world_links is None or n in world_links for n in names])
        self._has_spheres = [any(g[0] == "spheres" for g in gs) for gs in self._geoms]
        self._prepare_parts()
        plan = kinematic_plan(self.model)
        #: the compiled evaluation (None: a joint kind it does not handle; numpy path then)
        self.compiled = CompiledSphereCheck(self, plan, EPS) if plan is not None else None

    def _link_geometries(self, geom_model: Any, li: int, refine_boxes: bool) -> list[tuple[Any, ...]]:
        """Per geometry of link ``li``: ``("box", R_jg, p_jg, half)`` or ``("spheres", idx)``.

        ``idx`` indexes the link's own sphere arrays.
        """
        sm = self.spheres
        mine = self._link_spheres[li]
        out: list[tuple[Any, ...]] = []
        for gi in np.unique(sm.geometry[mine]):
            g = geom_model.geometryObjects[int(gi)]
            if refine_boxes and isinstance(g.geometry, coal.Box):
                half = np.asarray(g.geometry.halfSide, dtype=float) + EPS
                out.append(("box", g.placement.rotation.astype(np.float32),
                            g.placement.translation.astype(np.float32), half.astype(np.float32),
                            g.geometry, g.placement.rotation.copy(), g.placement.translation.copy()))
            else:
                out.append(("spheres", np.flatnonzero(sm.geometry[mine] == gi),
                            g.geometry, g.placement.rotation.copy(), g.placement.translation.copy()))
        return out

    # ------------------------------------------------------------------------------------

    def _validate(self, Q: Any, finite: bool = True) -> np.ndarray:
        Qa = np.asarray(Q, dtype=float)
        if Qa.ndim == 1:
            Qa = Qa[None]
        if Qa.ndim != 2 or Qa.shape[1] != self.model.nq:
            raise InvalidArgument(
                f"configurations must be (N, nq = {self.model.nq}), got shape {np.shape(Q)}"
            )
        if finite and not np.all(np.isfinite(Qa)):
            raise InvalidArgument(NOT_FINITE)
        return Qa

    def check_batch(self, Q: Any) -> np.ndarray:
        """``(N,)`` bool: True where the configuration may collide, False where it is surely free."""
        return self.check_batch_touching(Q)[0]

    def check_batch_touching(self, Q: Any) -> tuple[np.ndarray, np.ndarray]:
        """``(maybe, touching)``, both ``(N,)`` bool: ``maybe`` as :meth:`check_batch`;
        ``touching`` (a subset) where two geometries were found within
        :attr:`touch_distance` [m] of each other exactly — by coal (``refine_exact``, with its
        margin) or by two boxes — so that any check demanding at least that clearance rejects
        the configuration without being asked."""
        if self.compiled is not None:
            Qa = np.ascontiguousarray(self._validate(Q, finite=False))
            finite, varies = scan_batch(Qa)
            if not finite:
                raise InvalidArgument(NOT_FINITE)
            if self._const_hit:
                return np.ones(len(Qa), dtype=bool), np.zeros(len(Qa), dtype=bool)
            moves = np.zeros(len(self._q_ranges), dtype=bool)
            moves[self._q_joint[varies]] = True
            return self.compiled.evaluate(Qa, self._var_links, self._var_pairs, moves)
        Qa = self._validate(Q)
        out = np.empty(len(Qa), dtype=bool)
        touch = np.empty(len(Qa), dtype=bool)
        for s in range(0, len(Qa), CHUNK):
            out[s:s + CHUNK], touch[s:s + CHUNK] = self._chunk(Qa[s:s + CHUNK])
        return out, touch

    def free_batch(self, Q: Any) -> np.ndarray:
        """``(N,)`` bool: True where the configuration is surely free (``~check_batch``)."""
        return ~self.check_batch(Q)

    def _geometry_pair(self, ga: tuple[Any, ...], gb: tuple[Any, ...], A: tuple[Any, ...],
                       B: tuple[Any, ...]) -> tuple[np.ndarray, bool]:
        """``(n,)`` overlap of one geometry of link a with one of link b (see module doc), and
        whether the overlap is the geometries' own (boxes, coal) rather than their spheres'."""
        if ga[0] == "box" and gb[0] == "box":
            Rwa, cwa = mul_const(A[0], ga[1]), A[1] + apply_const(A[0], ga[2])
            Rwb, cwb = mul_const(B[0], gb[1]), B[1] + apply_const(B[0], gb[2])
            return obb_overlap(Rwa, cwa, ga[3], Rwb, cwb, gb[3]), True
        ov = self._covering_pair(ga, gb, A, B)
        if self._refine_exact and ov.any():
            ov[ov] = self._coal_pair(ga, gb, A, B, np.flatnonzero(ov))
        return ov, self._refine_exact

    @staticmethod
    def _covering_pair(ga: tuple[Any, ...], gb: tuple[Any, ...], A: tuple[Any, ...],
                       B: tuple[Any, ...]) -> np.ndarray:
        if gb[0] == "box":
            ga, gb, A, B = gb, ga, B, A
        if ga[0] == "box":
            Rw, cw = mul_const(A[0], ga[1]), A[1] + apply_const(A[0], ga[2])
            idx = gb[1]
            return box_spheres_overlap(Rw, cw, ga[3], B[2][:, idx], B[3][idx])
        ia, ib = ga[1], gb[1]
        Xa, Xb = A[2][:, ia], B[2][:, ib]
        d2 = ((Xa[:, :, None, :] - Xb[:, None, :, :]) ** 2).sum(axis=0)  # (Sa, Sb, n)
        lim = (A[3][ia][:, None] + B[3][ib][None, :]) ** 2
        return np.any(d2 < lim[:, :, None], axis=(0, 1))

    def _coal_world(self, li: int, R: np.ndarray, p: np.ndarray, rows: np.ndarray) -> np.ndarray:
        """Exact (coal) collision of link ``li``'s geometries with the world's octree."""
        j = self._bj[li]
        Rj, pj = R[j][:, :, rows].astype(float), p[j][:, rows].astype(float)
        out = np.zeros(len(rows), dtype=bool)
        res, req, world = self._coal_res, self._coal_req, self._octree_tf
        for k in range(len(rows)):
            for g in self._geoms[li]:
                res.clear()
                T = coal.Transform3s(Rj[:, :, k] @ g[-2], Rj[:, :, k] @ g[-1] + pj[:, k])
                if coal.collide(g[-3], T, self._octree, world, req, res) > 0:
                    out[k] = True
                    break
        return out

    def _coal_pair(self, ga: tuple[Any, ...], gb: tuple[Any, ...], A: tuple[Any, ...],
                   B: tuple[Any, ...], rows: np.ndarray) -> np.ndarray:
        """Exact (coal) collision of the two geometries for ``rows`` of the batch."""
        out = np.empty(len(rows), dtype=bool)
        Ra, pa = A[0][:, :, rows].astype(float), A[1][:, rows].astype(float)
        Rb, pb = B[0][:, :, rows].astype(float), B[1][:, rows].astype(float)
        res, req = self._coal_res, self._coal_req
        for k in range(len(rows)):
            Ta = coal.Transform3s(Ra[:, :, k] @ ga[-2], Ra[:, :, k] @ ga[-1] + pa[:, k])
            Tb = coal.Transform3s(Rb[:, :, k] @ gb[-2], Rb[:, :, k] @ gb[-1] + pb[:, k])
            res.clear()
            out[k] = coal.collide(ga[-3], Ta, gb[-3], Tb, req, res) > 0
        return out

    def _joint_moves(self, Q: np.ndarray) -> np.ndarray:
        """``(njoints,)`` True for the joints whose value differs within the batch."""
        varies = np.any(Q != Q[:1], axis=0)
        moves = np.zeros(len(self._q_ranges), dtype=bool)
        moves[self._q_joint[varies]] = True
        return moves

    def _prepare_parts(self) -> None:
        """Which links and pairs can move at all, and the constant part's answer, once.

        A link whose placement depends on no joint (only the universe supports it: the fixed
        part of a robot reduced to a joint group) is in the same place for every
        configuration; a pair whose links share the same supporting joints keeps its relative
        pose. Their tests are done here, once, on the neutral configuration; every call then
        tests only the links and pairs that can move (and, per batch, treats those whose
        joints do not vary in the batch as one configuration).
        """
        m = self.model
        L = len(self._bj)
        self._q_joint = np.zeros(m.nq, dtype=np.int64)
        for j, (a, b) in enumerate(self._q_ranges):
            self._q_joint[a:b] = j
        self._link_supp = np.zeros((L, m.njoints), dtype=bool)
        for li, j in enumerate(self._bj):
            self._link_supp[li, sorted(self._supports[j])] = True
        self._pa = np.array([a for a, _ in self.link_pairs], dtype=np.int64)
        self._pb = np.array([b for _, b in self.link_pairs], dtype=np.int64)
        self._pair_only = self._link_supp[self._pa] ^ self._link_supp[self._pb]
        self._pair_r2 = (self._br[self._pa] + self._br[self._pb]) ** 2
        const_link = ~self._link_supp[:, 1:].any(axis=1)
        const_pair = ~self._pair_only.any(axis=1)
        q0 = pin.neutral(m)[None]
        self._const_hit = bool(self._evaluate(q0, np.flatnonzero(const_link & self._world_link),
                                              np.flatnonzero(const_pair))[0][0])
        self._var_links = np.flatnonzero(~const_link & self._world_link)
        self._var_pairs = np.flatnonzero(~const_pair)

    def _chunk(self, Q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        if self._const_hit:
            return np.ones(len(Q), dtype=bool), np.zeros(len(Q), dtype=bool)
        return self._evaluate(Q, self._var_links, self._var_pairs)

    def check_batch_numpy(self, Q: Any) -> tuple[np.ndarray, np.ndarray]:
        """:meth:`check_batch_touching` by the numpy path (the reference of the compiled one)."""
        Qa = self._validate(Q)
        parts = [self._chunk(Qa[s:s + CHUNK]) for s in range(0, len(Qa), CHUNK)]
        if not parts:
            return np.zeros(0, dtype=bool), np.zeros(0, dtype=bool)
        return np.concatenate([a for a, _ in parts]), np.concatenate([b for _, b in parts])

    def _evaluate(self, Q: np.ndarray, links: np.ndarray,
                  pairs: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """May-collide and touching flags of ``Q`` against the world for ``links`` and for the
        self ``pairs`` (indices into :attr:`link_pairs`)."""
        R, p = self.fk.joint_placements(Q)
        N = len(Q)
        joint_moves = self._joint_moves(Q)
        link_moves = (self._link_supp & joint_moves).any(axis=1)
        hit = np.zeros(N, dtype=bool)
        touch = np.zeros(N, dtype=bool)
        # link bounding spheres of every link, one product: (3, L, N)
        bc = np.einsum("lijn,lj->iln", R[self._bj], self._bc) + p[self._bj].transpose(1, 0, 2)

        def link_centres(li: int, rows: np.ndarray) -> np.ndarray:
            j = self._bj[li]
            return BatchKinematics.transform(R[j][:, :, rows], p[j][:, rows], self._lc[li])

        if self.field is not None and len(links):
            near = self.field.lower_bound(bc[:, links]) <= self._br[links][:, None]  # (l, N)
            near[~link_moves[links], 1:] = False
            for k in np.flatnonzero(near.any(axis=1)).tolist():
                li = int(links[k])
                static = not link_moves[li]
                rows = np.array([0]) if static else np.flatnonzero(near[k] & ~hit)
                if len(rows) == 0:
                    continue
                d = self.field.lower_bound(link_centres(li, rows))
                bad = np.any(d <= self._lr[li][:, None], axis=0)
                if self._octree is not None and bad.any():
                    bad[bad] = self._coal_world(li, R, p, rows[bad])
                if static:  # the link is in the same place in every configuration
                    hit |= bool(bad[0])
                    touch |= bool(bad[0]) and self._octree is not None
                else:
                    hit[rows[bad]] = True
                    if self._octree is not None:
                        touch[rows[bad]] = True
        if len(pairs) == 0:
            return hit, touch
        # bounding spheres of every pair at once: (P, N) overlaps
        pa, pb = self._pa[pairs], self._pb[pairs]
        diff = bc[:, pa] - bc[:, pb]
        over = (diff * diff).sum(axis=0) < self._pair_r2[pairs][:, None]
        pair_moves = (self._pair_only[pairs] & joint_moves).any(axis=1)
        over[~pair_moves, 1:] = False
        for k in np.flatnonzero(over.any(axis=1)).tolist():
            a, b = int(pa[k]), int(pb[k])
            static = not pair_moves[k]
            rows = np.array([0]) if static else np.flatnonzero(over[k] & ~hit)
            if len(rows) == 0:
                continue
            Ra, pa_ = R[self._bj[a]][:, :, rows], p[self._bj[a]][:, rows]
            Rb, pb_ = R[self._bj[b]][:, :, rows], p[self._bj[b]][:, rows]
            # sphere centres only when a geometry of the pair is covered by spheres
            Xa = Xb = None
            if self._has_spheres[a] or self._has_spheres[b]:
                Xa = BatchKinematics.transform(Ra, pa_, self._lc[a])  # (3, Sa, n)
                Xb = BatchKinematics.transform(Rb, pb_, self._lc[b])
            pair_hit = np.zeros(len(rows), dtype=bool)
            pair_touch = np.zeros(len(rows), dtype=bool)
            for ga in self._geoms[a]:
                for gb in self._geoms[b]:
                    ov, own = self._geometry_pair(ga, gb, (Ra, pa_, Xa, self._lr[a]),
                                                  (Rb, pb_, Xb, self._lr[b]))
                    pair_hit |= ov
                    if own:
                        pair_touch |= ov
            if static:  # same relative pose in every configuration
                hit |= bool(pair_hit[0])
                touch |= bool(pair_touch[0])
            else:
                hit[rows[pair_hit]] = True
                touch[rows[pair_touch]] = True
        return hit, touch
