"""Many moving objects, every colliding pair every frame (I-COLLIDE's N-body problem).

Cohen, Lin, Manocha & Ponamgi ("I-COLLIDE", 1995) found all colliding pairs among many moving
convex polytopes by (1) sweep-and-prune over bounding boxes, kept sorted frame to frame by
insertion sort, and (2) an exact test only for the pairs whose boxes overlap, made cheap by
*temporal coherence*: the closest features of a pair change little between frames.
:class:`MovingObjectsScene` does both:

* ``method="coherent"`` (default): the whole frame is one compiled call
  (:mod:`passo.collision._convex_kernels`, numba): a uniform grid of bounding cubes whose
  objects stay sorted by insertion sort, bounding spheres, then GJK on the vertex sets of each
  candidate pair, warm-started from the pair's simplex of the previous frame. GJK ends on a
  proof — a separating slab wider than ``tol`` or a tetrahedron of ``A − B`` holding the origin
  ``tol`` deep — or hands the pair to coal (``coal.collide``): pairs within ``tol`` (1e-5 m) of
  touching, degenerate simplices, and every pair with a shape that is not a
  ``coal.ConvexBase`` (boxes, spheres, meshes...). The answer therefore equals coal's
  pair by pair (coal's GJK calls a pair colliding up to ~1e-6 m apart).
* ``method`` = the name of a coal broad-phase manager (``"DynamicAABBTree"``, ``"SaP"``,
  ``"SSaP"``, ``"IntervalTree"``, ``"Naive"``): the objects are
  coal ``CollisionObject`` s in that manager, moved one by one from Python, and the manager runs
  broad and narrow phase in C++ (``CollisionCallBackDefault``). The benchmark
  (``benchmarks/bench_collision_nbody.py``) compares them.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import coal
import numpy as np

from passo.collision import _convex_kernels as kern
from passo.collision._gjk import AMBIGUOUS, APART, COLLIDE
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
TOL_ABS = 1e-5  # [m] closer to touching than this, coal decides (its GJK tolerance: 1e-6)
TOL_REL = 1e-9  # times the coordinates' size: float rounding of the posed vertices


def _vertices(shape: Any) -> np.ndarray | None:
    """``(V, 3)`` vertices of a convex polytope without swept sphere, else ``None``."""
    if not isinstance(shape, coal.ConvexBase):
        return None
    if hasattr(shape, "getSweptSphereRadius") and float(shape.getSweptSphereRadius()) != 0.0:
        return None
    v = np.asarray(shape.points(), dtype=float).reshape(-1, 3)
    return v if len(v) else None


def bounding_radius(shape: Any) -> float:
    """Radius of a sphere around the shape frame's origin that contains the shape [m]."""
    if isinstance(shape, coal.ConvexBase):
        v = np.asarray(shape.points(), dtype=float).reshape(-1, 3)
        swept = float(shape.getSweptSphereRadius()) if hasattr(shape, "getSweptSphereRadius") else 0.0
        return float(np.linalg.norm(v, axis=1).max()) + swept
    shape.computeLocalAABB()
    aabb = shape.aabb_local
    lo, hi = np.asarray(aabb.min_), np.asarray(aabb.max_)
    corners = np.array([[x, y, z] for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2])])
    return float(np.linalg.norm(corners, axis=1).max())


class MovingObjectsScene:
    """All colliding pairs among many moving objects.

    Args:
        shapes: one coal geometry per object (in the object's frame).
        method: ``"coherent"`` or a coal manager name (see :data:`METHODS`).

    Call :meth:`update` with the objects' poses, then :meth:`colliding_pairs`. After each
    update ``stats`` holds ``candidates`` (pairs whose bounding spheres meet) and
    ``coal_calls`` (pairs the coherent method left to coal).
    """

    def __init__(self, shapes: Sequence[Any], *, method: str = "coherent") -> None:
        if method not in METHODS:
            raise InvalidArgument(f"unknown method {method!r}; use one of " + ", ".join(METHODS))
        if len(shapes) < 1:
            raise InvalidArgument("a scene needs at least one object (got an empty list of shapes)")
        self.method = method
        self.n = len(shapes)
        ids = [s.id() for s in shapes]
        # coal's contacts name geometries, so each object needs its own geometry object
        self.shapes = [s if ids.index(s.id()) == k else s.clone() for k, s in enumerate(shapes)]
        self.radius = np.array([bounding_radius(s) for s in self.shapes])
        self.R = np.tile(np.eye(3), (self.n, 1, 1))
        self.p = np.zeros((self.n, 3))
        self._pairs = np.zeros((0, 2), dtype=np.int64)
        self.stats: dict[str, int] = {"candidates": 0, "coal_calls": 0}
        if method == "coherent":
            verts = [_vertices(s) for s in self.shapes]
            self._convex = np.array([v is not None for v in verts])
            self._nV = np.array([len(v) if v is not None else 1 for v in verts], dtype=np.int64)
            self._V = np.zeros((self.n, int(self._nV.max()), 3))
            for k, v in enumerate(verts):
                if v is not None:
                    self._V[k, : len(v)] = v
            self._cell = max(2.0 * float(self.radius.max()), 1e-9)
            self._order = np.arange(self.n, dtype=np.int64)
            self._codes = np.zeros(0, dtype=np.int64)
            self._ns = np.zeros(0, dtype=np.int64)
            self._idx = np.zeros((0, 8), dtype=np.int64)
            self._req = coal.CollisionRequest()
            _warm_up()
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
        R = np.ascontiguousarray(R, dtype=float)
        p = np.ascontiguousarray(p, dtype=float)
        if not (R.flags.writeable and p.flags.writeable):  # numba compiles read-only arrays anew
            R, p = R.copy(), p.copy()
        if R.shape != (self.n, 3, 3) or p.shape != (self.n, 3):
            raise InvalidArgument(f"poses must be R ({self.n}, 3, 3) and p ({self.n}, 3); "
                                  f"got {R.shape} and {p.shape}")
        if self.method == "coherent":
            self._coherent(R, p)
        else:
            if not (np.all(np.isfinite(R)) and np.all(np.isfinite(p))):
                raise InvalidArgument("object poses hold NaN or infinite values")
            self.R, self.p = R, p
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

    def _coherent(self, R: np.ndarray, p: np.ndarray) -> None:
        ok, codes, status, ns, idx, support_calls = kern.scene_frame(
            R, p, self._V, self._nV, self.radius, self._convex, self._cell, TOL_ABS, TOL_REL,
            self._order, self._codes, self._ns, self._idx)
        if not ok:
            raise InvalidArgument("object poses hold NaN or infinite values")
        self.R, self.p = R, p
        self._codes, self._ns, self._idx = codes, ns, idx
        ambiguous = np.flatnonzero(status == AMBIGUOUS)
        for k in ambiguous.tolist():
            a, b = divmod(int(codes[k]), self.n)
            hit = coal.collide(self.shapes[a], coal.Transform3s(R[a], p[a]),
                               self.shapes[b], coal.Transform3s(R[b], p[b]),
                               self._req, coal.CollisionResult())
            status[k] = COLLIDE if hit else APART
        self.stats = {"candidates": len(codes), "coal_calls": len(ambiguous),
                      "support_calls": int(support_calls)}
        hit_codes = codes[status == COLLIDE]
        self._pairs = np.column_stack(np.divmod(hit_codes, self.n))


_WARM = False


def _warm_up() -> None:
    """Compile (or load from numba's cache) the frame kernel once per process, on two cubes."""
    global _WARM
    if _WARM:
        return
    cube = np.array([[x, y, z] for x in (-1.0, 1.0) for y in (-1.0, 1.0) for z in (-1.0, 1.0)])
    V = np.stack([cube, cube])
    R = np.tile(np.eye(3), (2, 1, 1))
    for gap in (1.0, -0.5):
        p = np.array([[0.0, 0.0, 0.0], [2.0 + gap, 0.1, 0.2]])
        kern.scene_frame(R, p, V, np.array([8, 8]), np.full(2, np.sqrt(3.0)), np.array([True, True]),
                         2.0 * np.sqrt(3.0), TOL_ABS, TOL_REL, np.arange(2), np.zeros(0, dtype=np.int64),
                         np.zeros(0, dtype=np.int64), np.zeros((0, 8), dtype=np.int64))
    _WARM = True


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
