"""Distance certificates for the link pairs of a limb whose relative pose depends on at most
three of the group's joints (a shoulder against the torso, an upper arm against the chest).

Their covering spheres overlap in nearly every configuration (neighbouring concave meshes), so
the sphere check sends them to coal almost every time. Their relative pose, though, is a
function of only the joints on the kinematic path between the two links,
``J = supp(a) Δ supp(b)``; when ``|J| ≤ 3`` a lower bound of the distance is tabulated once
on a grid over those joints' limits, and a *Lipschitz certificate* settles most states without coal:

    d(q) ≥ D(g) − Σ_{k∈J} ρ_k |q_k − g_k|

where ``g`` is the grid point nearest to ``q`` and ``D(g)`` a lower bound of the distance of
the two links' geometries at ``g``: the covering spheres' gap when that is large enough, else
``level = margin + Σ ρ_k h_k / 2`` when coal's collision test with ``level`` as security margin
finds them apart (so the whole cell of ``g`` is certified), else coal's distance. ``ρ_k``
bounds the distance of any point of the link on ``k``'s side of the path from the axis of
joint ``k``: rotating joint ``k`` by ``δ`` moves that link rigidly relative to the other by at
most ``ρ_k |δ|`` (chord ≤ radius × angle), and changing the joints one at a time adds the
bounds. ``ρ_k`` is the distance of the next joint's origin from the axis plus the chain's offset
lengths further down plus the link's farthest point (mesh vertices, or covering spheres),
which rotations keep, so it holds in every configuration. A state whose certificate is above
the margin is free of that pair under coal's check with the margin; the others are asked to
coal at the state itself — after two compiled proofs that give coal's answer
(:func:`_prove`: GJK on the geometries' hulls proves a pair apart; a vertex of one mesh
nearer than the margin to a triangle of the other proves it within) — so the answer stays
exactly the check's. A pair certified at every
grid point is dropped altogether. Grid steps ``h_k = 2·slack/ρ_k``, coarsened to fit
``max_points``.

Written here because neither coal nor pinocchio tabulates distances over joint subspaces.
The query (:func:`_uncertified`) is compiled with numba: the planners call the check with one
to a few dozen states at a time, where numpy's cost per call (some microseconds per operation,
a dozen operations) would exceed the check itself.
"""

from __future__ import annotations

import itertools
import os
from collections.abc import Iterable
from typing import Any

import coal
import numba as nb
import numpy as np

from passo.collision import BatchKinematics, SphereModel
from passo.collision._sphere_kernels import (
    PROVED_APART,
    fk_block,
    pair_apart,
    pose_geometry,
    vertex_near_triangle,
)
from passo.collision.compiled_sphere_check import (
    HULL_TOL_PAD,
    hull_vertices,
    kinematic_plan,
    mesh_triangles,
    polytope_graph,
)
from passo.planning.pair_grid_cache import certificate_key, load_tables, save_tables

#: Added to the margin the certificates must clear [m] (coal's and pinocchio's round-off).
EPS = 1e-5


@nb.njit(cache=True)
def _uncertified(X: np.ndarray, iq: np.ndarray, lo: np.ndarray, h: np.ndarray,
                 nmax: np.ndarray, stride: np.ndarray, offset: np.ndarray, rho: np.ndarray,
                 D: np.ndarray, limit: float) -> np.ndarray:
    """``(N, T)`` True where table ``t``'s certificate at state ``n`` is not above ``limit``."""
    N, T, K = X.shape[0], iq.shape[0], iq.shape[1]
    out = np.zeros((N, T), dtype=np.bool_)
    for n in range(N):
        for t in range(T):
            flat = offset[t]
            slack = 0.0
            for k in range(K):
                q = X[n, iq[t, k]]
                i = min(max(np.rint((q - lo[t, k]) / h[t, k]), 0.0), nmax[t, k])
                flat += int(i) * stride[t, k]
                slack += rho[t, k] * abs(q - (lo[t, k] + i * h[t, k]))
            out[n, t] = D[flat] - slack <= limit
    return out


@nb.njit(cache=True)
def _prove(X: np.ndarray, n_bad: np.ndarray, t_bad: np.ndarray, pair: np.ndarray,
           joint: np.ndarray, g0: np.ndarray, g1: np.ndarray, gR: np.ndarray, gp: np.ndarray,
           V: np.ndarray, nV: np.ndarray, hc: np.ndarray, hr: np.ndarray, warm: np.ndarray,
           warm_n: np.ndarray, tol: float, parent: np.ndarray, kind: np.ndarray,
           axis: np.ndarray, aligned: np.ndarray, iq: np.ndarray, MR: np.ndarray,
           Mp: np.ndarray, ident: np.ndarray, P: np.ndarray, aoff: np.ndarray,
           adj: np.ndarray, PV: np.ndarray, nPV: np.ndarray, TR: np.ndarray, TC: np.ndarray,
           TRad: np.ndarray, nT: np.ndarray, near: float) -> np.ndarray:
    """Per state ``n_bad[i]`` and tabulated pair ``t_bad[i]``: 0 when GJK
    (:func:`passo.collision._sphere_kernels.pair_apart`) proves every geometry of one link
    more than ``tol`` from every geometry of the other, on polytopes containing them (``V,
    nV``: a mesh's hull, a box's corners; ``nV = 0``: no polytope, never proved); 2 when a
    vertex of one mesh is less than ``near`` (just under the margin) from a triangle of the
    other (:func:`passo.collision._sphere_kernels.vertex_near_triangle`: within the margin as coal
    tests them); else 1 (coal
    decides). The joint placements of the rows asked (the compiled kinematics of
    :mod:`passo.collision._sphere_kernels`, one row at a time) are left in ``P (N, nj, 12)``
    for coal."""
    nj, G = parent.shape[0], V.shape[0]
    Rs, ps = np.zeros((G, 3, 3)), np.zeros((G, 3))
    W = np.empty((4, 3))
    IA, IB = np.zeros(4, dtype=np.int64), np.zeros(4, dtype=np.int64)
    RB = np.zeros((nj, 12, 1))
    RB[0, 0, 0] = RB[0, 4, 0] = RB[0, 8, 0] = 1.0
    Qt = np.empty((X.shape[1], 1))
    TT, cs, R0, M = np.empty((9, 1)), np.empty((2, 1)), np.empty((3, 3)), np.empty((3, 3))
    R1, p1 = np.zeros((nj, 3, 3)), np.zeros((nj, 3))
    joints = np.arange(1, nj)
    F = np.empty((1, 24))
    out = np.ones(n_bad.shape[0], dtype=np.int8)
    last = -1
    for i in range(n_bad.shape[0]):
        n = n_bad[i]
        if n != last:
            for k in range(X.shape[1]):
                Qt[k, 0] = X[n, k]
            fk_block(Qt, 0, 1, joints, parent, kind, axis, aligned, iq, MR, Mp, ident, RB, TT,
                     cs, R0, M, R1, p1)
            for j in range(nj):
                for e in range(12):
                    P[n, j, e] = RB[j, e, 0]
            last = n
        la, lb = pair[t_bad[i], 0], pair[t_bad[i], 1]
        ok = True
        for li in (la, lb):
            for e in range(12):
                F[0, e] = P[n, joint[li], e]
            for g in range(g0[li], g1[li]):
                if nV[g] == 0:
                    ok = False
                pose_geometry(F, 0, 0, g, gR, gp, Rs, ps)
        apart, close = ok, False
        for ga in range(g0[la], g1[la]):
            for gb in range(g0[lb], g1[lb]):
                if ok and pair_apart(V, aoff, adj, Rs, ps, ga, gb, tol, hc, hr, warm, warm_n,
                                     IA, IB, W) == PROVED_APART:
                    continue
                apart = False
                if (vertex_near_triangle(ga, gb, Rs, ps, PV, nPV, TR, TC, TRad, nT, hc, hr, near)
                        or vertex_near_triangle(gb, ga, Rs, ps, PV, nPV, TR, TC, TRad, nT, hc,
                                                 hr, near)):
                    close = True
                    break
            if close:
                break
        out[i] = 2 if close else (0 if apart else 1)
    return out


def _axis(model: Any, j: int) -> np.ndarray:
    """Unit rotation axis of revolute joint ``j`` in its own frame."""
    name = model.joints[j].shortname()
    if name[-1] in "XYZ" and name.startswith(("JointModelRX", "JointModelRY", "JointModelRZ")):
        return np.eye(3)["XYZ".index(name[-1])]
    a = np.asarray(model.joints[j].extract().axis, dtype=float)
    return a / np.linalg.norm(a)


def _revolute(model: Any, j: int) -> bool:
    """A one-angle revolute joint with finite limits (a grid can span them)."""
    jm = model.joints[j]
    if jm.nq != 1 or not jm.shortname().startswith("JointModelR"):
        return False
    lo, hi = model.lowerPositionLimit[jm.idx_q], model.upperPositionLimit[jm.idx_q]
    return bool(np.isfinite(lo) and np.isfinite(hi) and 0 <= hi - lo <= 4 * np.pi)


class PairDistanceGrid:
    """Tabulated distances and certificates for the pairs of a reduced robot with small ``|J|``.

    Args:
        model: the pinocchio model of the robot reduced to the group (every joint a group joint).
        geom_model: its collision model.
        spheres: a covering :class:`~passo.collision.SphereModel` of ``geom_model``.
        pairs: candidate link pairs (names); those with ``1 ≤ |J| ≤ max_joints`` over revolute
            joints are taken, see :attr:`pairs`.
        margin: the clearance [m] the check demands (coal's security margin).
        slack: target of ``ρ_k h_k / 2`` [m], the most a grid point's distance can drop to
            the farthest state it answers for along one joint (sets the grid step ``h_k``).
        max_points: grid points per joint subset at most (the step grows to fit).
        cache_dir: a directory where the tables are saved and looked up
            (:mod:`passo.planning.pair_grid_cache`; ``None``: tabulated every time).
    """

    def __init__(self, model: Any, geom_model: Any, spheres: SphereModel,
                 pairs: Iterable[tuple[str, str]], *, margin: float, max_joints: int = 3,
                 slack: float = 0.003, max_points: int = 32768,
                 cache_dir: str | os.PathLike[str] | None = None) -> None:
        self.model = model
        self.geom_model = geom_model
        self.margin = float(margin)
        self.fk = BatchKinematics(model, np.float64)
        names = list(spheres.link_names)
        self._geoms: dict[int, list[tuple[Any, Any]]] = {li: [] for li in range(len(names))}
        for go in geom_model.geometryObjects:
            li = names.index(model.frames[go.parentFrame].name)
            self._geoms[li].append((go.geometry, go.placement))
        self._polytopes()
        bj, self._bound_c, self._bound_r = spheres.link_bounds()
        supp = [set(int(k) for k in model.supports[int(j)]) - {0} for j in bj]
        self._joint = bj
        self._joint_i = np.asarray(bj, dtype=np.int64)
        self._spheres = spheres
        self.pairs: list[tuple[str, str]] = []
        self._tables: list[dict[str, Any]] = []
        self.build_coal_calls = 0
        pairs = [(str(a), str(b)) for a, b in pairs]
        key = None
        if cache_dir is not None:
            key = certificate_key(model, geom_model, spheres, pairs, {
                "margin": self.margin, "max_joints": max_joints, "slack": slack,
                "max_points": max_points})
            loaded = load_tables(cache_dir, key, nq=model.nq, links=names)
            #: the tables came from :mod:`passo.planning.pair_grid_cache` (no coal at set-up)
            self.from_cache = loaded is not None
            if loaded is not None:
                self._tables, self.pairs = loaded
                self._pack()
                self.coal_calls = 0
                return
        self.from_cache = False
        for name_a, name_b in pairs:
            if name_a not in names or name_b not in names:
                continue
            a, b = names.index(name_a), names.index(name_b)
            J = tuple(sorted(supp[a] ^ supp[b]))
            if not 1 <= len(J) <= max_joints or not all(_revolute(model, k) for k in J):
                continue
            rho = np.array([self._reach(k, b if k in supp[b] else a) for k in J])
            self._tables.append(self._tabulate(J, a, b, rho, slack, max_points))
            self.pairs.append((name_a, name_b))
        if key is not None and cache_dir is not None:
            try:
                save_tables(cache_dir, key, self._tables, self.pairs)
            except OSError:  # a read-only or full cache: the tables are kept in memory only
                pass
        self._pack()
        self.coal_calls = 0

    # --- construction ---------------------------------------------------------------------

    def _link_points(self, link: int) -> tuple[np.ndarray, np.ndarray]:
        """Points and radii in the link's joint frame whose balls hold the link's geometry:
        a mesh's vertices (its hull holds it; a convex function of the point — a distance to
        a point or a line — is largest at a vertex), other shapes' covering spheres."""
        from passo.collision.sphere_model import shape_vertices

        sm = self._spheres
        pts, rad = [], []
        for gi in np.unique(sm.geometry[sm.link == link]).tolist():
            go = self.geom_model.geometryObjects[gi]
            v = shape_vertices(go.geometry)
            if v is not None and not isinstance(go.geometry, (coal.Box, coal.Sphere)):
                pts.append(v @ go.placement.rotation.T + go.placement.translation)
                rad.append(np.zeros(len(v)))
            else:
                sel = sm.geometry == gi
                pts.append(sm.center_joint[sel])
                rad.append(sm.radius[sel])
        return np.concatenate(pts), np.concatenate(rad)

    def _reach(self, k: int, link: int) -> float:
        """Farthest any point of ``link`` can be from the axis of joint ``k`` (an ancestor on
        the path): the link's own joint — its points' distance from the axis; otherwise the
        next joint's origin's distance from the axis plus the offsets further down the chain
        plus the link's farthest point from its joint (distance to a line is 1-Lipschitz,
        rotations keep lengths)."""
        m, j = self.model, int(self._joint[link])
        chain = [int(i) for i in m.supports[j]]
        below = chain[chain.index(k) + 1:]
        axis = _axis(m, k)
        c, r = self._link_points(link)
        if not below:
            return float(np.max(np.linalg.norm(c - np.outer(c @ axis, axis), axis=1) + r))
        t = m.jointPlacements[below[0]].translation
        off = float(np.linalg.norm(t - (t @ axis) * axis))
        arm = sum(float(np.linalg.norm(m.jointPlacements[i].translation)) for i in below[1:])
        return off + arm + float(np.max(np.linalg.norm(c, axis=1) + r))

    def _tabulate(self, J: tuple[int, ...], a: int, b: int, rho: np.ndarray, slack: float,
                  max_points: int) -> dict[str, Any]:
        """The grid of pair (a, b) over joints ``J``: at each point ``g`` a lower bound ``D(g)``
        of the pair's distance: the spheres' gap; where that is below ``level``, ``level``
        itself when coal finds the pair farther apart than ``level`` (its collision test with
        ``level`` as security margin, cheaper than a distance), else coal's distance."""
        m = self.model
        iq = np.array([int(m.joints[k].idx_q) for k in J])
        lo, hi = m.lowerPositionLimit[iq].astype(float), m.upperPositionLimit[iq].astype(float)
        h = 2.0 * slack / np.maximum(rho, 1e-9)
        while True:
            n = np.floor((hi - lo) / h).astype(int) + 2
            if int(np.prod(n)) <= max_points:
                break
            h *= 1.1
        axes = [lo[i] + h[i] * np.arange(n[i]) for i in range(len(J))]
        G = np.array(list(itertools.product(*axes)))  # (M, |J|), row-major over the axes
        Q = np.tile(0.5 * (m.lowerPositionLimit + m.upperPositionLimit), (len(G), 1))
        Q[:, iq] = G
        R, p = self.fk.joint_placements(Q)
        # a point free at `level` certifies every state of its cell (ρ·|q − g| ≤ ρ·h/2)
        level = self.margin + 2 * EPS + float(rho @ (0.5 * h))
        D = self._sphere_gap(a, b, R, p, level)
        req, res = coal.CollisionRequest(), coal.CollisionResult()
        req.security_margin = level
        for g in np.flatnonzero(D < level).tolist():
            self.build_coal_calls += 1
            if not self._collide(a, b, R[..., g], p[..., g], req, res):
                D[g] = level
            else:  # nearer than the level: coal's distance, for the states right by g
                D[g] = self._distance(a, b, R[..., g], p[..., g])
        strides = [*np.cumprod(n[::-1])[::-1][1:].tolist(), 1]
        return {"iq": iq, "lo": lo, "h": h, "n": n, "strides": np.asarray(strides), "D": D,
                "rho": rho, "pair": (a, b)}

    def _sphere_gap(self, a: int, b: int, R: np.ndarray, p: np.ndarray,
                    enough: float) -> np.ndarray:
        """``(M,)`` lower bound of the distance of links a and b: the gap of their bounding
        spheres, and where that is below ``enough`` the gap of their covering spheres."""
        sm = self._spheres
        ja, jb = int(self._joint[a]), int(self._joint[b])
        ca = BatchKinematics.transform(R[ja], p[ja], self._bound_c[a][None])[:, 0]  # (3, M)
        cb = BatchKinematics.transform(R[jb], p[jb], self._bound_c[b][None])[:, 0]
        gap = np.linalg.norm(ca - cb, axis=0) - self._bound_r[a] - self._bound_r[b]
        near = np.flatnonzero(gap < enough)
        sa, sb = sm.link == a, sm.link == b
        ra, rb = sm.radius[sa][:, None, None], sm.radius[sb][None, :, None]
        for s in range(0, len(near), 512):
            g = near[s:s + 512]
            Xa = BatchKinematics.transform(R[ja][..., g], p[ja][:, g], sm.center_joint[sa])
            Xb = BatchKinematics.transform(R[jb][..., g], p[jb][:, g], sm.center_joint[sb])
            d = np.sqrt(((Xa[:, :, None] - Xb[:, None]) ** 2).sum(axis=0))  # (Sa, Sb, m)
            gap[g] = (d - ra - rb).min(axis=(0, 1))
        return gap

    def _polytopes(self) -> None:
        """Per link its geometries (``_g0[l] … _g1[l]``) with their placements and the
        polytopes around them (:func:`~passo.collision.compiled_sphere_check.hull_vertices`),
        for the GJK proofs that spare coal."""
        order = [(li, g, M) for li, gs in self._geoms.items() for g, M in gs]
        order.sort(key=lambda e: e[0])
        L = len(self._geoms)
        self._g0, self._g1 = np.zeros(L, dtype=np.int64), np.zeros(L, dtype=np.int64)
        for k, (li, _, _) in enumerate(order):  # sorted by link: one range each
            if self._g1[li] == 0:
                self._g0[li] = k
            self._g1[li] = k + 1
        hulls = [hull_vertices(g) for _, g, _ in order]
        m = max([1] + [len(h) for h in hulls if h is not None])
        G = max(1, len(order))
        self._hull_V, self._hull_n = np.zeros((G, m, 3)), np.zeros(G, dtype=np.int64)
        self._gR, self._gp = np.tile(np.eye(3), (G, 1, 1)), np.zeros((G, 3))
        self._hull_c, self._hull_r = np.zeros((G, 3)), np.zeros(G)
        for k, ((_, _, M), h) in enumerate(zip(order, hulls, strict=True)):
            self._gR[k], self._gp[k] = M.rotation, M.translation
            if h is not None:
                self._hull_V[k, :len(h)], self._hull_n[k] = h, len(h)
                self._hull_c[k] = 0.5 * (h.min(axis=0) + h.max(axis=0))
                self._hull_r[k] = float(np.max(np.linalg.norm(h - self._hull_c[k], axis=1)))
        self._warm = np.zeros((G, G, 8), dtype=np.int64)  # GJK's last simplex per pair
        self._warm_n = np.zeros((G, G), dtype=np.int64)
        self._kplan = kinematic_plan(self.model)
        self._aoff, self._adj = polytope_graph(self._hull_V, self._hull_n)
        self._triangles = mesh_triangles([g for _, g, _ in order], self._hull_V, self._hull_n)
        #: a vertex nearer than this to the other mesh's triangle fails coal's margin
        self._near = max(0.0, self.margin - HULL_TOL_PAD)

    def _transforms(self, li: int, R: np.ndarray, p: np.ndarray) -> list[tuple[Any, Any]]:
        j = int(self._joint[li])
        return [(g, coal.Transform3s(R[j] @ M.rotation, R[j] @ M.translation + p[j]))
                for g, M in self._geoms[li]]

    def _distance(self, a: int, b: int, R: np.ndarray, p: np.ndarray) -> float:
        """coal's distance of links a and b at one configuration (``≤ 0``: touching)."""
        best = np.inf
        req, res = coal.DistanceRequest(), coal.DistanceResult()
        for (ga, Ta), (gb, Tb) in itertools.product(self._transforms(a, R, p),
                                                    self._transforms(b, R, p)):
            res.clear()
            best = min(best, float(coal.distance(ga, Ta, gb, Tb, req, res)))
        return best

    def _collide(self, a: int, b: int, R: np.ndarray, p: np.ndarray, req: Any, res: Any) -> bool:
        """coal: are links a and b within ``req``'s security margin at one configuration?"""
        for (ga, Ta), (gb, Tb) in itertools.product(self._transforms(a, R, p),
                                                    self._transforms(b, R, p)):
            res.clear()
            if coal.collide(ga, Ta, gb, Tb, req, res) > 0:
                return True
        return False

    # --- queries ---------------------------------------------------------------------------

    def _pack(self) -> None:
        """All tables as padded arrays (as many joints each as the largest; a missing joint has
        one grid point and ``ρ = 0``), so that one set of array operations answers them all.
        A pair certified at every grid point is far from the margin over its joints' whole
        range — whatever the rest of the group does — and is dropped from the queries."""
        keep = [t for t in self._tables if np.any(t["D"] - float(t["rho"] @ (0.5 * t["h"]))
                                                  <= self.margin + EPS)]
        kept = {id(t) for t in keep}
        self.proven_free = [t["pair"] for t in self._tables if id(t) not in kept]
        self._tables = keep
        T, K = len(keep), max([len(t["iq"]) for t in keep], default=1)
        self._iq = np.zeros((T, K), dtype=np.int64)
        self._lo, self._h, self._rho = np.zeros((T, K)), np.ones((T, K)), np.zeros((T, K))
        self._nmax, self._stride = np.zeros((T, K)), np.zeros((T, K), dtype=np.int64)
        self._offset = np.zeros(T, dtype=np.int64)
        self._pair = np.array([t["pair"] for t in keep], dtype=np.int64).reshape(T, 2)
        start = 0
        for r, t in enumerate(keep):
            k = len(t["iq"])
            self._iq[r, :k], self._iq[r, k:] = t["iq"], t["iq"][0]
            self._lo[r, :k], self._h[r, :k], self._rho[r, :k] = t["lo"], t["h"], t["rho"]
            self._nmax[r, :k], self._stride[r, :k] = t["n"] - 1, t["strides"]
            self._offset[r] = start
            start += len(t["D"])
        self._D = np.concatenate([t["D"] for t in keep]) if keep else np.zeros(0)
        if keep:  # compile (or load) the queries once here, not in the first plan
            _uncertified(np.zeros((1, self.model.nq)), self._iq, self._lo, self._h,
                         self._nmax, self._stride, self._offset, self._rho, self._D, 0.0)
            if self._kplan is not None:
                none = np.zeros(0, dtype=np.int64)
                _prove(np.zeros((1, self.model.nq)), none, none, self._pair, self._joint_i,
                       self._g0, self._g1, self._gR, self._gp, self._hull_V, self._hull_n,
                       self._hull_c, self._hull_r, self._warm, self._warm_n, 1.0, *self._kplan,
                       np.zeros((1, self.model.njoints, 12)), self._aoff, self._adj,
                       *self._triangles, self._near)

    def check(self, X: np.ndarray) -> np.ndarray:
        """``(N,)`` bool: True where a tabulated pair is within the margin (coal says so);
        False where every tabulated pair is farther than the margin."""
        X = np.atleast_2d(np.asarray(X, dtype=float))
        hit = np.zeros(len(X), dtype=bool)
        if len(self._D) == 0:
            return hit
        bad = _uncertified(X, self._iq, self._lo, self._h, self._nmax, self._stride,
                           self._offset, self._rho, self._D, self.margin + EPS)
        n_bad, t_bad = (np.ascontiguousarray(a) for a in np.nonzero(bad))  # as compiled
        if len(n_bad) == 0:
            return hit
        nj = self.model.njoints
        P = np.empty((len(X), nj, 12))
        if self._kplan is None:  # a joint kind the compiled kinematics lacks: coal for all
            R, p = self.fk.joint_placements(X)
            P[:, :, :9] = R.transpose(3, 0, 1, 2).reshape(len(X), nj, 9)
            P[:, :, 9:] = p.transpose(2, 0, 1)
        near = np.ones(len(n_bad), dtype=np.int8) if self._kplan is None else _prove(X, n_bad, t_bad, self._pair, self._joint_i, self._g0, self._g1, self._gR,
                      self._gp, self._hull_V, self._hull_n, self._hull_c, self._hull_r,
                      self._warm, self._warm_n, self.margin + HULL_TOL_PAD, *self._kplan, P,
                      self._aoff, self._adj, *self._triangles, self._near)
        hit[n_bad[near == 2]] = True  # a vertex of one mesh within the margin of the other
        n_bad, t_bad = n_bad[near == 1], t_bad[near == 1]
        req, res = coal.CollisionRequest(), coal.CollisionResult()
        req.security_margin = self.margin
        for n, t in zip(n_bad.tolist(), t_bad.tolist()):
            if hit[n]:
                continue
            a, b = self._pair[t]
            self.coal_calls += 1
            hit[n] = self._collide(int(a), int(b), P[n, :, :9].reshape(nj, 3, 3), P[n, :, 9:],
                                   req, res)
        return hit
