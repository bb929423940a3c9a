"""The sphere checker's tests packed for the compiled kernel, run in the learned order.

:class:`CompiledSphereCheck` takes a built :class:`~passo.collision.sphere_checker.SphereCollisionChecker`
and lays its model out as flat float64 arrays (the kinematic plan, per link the bounding
sphere, spheres and geometries, the tested pairs, the distance field) for
:func:`passo.collision._sphere_kernels.check_rows`, which tests one configuration at a time and
stops at its first flag. It answers exactly what the numpy path answers — the same tests, each
as conservative — up to round-off (float64 here, float32 there, both inside the ``EPS`` the
radii were grown by).

Order: a configuration stops at the first test that flags it, so the tests that flag most
often go first: on a sample of the configurations seen (random ones at construction, then a
sample of the calls'), every test is run on every row and the order is the greedy set cover —
first the test that flags most rows, then the one that flags most of the rows left, … The
answer does not depend on the order.

What the kernel cannot do (``coal.collide`` for ``refine_exact``) it defers; the items it lists
go first to one compiled call of proofs (:func:`passo.collision._sphere_kernels.hulls_apart`),
each of which gives coal's answer with its margin: GJK on polytopes around the geometries
(:func:`hull_vertices`, edges for the support's hill climbing: :func:`polytope_graph`) and on
boxes around chunks of the world's voxels (:func:`world_chunks`) proves pairs apart; a surface
point in or near an occupied voxel (:func:`world_occupancy`, :func:`surface_points`) or two
convex solids crossing (:func:`tiles_hull`) proves contacts. Hand-written because coal is
called pair by pair from Python (≈ 3.5 µs of coal, ≈ 17 µs of Python around it on Talos). The
rest is settled here with coal, row by row, until one collides.
"""

from __future__ import annotations

from typing import Any

import coal
import numpy as np

from passo.collision import _sphere_kernels as K
from passo.collision.batch_fk import BatchKinematics

_KINDS = {"revolute": K.REVOLUTE, "continuous": K.CONTINUOUS, "prismatic": K.PRISMATIC,
          "free": K.FREE, "translation": K.TRANSLATION, "spherical": K.SPHERICAL,
          "planar": K.PLANAR}

#: the kernel, untyped for mypy (numba's dispatcher hides the signature)
_check_rows: Any = K.check_rows
_hulls_apart: Any = K.hulls_apart

#: Configurations the order is learnt on (the warm-up batch, then a sample of those seen).
SAMPLE = 256

#: Box pairs whose bounding spheres overlap in at least this share of the sample are
#: tested for a whole block at once (vectorized), not row by row.
VECTOR_RATE = 0.5

#: Added to coal's security margin for a GJK proof that two hulls are apart [m] (so that
#: coal, whose own tolerance is ~1e-6 m, would certainly find the geometries free).
HULL_TOL_PAD = 1e-5

#: Re-learn the order on a call of at least this many configurations…
LEARN_BATCH = 1000

#: … or after this many configurations in all (small batches).
LEARN_EVERY = 20_000


#: Sides of the prism a cylinder's hull test uses (circumscribed: it contains the cylinder).
CYLINDER_SIDES = 16


def hull_vertices(geom: Any) -> np.ndarray | None:
    """Vertices ``(m, 3)`` in the geometry's frame whose convex hull contains ``geom`` (a
    mesh's hull vertices, a convex's points, a box's corners, a prism around a cylinder), or
    ``None`` for a shape without one (spheres, capsules, inflated shapes: coal settles those)."""
    ssr = getattr(geom, "getSweptSphereRadius", None)
    if ssr is not None and float(ssr()) > 0.0:
        return None
    if isinstance(geom, coal.Box):
        h = np.asarray(geom.halfSide, dtype=float)
        return np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]) * h
    if isinstance(geom, coal.Cylinder):
        a = 2 * np.pi * np.arange(CYLINDER_SIDES) / CYLINDER_SIDES
        r = float(geom.radius) / np.cos(np.pi / CYLINDER_SIDES)
        ring = np.stack([r * np.cos(a), r * np.sin(a)], axis=1)
        h = float(geom.halfLength)
        return np.concatenate([np.c_[ring, np.full(len(a), -h)], np.c_[ring, np.full(len(a), h)]])
    if isinstance(geom, coal.Convex):
        v = np.asarray(geom.points(), dtype=float)
    elif callable(getattr(geom, "vertices", None)) and getattr(geom, "num_vertices", 0) > 3:
        v = np.asarray(geom.vertices(), dtype=float)
    else:
        return None
    from scipy.spatial import ConvexHull, QhullError

    try:
        return np.ascontiguousarray(v[ConvexHull(v).vertices])
    except (QhullError, ValueError):  # flat or degenerate: every vertex
        return np.ascontiguousarray(v)


def polytope_graph(V: np.ndarray, nV: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The edges of each polytope's hull, for the support points' hill climbing
    (:func:`passo.collision._sphere_kernels.gjk_apart`): ``aoff (G, m, 2)`` and ``adj``, the
    neighbours of vertex ``v`` of polytope ``g`` being ``adj[aoff[g, v, 0]:aoff[g, v, 1]]``.
    A vertex inside the hull neighbours every hull vertex (one step puts the climb on the
    hull); a flat or degenerate set shares one list of all its vertices."""
    from scipy.spatial import ConvexHull, QhullError

    G, m = V.shape[0], V.shape[1]
    aoff = np.zeros((G, m, 2), dtype=np.int64)
    parts: list[np.ndarray] = []
    base = 0

    def put(g: int, v: int, nb: np.ndarray) -> None:
        nonlocal base
        aoff[g, v] = base, base + len(nb)
        parts.append(nb.astype(np.int64))
        base += len(nb)

    for g in range(G):
        n = int(nV[g])
        if n == 0:
            continue
        try:
            hull = ConvexHull(V[g, :n])
        except (QhullError, ValueError):
            put(g, 0, np.arange(n))
            aoff[g, 1:n] = aoff[g, 0]
            continue
        nbrs: list[set[int]] = [set() for _ in range(n)]
        for a, b, c in hull.simplices.tolist():
            nbrs[a] |= {b, c}
            nbrs[b] |= {a, c}
            nbrs[c] |= {a, b}
        on = np.asarray(hull.vertices, dtype=np.int64)
        for v in range(n):
            put(g, v, np.array(sorted(nbrs[v]), dtype=np.int64) if nbrs[v] else on)
    adj = np.concatenate(parts) if parts else np.zeros(0, dtype=np.int64)
    return aoff, adj


#: Voxels per edge of a world chunk (the boxes GJK tests a link's polytope against).
CHUNK_VOXELS = 8

#: Chunk grid cells at most (the chunk edge doubles until the grid fits).
CHUNK_GRID_MAX = 4_000_000


def world_chunks(checker: Any) -> tuple[np.ndarray, np.ndarray, float, np.ndarray, np.ndarray]:
    """The world's occupied voxels (every leaf box of the checker's ``coal.OcTree``, so that a
    proof of clearance sees all that coal sees) gathered into cubic chunks of :data:`CHUNK_VOXELS` voxels a
    side: ``(grid, origin, edge, lo, hi)`` — ``grid[i, j, k]`` the chunk at cell ``(i, j, k)``
    of edge ``edge`` from ``origin`` (−1: none), ``lo, hi (C, 3)`` the box around each chunk's
    voxels. An empty grid when there is no octree (world items then always go to coal)."""
    none = (np.full((0, 0, 0), -1, dtype=np.int64), np.zeros(3), 1.0, np.zeros((0, 3)),
            np.zeros((0, 3)))
    octree, field = checker._octree, checker.field
    if octree is None or field is None:
        return none
    b = np.asarray(octree.toBoxes(), dtype=float).reshape(-1, 6)
    half = 0.5 * b[:, 3:4]
    lo, hi = b[:, :3] - half, b[:, :3] + half  # all of them: a proof must see every voxel
    if len(lo) == 0:
        return none
    origin = lo.min(axis=0)
    # no box larger than a chunk: a box then lies within one cell of its centre's chunk cell
    edge = max(CHUNK_VOXELS * float(octree.getResolution()), float(b[:, 3].max()))
    while True:
        dims = np.floor((hi.max(axis=0) - origin) / edge).astype(np.int64) + 1
        if int(np.prod(dims)) <= CHUNK_GRID_MAX:
            break
        edge *= 2
    cell = np.floor((0.5 * (lo + hi) - origin) / edge).astype(np.int64)
    key = np.ravel_multi_index(cell.T, dims)
    uniq, inv = np.unique(key, return_inverse=True)
    clo = np.full((len(uniq), 3), np.inf)
    chi = np.full((len(uniq), 3), -np.inf)
    np.minimum.at(clo, inv, lo)
    np.maximum.at(chi, inv, hi)
    grid = np.full(int(np.prod(dims)), -1, dtype=np.int64)
    grid[uniq] = np.arange(len(uniq))
    return grid.reshape(tuple(dims)), origin, edge, clo, chi


def surface_points(geom: Any) -> np.ndarray | None:
    """Points ``(m, 3)`` on the surface coal tests of ``geom`` (a mesh's hull vertices that
    belong to a triangle, a box's corners, a convex's points), or ``None``."""
    ssr = getattr(geom, "getSweptSphereRadius", None)
    if ssr is not None and float(ssr()) > 0.0:
        return None
    if isinstance(geom, (coal.Box, coal.Convex)):
        return hull_vertices(geom)
    if not (callable(getattr(geom, "vertices", None)) and getattr(geom, "num_tris", 0) > 0):
        return None
    from scipy.spatial import ConvexHull, QhullError

    v = np.asarray(geom.vertices(), dtype=float)
    used = np.unique([geom.tri_indices(i)[k] for i in range(geom.num_tris) for k in range(3)])
    try:
        on_hull = ConvexHull(v).vertices
    except (QhullError, ValueError):
        on_hull = np.arange(len(v))
    return np.ascontiguousarray(v[np.intersect1d(on_hull, used)])


def tiles_hull(geom: Any) -> bool:
    """``geom`` is a convex solid as coal tests it: a box, or a mesh whose triangles tile its
    convex hull (every vertex on a triangle, every triangle on a hull facet — its centroid on
    the hull's boundary — and their area the hull's)."""
    if isinstance(geom, coal.Box):
        return True
    if not (callable(getattr(geom, "vertices", None)) and getattr(geom, "num_tris", 0) > 0):
        return False
    from scipy.spatial import ConvexHull, QhullError

    v = np.asarray(geom.vertices(), dtype=float)
    T = np.array([[geom.tri_indices(i)[k] for k in range(3)] for i in range(geom.num_tris)])
    if len(np.unique(T)) != len(v):
        return False
    try:
        hull = ConvexHull(v)
    except (QhullError, ValueError):
        return False
    tri = v[T]
    area = 0.5 * np.linalg.norm(np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]), axis=1)
    eq = hull.equations
    scale = max(1.0, float(np.ptp(v, axis=0).max()))
    on_facet = (tri.mean(axis=1) @ eq[:, :3].T + eq[:, 3]).max(axis=1) > -1e-9 * scale
    return bool(on_facet.all()) and abs(float(area.sum()) - float(hull.area)) <= 1e-6 * float(hull.area)


def mesh_triangles(geoms: list[Any], V: np.ndarray,
                   nV: np.ndarray) -> tuple[np.ndarray, ...]:
    """Per geometry (for :func:`passo.collision._sphere_kernels.vertex_near_triangle`): its
    vertices that lie on its triangles (its polytope's ``V[g, :nV[g]]`` when every mesh vertex is on a triangle, else none), its
    triangles with their bounding spheres, and the count of each (0 for a shape that is not a
    mesh): ``(PV, nPV, TR, TC, TRad, nT)``."""
    G = len(geoms)
    tris: list[np.ndarray | None] = []
    for g in geoms:
        if callable(getattr(g, "vertices", None)) and getattr(g, "num_tris", 0) > 0:
            v = np.asarray(g.vertices(), dtype=float)
            T = np.array([[g.tri_indices(i)[k] for k in range(3)] for i in range(g.num_tris)])
            tris.append(v[T] if len(np.unique(T)) == len(v) else None)
        else:
            tris.append(None)
    mt = max([1] + [len(t) for t in tris if t is not None])
    PV, nPV = np.zeros_like(V), np.zeros(max(1, G), dtype=np.int64)
    TR, TC = np.zeros((max(1, G), mt, 3, 3)), np.zeros((max(1, G), mt, 3))
    TRad, nT = np.zeros((max(1, G), mt)), np.zeros(max(1, G), dtype=np.int64)
    for k, t in enumerate(tris):
        if t is None:
            continue
        PV[k], nPV[k] = V[k], nV[k]
        c = t.mean(axis=1)
        TR[k, :len(t)], TC[k, :len(t)], nT[k] = t, c, len(t)
        TRad[k, :len(t)] = np.linalg.norm(t - c[:, None], axis=2).max(axis=1)
    return PV, nPV, TR, TC, TRad, nT


#: Occupancy grid cells at most (for the voxel test of world contacts; else none).
OCCUPANCY_MAX = 16_000_000


def world_occupancy(checker: Any) -> tuple[np.ndarray, np.ndarray, float]:
    """The occupied leaf boxes of the checker's ``coal.OcTree`` (those coal counts as
    occupied) within its distance field's box, rasterized at the octree's resolution:
    ``(occ, origin, cell)``; an empty grid without octree or when it would be too large."""
    none = (np.zeros((0, 0, 0), dtype=np.bool_), np.zeros(3), 1.0)
    octree, field = checker._octree, checker.field
    if octree is None or field is None:
        return none
    b = np.asarray(octree.toBoxes(), dtype=float).reshape(-1, 6)
    b = b[b[:, 4] >= b[:, 5]]
    r = float(octree.getResolution())
    lo_f = np.asarray(field.origin, dtype=float)
    hi_f = lo_f + np.asarray(field.shape, dtype=float) * float(field.cell)
    lo, hi = b[:, :3] - 0.5 * b[:, 3:4], b[:, :3] + 0.5 * b[:, 3:4]
    keep = np.all((hi >= lo_f) & (lo <= hi_f), axis=1)
    lo, hi = lo[keep], hi[keep]
    if len(lo) == 0:
        return none
    origin = lo.min(axis=0)
    dims = np.ceil((hi.max(axis=0) - origin) / r - 1e-9).astype(np.int64)
    if int(np.prod(dims)) > OCCUPANCY_MAX:
        return none
    occ = np.zeros(tuple(dims), dtype=np.bool_)
    i0 = np.rint((lo - origin) / r).astype(np.int64)
    i1 = np.rint((hi - origin) / r).astype(np.int64)
    for a, z in zip(i0.tolist(), i1.tolist(), strict=True):
        occ[a[0]:z[0], a[1]:z[1], a[2]:z[2]] = True
    return occ, origin, r


def kinematic_plan(model: Any) -> tuple[np.ndarray, ...] | None:
    """The kernel's joint plan of a pinocchio model, ``None`` when a joint kind is not handled."""
    nj = model.njoints
    parent = np.zeros(nj, dtype=np.int64)
    kind = np.zeros(nj, dtype=np.int64)
    axis = np.zeros((nj, 3))
    aligned = np.full(nj, -1, dtype=np.int64)
    iq = np.zeros(nj, dtype=np.int64)
    MR = np.tile(np.eye(3), (nj, 1, 1))
    Mp = np.zeros((nj, 3))
    ident = np.ones(nj, dtype=np.bool_)
    for i in range(1, nj):
        j = model.joints[i]
        name, ax = BatchKinematics._kind(j)
        if name not in _KINDS:
            return None
        n = float(np.linalg.norm(ax))
        if name in ("revolute", "continuous") and n > 0:
            ax = ax / n
        elif name == "planar":  # x, y, cos θ, sin θ: the turn is about the joint's z axis
            ax = np.array([0.0, 0.0, 1.0])
        parent[i], kind[i], iq[i] = int(model.parents[i]), _KINDS[name], int(j.idx_q)
        axis[i] = ax
        hits = np.flatnonzero(np.abs(ax) > 1 - 1e-12)
        aligned[i] = int(hits[0]) if len(hits) == 1 and name in ("revolute", "continuous", "planar") else -1
        M = model.jointPlacements[i]
        MR[i], Mp[i] = M.rotation, M.translation
        ident[i] = bool(np.array_equal(M.rotation, np.eye(3)))
    return parent, kind, axis, aligned, iq, MR, Mp, ident


class CompiledSphereCheck:
    """The compiled evaluation of a :class:`SphereCollisionChecker` (see the module doc).

    Args:
        checker: the built checker (its sphere model, geometries, pairs, field, options).
        plan: :func:`kinematic_plan` of its model.
    """

    def __init__(self, checker: Any, plan: tuple[np.ndarray, ...], eps: float) -> None:
        # eps: the radius margin of the numpy path (its float32 round-off); kept here too
        self.checker = checker
        sm = checker.spheres
        L = len(sm.link_names)
        bj, bc, br = sm.link_bounds()
        order_s: list[int] = []
        ls0, ls1, lg0, lg1 = (np.zeros(L, dtype=np.int64) for _ in range(4))
        gbox: list[bool] = []
        gs0: list[int] = []
        gs1: list[int] = []
        gR: list[np.ndarray] = []
        gp: list[np.ndarray] = []
        gh: list[np.ndarray] = []
        self._coal_geoms: list[tuple[Any, np.ndarray, np.ndarray]] = []
        for li in range(L):
            mine = np.flatnonzero(sm.link == li)
            ls0[li], lg0[li] = len(order_s), len(gbox)
            for gi, g in zip(np.unique(sm.geometry[mine]), checker._geoms[li], strict=True):
                sel = mine[sm.geometry[mine] == gi]
                gs0.append(len(order_s))
                order_s.extend(sel.tolist())
                gs1.append(len(order_s))
                is_box = g[0] == "box"
                gbox.append(is_box)
                gR.append(g[-2])
                gp.append(g[-1])
                gh.append(np.asarray(g[-3].halfSide, dtype=float) + eps if is_box else np.zeros(3))
                self._coal_geoms.append((g[-3], g[-2], g[-1]))
            ls1[li], lg1[li] = len(order_s), len(gbox)
        idx = np.asarray(order_s, dtype=np.int64)
        pa, pb = checker._pa, checker._pb
        r = br + eps
        f = checker.field
        if f is not None:
            field = (np.asarray(f.origin, dtype=float), float(f.cell),
                     np.asarray(f.shape, dtype=np.int64), f._flat, float(f.outside),
                     0.5 * np.sqrt(3.0) * float(f.cell))
        else:
            # no world: no world test is run (evaluate drops them); this field clears anything
            field = (np.zeros(3), 1.0, np.ones(3, dtype=np.int64), np.full(1, np.inf, np.float32),
                     np.inf, 1.0)
        m = checker.model
        self._supports = np.zeros((m.njoints, m.njoints), dtype=bool)
        for j in range(m.njoints):
            self._supports[j, [int(k) for k in m.supports[j]]] = True
        self._plan = plan
        self._joints_all = np.arange(1, m.njoints, dtype=np.int64)
        self._args = (
            bj.astype(np.int64), bc, r, ls0, ls1, lg0, lg1,
            np.ascontiguousarray(sm.center_joint[idx]), sm.radius[idx] + eps,
            np.asarray(gbox, dtype=np.bool_), np.asarray(gs0, dtype=np.int64),
            np.asarray(gs1, dtype=np.int64), np.asarray(gR, dtype=float).reshape(-1, 3, 3),
            np.asarray(gp, dtype=float).reshape(-1, 3), np.asarray(gh, dtype=float).reshape(-1, 3),
            np.array([np.array_equal(R, np.eye(3)) for R in gR], dtype=np.bool_),
            *self._geometry_bounds(sm, idx, gs0, gs1, gbox, gp, gh, eps), pa, pb, (r[pa] + r[pb]) ** 2, *field,
            checker._octree is not None, bool(checker._refine_exact),
        )
        self.L = L
        self._lg0, self._lg1 = lg0, lg1
        n_geo = lg1 - lg0
        self._row_items = int(L + np.sum(n_geo[pa] * n_geo[pb]))
        cap = max(4096, 4 * self._row_items)
        self._items_i = np.empty((cap, 4), dtype=np.int64)
        self._items_f = np.empty((cap, K.ITEM_FLOATS))
        self._order = np.arange(L + len(pa), dtype=np.int64)
        self._args_every = (*self._args[:-2], False, False)  # coal refinement not asked
        self._no_hits = np.zeros((1, 1), dtype=np.bool_)
        self._sample = np.empty((0, checker.model.nq))
        one_box = (lg1 - lg0 == 1) & np.array([bool(gbox[g] and np.array_equal(gR[g], np.eye(3)))
                                               for g in lg0])
        #: pairs of two single unrotated boxes: candidates for the block-wide test
        self._box_pairs = np.flatnonzero(one_box[pa] & one_box[pb]).astype(np.int64)
        self._vpairs = np.zeros(0, dtype=np.int64)
        self._none = self._vpairs
        self._since = 0
        self._recent: list[np.ndarray] = []
        self._one: tuple[Any, np.ndarray] | None = None  # N = 1: (key, order)
        self._all_moving = np.ones(checker.model.njoints, dtype=bool)
        # polytopes around the geometries: pair items proved apart by GJK skip coal
        # (the last row of the vertex sets: the world chunk being tested, a box)
        hulls = [hull_vertices(g[0]) for g in self._coal_geoms]
        G = len(hulls)
        m = max([8] + [len(h) for h in hulls if h is not None])
        self._hull_V = np.zeros((G + 1, m, 3))
        self._hull_n = np.zeros(G + 1, dtype=np.int64)
        self._hull_c, self._hull_r = np.zeros((G + 1, 3)), np.zeros(G + 1)
        for g, h in enumerate(hulls):
            if h is not None:
                self._hull_V[g, :len(h)], self._hull_n[g] = h, len(h)
                self._hull_c[g] = 0.5 * (h.min(axis=0) + h.max(axis=0))
                self._hull_r[g] = float(np.max(np.linalg.norm(h - self._hull_c[g], axis=1)))
        self._hull_n[G] = 8
        for v in range(8):  # the world slot's box (corners rewritten per chunk, same order)
            self._hull_V[G, v] = [1.0 if (v >> r) & 1 else -1.0 for r in range(3)]
        self._hull_aoff, self._hull_adj = polytope_graph(self._hull_V, self._hull_n)
        self._convex = np.array([tiles_hull(g[0]) for g in self._coal_geoms] + [False],
                                dtype=np.bool_)
        self._triangles = mesh_triangles([g[0] for g in self._coal_geoms] + [None],
                                         self._hull_V, self._hull_n)[1:]
        self._hull_R = np.tile(np.eye(3), (G + 1, 1, 1))
        self._hull_p = np.zeros((G + 1, 3))
        self._hull_tol = float(checker._coal_req.security_margin) + HULL_TOL_PAD
        #: a surface point nearer than this to an occupied voxel fails coal's margin
        self._near = max(0.0, float(checker._coal_req.security_margin) - HULL_TOL_PAD)
        self._keep = np.ones(cap, dtype=np.int8)
        self._chunks = world_chunks(checker)
        # surface points of the geometries tested against the world (with an octree)
        surf: list[np.ndarray | None] = [None] * G
        if checker._octree is not None:
            for li in np.flatnonzero(checker._world_link).tolist():
                for g in range(int(lg0[li]), int(lg1[li])):
                    surf[g] = surface_points(self._coal_geoms[g][0])
        self._surf_V = np.zeros((G + 1, max([1] + [len(v) for v in surf if v is not None]), 3))
        self._surf_n = np.zeros(G + 1, dtype=np.int64)
        for g, v in enumerate(surf):
            if v is not None:
                self._surf_V[g, :len(v)], self._surf_n[g] = v, len(v)
        self._occupancy = world_occupancy(checker)
        self._warm = np.zeros((G + 1, G + 1, 8), dtype=np.int64)  # GJK's last simplex per pair
        self._warm_n = np.zeros((G + 1, G + 1), dtype=np.int64)
        _hulls_apart(self._items_i, self._items_f, 0, self._hull_V, self._hull_n,
                     self._args[12], self._args[13], self._hull_tol, self._hull_R,
                     self._hull_p, self._keep, self._lg0, self._lg1, self._hull_c,
                     self._hull_r, *self._chunks, self._warm, self._warm_n, self._surf_V,
                     self._surf_n, *self._occupancy, np.zeros(1, dtype=np.int64),
                     np.zeros(1, dtype=np.int64), self._hull_aoff,
                     self._hull_adj, self._near, self._convex,
                     *self._triangles)  # compile (or load) it here
        self._no_links = np.zeros(0, dtype=np.int64)
        self._warm_up()

    @staticmethod
    def _geometry_bounds(sm: Any, idx: np.ndarray, gs0: list[int], gs1: list[int],
                         gbox: list[bool], gp: list[np.ndarray], gh: list[np.ndarray],
                         eps: float) -> tuple[np.ndarray, np.ndarray]:
        """Per geometry a sphere (joint frame) around its covering spheres (a box: around
        the box, grown like it): the kernel's first test of a geometry pair."""
        c = np.zeros((len(gbox), 3))
        r = np.zeros(len(gbox))
        for g in range(len(gbox)):
            sel = idx[gs0[g]:gs1[g]]
            if gbox[g] or len(sel) == 0:
                c[g], r[g] = gp[g], float(np.linalg.norm(gh[g])) + eps
                continue
            X, rad = sm.center_joint[sel], sm.radius[sel] + eps
            c[g] = 0.5 * (np.min(X - rad[:, None], axis=0) + np.max(X + rad[:, None], axis=0))
            r[g] = float(np.max(np.linalg.norm(X - c[g], axis=1) + rad)) + eps
        return c, r

    # ------------------------------------------------------------------------------------

    def _warm_up(self) -> None:
        """Compile (or load) the kernels and learn a first order on random configurations in
        the joint limits (the floating base, if any, at its neutral pose)."""
        import pinocchio as pin

        m = self.checker.model
        rng = np.random.default_rng(0)
        Q = np.tile(pin.neutral(m), (SAMPLE, 1))
        lo, hi = m.lowerPositionLimit, m.upperPositionLimit
        for j in range(1, m.njoints):
            a, n = int(m.joints[j].idx_q), int(m.joints[j].nq)
            if n == 1 and np.isfinite(lo[a]) and np.isfinite(hi[a]):
                Q[:, a] = rng.uniform(lo[a], hi[a], SAMPLE)
        K.scan_batch(Q[:2])
        self._learn(Q)
        status = np.zeros(2, dtype=np.int64)
        _check_rows(Q[:2], 0, *self._plan, self._joints_all, self._joints_all, *self._args,
                     self._order, status, status.copy(), self._items_i, self._items_f,
                     self._row_items, False, self._no_hits, self._vpairs)

    def _active(self, tests: np.ndarray) -> np.ndarray:
        on = np.zeros(len(self._order), dtype=bool)
        on[tests] = True
        return self._order[on[self._order]]

    def _learn(self, Q: np.ndarray) -> None:
        """Order the tests by greedy set cover on ``Q``: every test run on every row (no early
        exit), then repeatedly the test that flags most of the rows no earlier test flags;
        tests that add nothing keep their previous order, behind."""
        T = len(self._order)
        c = self.checker
        if len(self._box_pairs):  # box pairs whose bounding spheres meet in most rows
            R, p = c.fk.joint_placements(Q)
            bc = np.einsum("lijn,lj->iln", R[c._bj], c._bc) + p[c._bj].transpose(1, 0, 2)
            k = self._box_pairs
            d = bc[:, c._pa[k]] - bc[:, c._pb[k]]
            rate = ((d * d).sum(axis=0) < c._pair_r2[k][:, None]).mean(axis=1)
            self._vpairs = k[rate >= VECTOR_RATE]
        hits = np.zeros((len(Q), T), dtype=np.bool_)
        status = np.zeros(len(Q), dtype=np.int64)
        _check_rows(np.ascontiguousarray(Q, dtype=float), 0, *self._plan, self._joints_all,
                     self._joints_all, *self._args_every, self._order, status, status.copy(),
                     self._items_i, self._items_f, self._row_items, True, hits, self._vpairs)
        left = np.ones(len(Q), dtype=bool)
        picked: list[int] = []
        while left.any():
            gain = hits[left].sum(axis=0)
            gain[picked] = 0
            best = int(np.argmax(gain))
            if gain[best] == 0:
                break
            picked.append(best)
            left &= ~hits[:, best]
        rest = self._order[~np.isin(self._order, picked)]
        self._order = np.concatenate([np.asarray(picked, dtype=np.int64), rest])
        self._plans: dict[tuple[int, int, bytes], tuple[np.ndarray, ...]] = {}

    def _observe(self, Q: np.ndarray) -> None:
        """Keep a sample of the configurations seen (newest first) and re-learn the order on
        it after a batch of at least :data:`LEARN_BATCH` rows or :data:`LEARN_EVERY` rows in
        all, so the order follows the workload (arms only, whole body, near a wall...)."""
        step = max(1, len(Q) // SAMPLE)
        self._recent.append(Q[::step][:SAMPLE])
        self._since += len(Q)
        if self._since >= LEARN_EVERY or len(Q) >= LEARN_BATCH:
            self._sample = np.concatenate([*self._recent[::-1], self._sample])[:SAMPLE]
            self._recent = []
            if len(self._sample) == SAMPLE:
                self._learn(self._sample)
                self._one = None
                self._since = 0
        elif len(self._recent) > SAMPLE:
            self._recent = self._recent[-SAMPLE:]

    def evaluate(self, Q: np.ndarray, links: np.ndarray, pairs: np.ndarray,
                 joint_moves: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``(maybe, touching)`` of ``Q`` for the world ``links`` and self ``pairs`` (as
        :meth:`SphereCollisionChecker._evaluate`): tests whose links do not move within the
        batch are run once, on its first row."""
        N = len(Q)
        if N == 0:
            return np.zeros(0, dtype=bool), np.zeros(0, dtype=bool)
        if self.checker.field is None:
            links = self._no_links
        self._observe(Q)
        if N == 1:  # every test on the one row (the planners' single-state calls: cached)
            key = (id(links), id(pairs))
            if self._one is None or self._one[0] != key:
                tests = np.concatenate([np.asarray(links, dtype=np.int64),
                                        self.L + np.asarray(pairs, dtype=np.int64)])
                self._one = (key, self._active(tests))
            s, _ = self._evaluate_rows(Q, self._one[1], self._joints_all, self._none)
            return s > 0, s == 2
        plan = self._plan_of(links, pairs, joint_moves)
        still_order, moving_order, joints, _, moving_v = plan
        if len(still_order):
            s, _ = self._evaluate_rows(Q[:1], still_order, joints, self._none)
            if s[0]:
                return np.ones(N, dtype=bool), np.full(N, s[0] == 2)
        s, _ = self._evaluate_rows(Q, moving_order, joints, moving_v)
        return s > 0, s == 2

    def _plan_of(self, links: np.ndarray, pairs: np.ndarray,
                 joint_moves: np.ndarray) -> tuple[np.ndarray, ...]:
        """The tests of a batch split by whether their links move within it (each in the
        learnt order), the joints that vary, and the box pairs tested block-wide: cached per
        (links, pairs, moving joints) until the order is learnt again."""
        key = (id(links), id(pairs), joint_moves.tobytes())
        got = self._plans.get(key)
        if got is not None:
            return got
        c = self.checker
        tests_l = np.asarray(links, dtype=np.int64)
        tests_p = np.asarray(pairs, dtype=np.int64)
        link_moves = (c._link_supp[tests_l] & joint_moves).any(axis=1)
        pair_moves = (c._pair_only[tests_p] & joint_moves).any(axis=1)
        jmov = (self._supports & joint_moves).any(axis=1)
        moving = np.concatenate([tests_l[link_moves], self.L + tests_p[pair_moves]])
        still = np.concatenate([tests_l[~link_moves], self.L + tests_p[~pair_moves]])
        vp = self._vpairs
        got = (self._active(still), self._active(moving), self._joints_all[jmov[1:]],
               vp[np.isin(self.L + vp, still)], vp[np.isin(self.L + vp, moving)])
        if len(self._plans) > 1024:
            self._plans = {}
        self._plans[key] = got
        return got

    def _evaluate_rows(self, Q: np.ndarray, order: np.ndarray, moving: np.ndarray,
                       vpairs: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Per row 0 free, 1 flagged by spheres, 2 by own shapes (deferred items settled);
        ``order``: the tests run; ``moving``: the joints whose placement varies within ``Q``;
        ``vpairs``: the box pairs among the tests settled block-wide (none for one row)."""
        N = len(Q)
        status = np.zeros(N, dtype=np.int64)
        flag = np.full(N, -1, dtype=np.int64)
        Qt = np.ascontiguousarray(Q, dtype=float)
        if N == 1:
            vpairs = self._none
        row = 0
        while row < N:
            row, n = _check_rows(Qt, row, *self._plan, self._joints_all, moving, *self._args,
                                  order, status, flag, self._items_i, self._items_f,
                                  self._row_items, False, self._no_hits, vpairs)
            self._settle(status, flag, n)
        return status, flag

    def _settle(self, status: np.ndarray, flag: np.ndarray, n: int) -> None:
        """Settle the deferred rows with coal: a row collides at its first colliding item."""
        if n == 0:
            return
        c = self.checker
        items, F = self._items_i[:n], self._items_f[:n]
        keep = self._keep
        if len(keep) < n:
            keep = self._keep = np.ones(len(self._items_i), dtype=np.int8)
        kept = _hulls_apart(self._items_i, self._items_f, n, self._hull_V, self._hull_n,
                            self._args[12], self._args[13], self._hull_tol, self._hull_R,
                            self._hull_p, keep, self._lg0, self._lg1, self._hull_c,
                            self._hull_r, *self._chunks, self._warm, self._warm_n,
                            self._surf_V, self._surf_n, *self._occupancy, status, flag,
                            self._hull_aoff, self._hull_adj, self._near, self._convex,
                            *self._triangles)
        if kept == 0:
            return
        req, res = c._coal_req, c._coal_res
        for i in np.flatnonzero(keep[:n]).tolist():
            row = int(items[i, 0])
            if status[row] == 2:  # the row already collides
                continue
            if self._collides(items[i], F[i], req, res):
                status[row] = 2
                flag[row] = items[i, 1]

    def _collides(self, item: np.ndarray, f: np.ndarray, req: Any, res: Any) -> bool:
        Ra, pa = f[:9].reshape(3, 3), f[9:12]
        c = self.checker
        if item[2] < 0:  # the link's geometries against the world's octree
            for g in range(int(self._lg0[item[1]]), int(self._lg1[item[1]])):
                geom, R, p = self._coal_geoms[g]
                res.clear()
                T = coal.Transform3s(Ra @ R, Ra @ p + pa)
                if coal.collide(geom, T, c._octree, c._octree_tf, req, res) > 0:
                    return True
            return False
        Rb, pb = f[12:21].reshape(3, 3), f[21:24]
        ga, Rga, pga = self._coal_geoms[int(item[2])]
        gb, Rgb, pgb = self._coal_geoms[int(item[3])]
        res.clear()
        Ta = coal.Transform3s(Ra @ Rga, Ra @ pga + pa)
        Tb = coal.Transform3s(Rb @ Rgb, Rb @ pgb + pb)
        return coal.collide(ga, Ta, gb, Tb, req, res) > 0
