"""Many moving objects, every colliding pair every frame (I-COLLIDE's N-body problem).

Cohen, Lin, Manocha & Ponamgi ("I-COLLIDE", 1995) found all colliding pairs among many moving
convex polytopes by (1) sweep-and-prune over fixed-size bounding cubes, sorted along each axis
and kept sorted frame to frame, and (2) an exact test only for the pairs whose cubes overlap,
made cheap by *temporal coherence*: the closest features of a pair change little between
frames. :class:`MovingObjectsScene` does both:

* ``method="coherent"`` (default): sweep-and-prune on the x axis over the objects' bounding
  cubes (a cube of side ``2r`` around the origin of the object's frame, ``r`` its bounding
  radius: valid in any orientation), vectorized with numpy, then the y, z and bounding-sphere
  tests. Each candidate pair is decided, for the whole batch of pairs at once, by a *witness*
  kept from the previous frame or guessed — a separating plane (``max_A n·x < min_B n·x`` over
  the vertices proves the pair disjoint) or a common point (inside every face plane
  ``n·x + d ≤ 0`` of both polytopes proves them intersecting). Only the pairs no witness decides
  go to coal (``coal.collide``, GJK/EPA), which also hands back the new witness: the
  direction between the closest points, or the contact point. Every answer is therefore exact.
* ``method`` = the name of a coal broad-phase manager (``"DynamicAABBTree"``, ``"SaP"``,
  ``"SSaP"``, ``"IntervalTree"``, ``"Naive"``): the objects are
  coal ``CollisionObject`` s in that manager, moved one by one from Python, and the manager runs
  broad and narrow phase in C++ (``CollisionCallBackDefault``). The benchmark
  (``benchmarks/bench_collision_nbody.py``) compares them.

The coherent method needs the polytopes' vertices and face planes (``coal.ConvexBase``); other
shapes are allowed and always decided by coal.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import coal
import numpy as np

from passo.errors import InvalidArgument

# coal 3.0.3's DynamicAABBTreeArrayCollisionManager missed colliding pairs among 1,000 moving
# objects in our benchmark (189 of ~200 in one frame), so it is not offered.
MANAGERS = {
    "DynamicAABBTree": "DynamicAABBTreeCollisionManager",
    "SaP": "SaPCollisionManager",
    "SSaP": "SSaPCollisionManager",
    "IntervalTree": "IntervalTreeCollisionManager",
    "Naive": "NaiveCollisionManager",
}
METHODS = ("coherent", *MANAGERS)


def _convex_data(shape: Any) -> tuple[np.ndarray, np.ndarray, np.ndarray] | None:
    """``(vertices (V,3), normals (F,3), offsets (F,))`` of a convex polytope, else ``None``."""
    if not isinstance(shape, coal.ConvexBase):
        return None
    v = np.asarray(shape.points(), dtype=float).reshape(-1, 3)
    n = np.asarray(shape.normals(), dtype=float).reshape(-1, 3)
    d = np.asarray(shape.offsets(), dtype=float).reshape(-1)
    if len(v) == 0 or len(n) == 0:
        return None
    return v, n, d


def bounding_radius(shape: Any) -> float:
    """Radius of a sphere around the shape frame's origin that contains the shape [m]."""
    data = _convex_data(shape)
    if data is not None:
        swept = float(shape.getSweptSphereRadius()) if hasattr(shape, "getSweptSphereRadius") else 0.0
        return float(np.linalg.norm(data[0], axis=1).max()) + swept
    shape.computeLocalAABB()
    aabb = shape.aabb_local
    lo, hi = np.asarray(aabb.min_), np.asarray(aabb.max_)
    corners = np.array([[x, y, z] for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2])])
    return float(np.linalg.norm(corners, axis=1).max())


def _pad(rows: list[np.ndarray], width: int) -> np.ndarray:
    """Stack ragged ``(k_i, …)`` arrays to ``(n, width, …)`` repeating each one's first row."""
    out = np.empty((len(rows), width, *rows[0].shape[1:]))
    for i, r in enumerate(rows):
        out[i, : len(r)] = r
        out[i, len(r):] = r[0]
    return out


class MovingObjectsScene:
    """All colliding pairs among many moving objects.

    Args:
        shapes: one coal geometry per object (in the object's frame).
        method: ``"coherent"`` or a coal manager name (see :data:`METHODS`).

    Call :meth:`update` with the objects' poses, then :meth:`colliding_pairs`.
    """

    def __init__(self, shapes: Sequence[Any], *, method: str = "coherent") -> None:
        if method not in METHODS:
            raise InvalidArgument(f"unknown method {method!r}; use one of " + ", ".join(METHODS))
        if len(shapes) < 1:
            raise InvalidArgument("a scene needs at least one object")
        self.method = method
        self.n = len(shapes)
        ids = [s.id() for s in shapes]
        # coal's contacts name geometries, so each object needs its own geometry object
        self.shapes = [s if ids.index(s.id()) == k else s.clone() for k, s in enumerate(shapes)]
        self.radius = np.array([bounding_radius(s) for s in self.shapes])
        self.R = np.tile(np.eye(3), (self.n, 1, 1))
        self.p = np.zeros((self.n, 3))
        self._pairs = np.zeros((0, 2), dtype=np.int64)
        # own cell first, then the 13 neighbour cells "ahead" (lexicographically positive)
        ahead = [(a, b, c) for a in (-1, 0, 1) for b in (-1, 0, 1) for c in (-1, 0, 1) if (a, b, c) > (0, 0, 0)]
        self._offsets = np.array([(0, 0, 0), *ahead], dtype=np.int64)
        self.stats: dict[str, int] = {"candidates": 0, "coal_calls": 0}
        if method == "coherent":
            found = [_convex_data(s) for s in self.shapes]
            self.convex = np.array([d is not None for d in found])
            fill = (np.zeros((1, 3)), np.array([[0.0, 0.0, 1.0]]), np.array([np.inf]))
            data = [d if d is not None else fill for d in found]
            self._V = _pad([d[0] for d in data], max(len(d[0]) for d in data))
            self._N = _pad([d[1] for d in data], max(len(d[1]) for d in data))
            self._D = _pad([d[2][:, None] for d in data], max(len(d[2]) for d in data))[..., 0]
            self._w_codes = np.zeros(0, dtype=np.int64)
            self._w_kind = np.zeros(0, dtype=np.int8)  # 0: separating axis, 1: common point
            self._w_vec = np.zeros((0, 3))
            self._req = coal.CollisionRequest()
            self._req.enable_contact = True  # the contact point becomes the next witness
            self._dreq = coal.DistanceRequest()
        else:
            self._mgr = getattr(coal, MANAGERS[method])()
            self._objs = [coal.CollisionObject(s, coal.Transform3s()) for s in self.shapes]
            for o in self._objs:
                self._mgr.registerObject(o)
            self._mgr.setup()
            self._index = {s.id(): k for k, s in enumerate(self.shapes)}

    # ------------------------------------------------------------------------------------

    def update(self, R: np.ndarray, p: np.ndarray) -> None:
        """Move the objects: rotations ``(n, 3, 3)`` and positions ``(n, 3)`` in the world."""
        R = np.asarray(R, dtype=float)
        p = np.asarray(p, dtype=float)
        if R.shape != (self.n, 3, 3) or p.shape != (self.n, 3):
            raise InvalidArgument(f"poses must be R ({self.n}, 3, 3) and p ({self.n}, 3); "
                                  f"got {R.shape} and {p.shape}")
        if not (np.all(np.isfinite(R)) and np.all(np.isfinite(p))):
            raise InvalidArgument("object poses hold NaN or infinite values")
        self.R, self.p = R, p
        if self.method == "coherent":
            self._pairs = self._coherent()
        else:
            self._pairs = self._with_manager()

    def colliding_pairs(self) -> np.ndarray:
        """``(K, 2)`` index pairs ``i < j`` in collision at the last update, sorted."""
        return self._pairs

    # --- coal managers -------------------------------------------------------------------

    def _with_manager(self) -> np.ndarray:
        for o, Ri, pi in zip(self._objs, self.R, self.p, strict=True):
            o.setTransform(coal.Transform3s(Ri, pi))
            o.computeAABB()
        self._mgr.update()
        cb = coal.CollisionCallBackDefault()
        cb.data.request.num_max_contacts = 10 * self.n * self.n
        self._mgr.collide(cb)
        idx = self._index
        pairs: set[tuple[int, int]] = set()
        for c in cb.data.result.getContacts():
            a, b = idx[c.o1.id()], idx[c.o2.id()]
            pairs.add((min(a, b), max(a, b)))
        return _as_pairs(pairs)

    # --- the coherent method --------------------------------------------------------------

    def _sweep(self) -> tuple[np.ndarray, np.ndarray]:
        """Pairs whose bounding spheres meet, found through a uniform grid of cubes.

        The cube edge is the largest bounding diameter, so two spheres that meet have their
        centres in the same or in neighbouring cells; each object looks into its own cell and
        the 13 neighbours "ahead" of it (half of the 26, so each pair is seen once). This is the
        bounding-cube overlap of I-COLLIDE's sweep-and-prune, found by sorting cell keys
        instead of interval end points.
        """
        r, p = self.radius, self.p
        cell = 2.0 * float(r.max())
        ijk = np.floor(p / cell).astype(np.int64)
        ijk -= ijk.min(axis=0) - 1
        dims = ijk.max(axis=0) + 2
        key = (ijk[:, 0] * dims[1] + ijk[:, 1]) * dims[2] + ijk[:, 2]
        order = np.argsort(key, kind="stable")
        skey = key[order]
        offs = self._offsets @ np.array([dims[1] * dims[2], dims[2], 1])  # (14,)
        want = skey[:, None] + offs[None, :]  # (n, 14) neighbour keys per sorted object
        ncell = int(np.prod(dims))
        if ncell <= 64 * self.n + 100_000:  # a table of cell starts (counting sort)
            first = np.zeros(ncell + 1, dtype=np.int64)
            np.cumsum(np.bincount(skey, minlength=ncell), out=first[1:])
            start, stop = first[want], first[want + 1]
        else:  # sparse: binary search in the sorted keys
            start = np.searchsorted(skey, want, side="left")
            stop = np.searchsorted(skey, want, side="right")
        start[:, 0] = np.arange(self.n) + 1  # own cell: only the objects after this one
        counts = np.maximum(stop - start, 0).ravel()
        total = int(counts.sum())
        if total == 0:
            return np.zeros(0, dtype=np.int64), np.zeros(0, dtype=np.int64)
        a = np.repeat(np.repeat(np.arange(self.n), offs.size), counts)
        b = np.repeat(start.ravel(), counts) + np.arange(total) - np.repeat(np.cumsum(counts) - counts, counts)
        i, j = order[a], order[b]
        d = p[j] - p[i]
        rr = r[i] + r[j]
        keep = (d * d).sum(axis=1) <= rr * rr
        i, j = i[keep], j[keep]
        lo = np.minimum(i, j)
        return lo, np.maximum(i, j)

    def _inside(self, k: np.ndarray, x: np.ndarray) -> np.ndarray:
        """``(P,)`` points ``x (P, 3)`` inside (or on) polytope ``k (P,)``."""
        local = (self.R[k].transpose(0, 2, 1) @ (x - self.p[k])[:, :, None])  # (P, 3, 1)
        return np.all((self._N[k] @ local)[:, :, 0] + self._D[k] <= 0.0, axis=1)

    def _support(self, k: np.ndarray, axis: np.ndarray) -> np.ndarray:
        """``(P, V)`` ``axis · x`` over the world vertices of polytopes ``k``."""
        local = self.R[k].transpose(0, 2, 1) @ axis[:, :, None]  # axis in the object frame
        return (self._V[k] @ local)[:, :, 0] + (axis * self.p[k]).sum(axis=1)[:, None]

    def _separated(self, i: np.ndarray, j: np.ndarray, axis: np.ndarray) -> np.ndarray:
        """``(P,)`` True where the plane normal to ``axis`` (from i towards j) separates them."""
        return self._support(i, axis).max(axis=1) < self._support(j, axis).min(axis=1)

    def _to_local(self, k: np.ndarray, x: np.ndarray) -> np.ndarray:
        return (self.R[k].transpose(0, 2, 1) @ (x - self.p[k])[:, :, None])[:, :, 0]

    def _to_world(self, k: np.ndarray, x: np.ndarray) -> np.ndarray:
        return (self.R[k] @ x[:, :, None])[:, :, 0] + self.p[k]

    def _coherent(self) -> np.ndarray:
        i, j = self._sweep()
        self.stats = {"candidates": len(i), "coal_calls": 0}
        if len(i) == 0:
            self._w_codes = np.zeros(0, dtype=np.int64)
            return np.zeros((0, 2), dtype=np.int64)
        codes = i * self.n + j
        # last frame's witness of each pair (codes kept sorted): a separating axis stored in the
        # world and in i's frame, or a common point stored in i's frame and in j's frame
        kind = np.full(len(codes), -1, dtype=np.int8)
        vec = np.zeros((len(codes), 6))
        if len(self._w_codes):
            at = np.minimum(np.searchsorted(self._w_codes, codes), len(self._w_codes) - 1)
            has = self._w_codes[at] == codes
            kind[has] = self._w_kind[at[has]]
            vec[has] = self._w_vec[at[has]]
        both = self.convex[i] & self.convex[j]
        centre_line = self.p[j] - self.p[i]
        had_axis = kind == 0
        axes = [np.where(had_axis[:, None], vec[:, :3], centre_line),
                np.where(had_axis[:, None], (self.R[i] @ vec[:, 3:, None])[:, :, 0], centre_line),
                centre_line]
        apart = np.zeros(len(i), dtype=bool)
        axis = axes[-1].copy()
        for a in axes:
            todo = np.flatnonzero(both & ~apart)
            if len(todo) == 0:
                break
            ok = self._separated(i[todo], j[todo], a[todo])
            apart[todo[ok]] = True
            axis[todo[ok]] = a[todo[ok]]
        had_point = (kind == 1)[:, None]
        pa, pb = self._to_world(i, vec[:, :3]), self._to_world(j, vec[:, 3:])
        w = (self.radius[i] / (self.radius[i] + self.radius[j]))[:, None]
        mid = 0.5 * (self.p[i] + self.p[j])
        guesses = [np.where(had_point, 0.5 * (pa + pb), mid), np.where(had_point, pa, mid),
                   np.where(had_point, pb, mid)]
        guesses += [self.p[i] + t * centre_line for t in (w, 0.5, 0.35, 0.65)]
        touch = np.zeros(len(i), dtype=bool)
        point = guesses[0].copy()
        for g in guesses:
            todo = np.flatnonzero(both & ~apart & ~touch)
            if len(todo) == 0:
                break
            ok = self._inside(i[todo], g[todo]) & self._inside(j[todo], g[todo])
            touch[todo[ok]] = True
            point[todo[ok]] = g[todo[ok]]
        undecided = np.flatnonzero(~apart & ~touch)
        self.stats["coal_calls"] = len(undecided)
        for k in undecided:
            a, b = int(i[k]), int(j[k])
            Ta = coal.Transform3s(self.R[a], self.p[a])
            Tb = coal.Transform3s(self.R[b], self.p[b])
            res = coal.CollisionResult()
            if coal.collide(self.shapes[a], Ta, self.shapes[b], Tb, self._req, res):
                touch[k] = True
                if res.numContacts():
                    point[k] = np.asarray(res.getContact(0).pos)
            else:
                dres = coal.DistanceResult()
                coal.distance(self.shapes[a], Ta, self.shapes[b], Tb, self._dreq, dres)
                axis[k] = np.asarray(dres.getNearestPoint2()) - np.asarray(dres.getNearestPoint1())
        new_kind = np.where(touch, 1, 0).astype(np.int8)
        local_axis = self._to_local(i, axis + self.p[i])  # a direction: rotate only
        new_vec = np.where(touch[:, None],
                           np.hstack([self._to_local(i, point), self._to_local(j, point)]),
                           np.hstack([axis, local_axis]))
        order = np.argsort(codes)
        self._w_codes, self._w_kind, self._w_vec = codes[order], new_kind[order], new_vec[order]
        return np.column_stack([i[touch], j[touch]])[np.argsort(codes[touch])]


def _as_pairs(pairs: set[tuple[int, int]] | list[tuple[int, int]]) -> np.ndarray:
    if not pairs:
        return np.zeros((0, 2), dtype=np.int64)
    arr = np.array(sorted(pairs), dtype=np.int64)
    return arr


def brute_force_pairs(shapes: Sequence[Any], R: np.ndarray, p: np.ndarray, *,
                      cull: bool = True) -> np.ndarray:
    """Every colliding pair by testing all ``n(n−1)/2`` pairs with ``coal.collide``.

    With ``cull`` the pairs whose bounding spheres are apart are skipped (they cannot touch:
    still exact, and ~1000× faster); without it, coal tests every pair.
    """
    n = len(shapes)
    r = np.array([bounding_radius(s) for s in shapes])
    T = [coal.Transform3s(R[k], p[k]) for k in range(n)]
    req = coal.CollisionRequest()
    out = []
    iu, ju = np.triu_indices(n, 1)
    if cull:
        d2 = ((p[iu] - p[ju]) ** 2).sum(axis=1)
        keep = d2 <= (r[iu] + r[ju]) ** 2
        iu, ju = iu[keep], ju[keep]
    for a, b in zip(iu.tolist(), ju.tolist(), strict=True):
        if coal.collide(shapes[a], T[a], shapes[b], T[b], req, coal.CollisionResult()):
            out.append((a, b))
    return _as_pairs(out)
