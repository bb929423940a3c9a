"""Cut bounds: the heading-lattice bound carried through the bottlenecks of the 2D path field.

``heading_lattice`` (:mod:`passo.footsteps.heading_lattice`) is exact in heading but blind to
walls: beyond a doorway it prices the straight line through the wall, and the corner the route
turns in the doorway is not charged. A **cut** is meant to repair that (on the built-in room it
barely does, see below). Let ``f(s)`` be a value per foot
cell (the 2D path field of ``stance_path`` at the foot's grid cell, see below) and ``r`` a
level; ``F = {s : f(s) > r}`` is the far side, and the search target's link states lie outside
``F``. Every path from ``s ∈ F`` to the target has a first state ``q ∉ F``, whose predecessor
lies in ``F``; call that set ``Q`` (states with ``f(q) ≤ r`` and a search edge from a state
with ``f > r``). Before ``q`` the path only takes table steps, so with the linear potential
``φ_u`` and the reduced costs ``c' ≥ 0`` of the heading lattice,

    cost(s → q) = φ_u(s) - φ_u(q) + Σ c'  ≥  φ_u(s) - φ_u(q) + D_u(a_s, a_q),

``D_u`` the shortest reduced-cost path between the (heading bin, side) classes. With any
admissible ``h`` at ``q`` (the planner's own heuristic, lower cuts included),

    h*(s) ≥ min_{q ∈ Q} [φ_u(s) - φ_u(q) + D_u(a_s, a_q) + h(q)] = φ_u(s) + T_u(a_s),

``T_u`` a Dijkstra over the ``2B`` classes from the sources ``min_{q ∈ a} (h(q) - φ_u(q))``.
``h_cut(s) = max_u φ_u(s) + T_u(a_s)`` is **admissible** wherever ``h`` is (not consistent
across a cut's edge: ARA* re-opens at ε = 1). At a doorway ``Q`` is the band of states in the
opening, so the bound charges the turn the route makes there and never prices a line through
a wall.

``Q`` is enumerated exactly over a superset: every search edge ``p → q`` of the step table
from a foot cell with ``f(p) > r`` near the level set (a window of a step's length), where
both soles may be free. "May be free" is a necessary condition of every sole check mode
but the permissive ``incircle`` one: the two inscribed circles at the ends of the sole's long
axis (the centre one only for ``incircle``) must not be blocked, tested with
``D(c) + |x - c|`` — an upper bound of the distance from ``x`` to the nearest blocked cell
(see :mod:`passo.footsteps.sole_check`). A superset of ``Q`` only lowers the bound.

``f`` per foot cell is ``Δ = f_target - f_root``, the difference of the 2D path fields
from the target and from the search's root (the same grid graph as ``stance_path``): it falls
along the 2D path, and at a bottleneck its level set separates the root's side from the
target's. Passable grid cells keep it; impassable ones that may still hold a sole centre take
the largest value within two cells (the faces of a wall take their own side's values); ``+∞``
where no sole centre fits (no states there). Levels: ``Δ`` at the narrowest points of the 2D
path from the root (local clearance minima below ``NARROW`` × the median clearance along it,
at most ``MAX_CUTS``). Any choice of ``f`` and levels is sound — only the exits must be
enumerated exactly — so these choices only decide how strong the bound is. Measured on the
built-in room: it does not pay (docs/footsteps.md, *Performance*), hence opt-in. Cuts are
chained from the target outwards (the sources of one cut use the bound with the cuts below it)
and a state uses the highest cut below its own ``f``. Written by hand (no library offers bounds over a footstep
lattice); numba, since ``Q`` is a loop over a band of states and their steps.
"""

from __future__ import annotations

import math
from typing import Any

import numba
import numpy as np
from numpy.typing import NDArray
from scipy import ndimage
from scipy.sparse.csgraph import dijkstra

from passo.footsteps.heading_lattice import _dijkstra_dense
from passo.footsteps.search_kernel import heuristic as kernel_heuristic

MAX_CUTS = 3
NARROW = 0.6
DELTA_MARGIN = 0.0


@numba.njit(cache=True, inline="always")
def _maybe_free(x, y, yaw, a, D, ox, oy, res, r_in):
    """Necessary condition of a free sole at ``(x, y, yaw)``: its end incircles are not blocked."""
    ca = math.cos(yaw)
    sa = math.sin(yaw)
    Hd, Wd = D.shape
    for t in (-a, a):
        px = x + t * ca
        py = y + t * sa
        i = math.floor((px - ox) / res)
        j = math.floor((py - oy) / res)
        if i < 0 or j < 0 or i >= Wd or j >= Hd:
            return False
        dx = px - (ox + (i + 0.5) * res)
        dy = py - (oy + (j + 0.5) * res)
        if D[j, i] + math.sqrt(dx * dx + dy * dy) < r_in:
            return False
    return True


@numba.njit(cache=True)
def _cut_sources(r, pcells, nx, ny, B, step, fcell, start, dix, diy, nb, D, ox, oy, res, r_in, a_len,
                 H, out):
    """``out[j, k] = min (h(q) - φ_j(q))`` over the states ``q`` of class ``k`` reached by a
    search edge from the states of the foot cells ``pcells`` (``f > r``) with ``f(q) ≤ r``."""
    lx, ly, sx, sy = H[0], H[1], H[2], H[3]
    ux, uy, al, rx, ry = H[22], H[23], H[25], H[26], H[27]
    J = len(ux)
    for idx in range(len(pcells)):
        cell = pcells[idx]
        ix = cell % nx
        iy = cell // nx
        for k in range(2 * B):
            if start[k] == start[k + 1]:
                continue
            if not _maybe_free(lx[ix], ly[iy], (k // 2) * step, a_len, D, ox, oy, res, r_in):
                continue
            side = 1 - k % 2
            for e in range(start[k], start[k + 1]):
                qx = ix + dix[e]
                qy = iy + diy[e]
                if qx < 0 or qy < 0 or qx >= nx or qy >= ny:
                    continue
                if fcell[qy * nx + qx] > r:
                    continue
                qb = nb[e]
                if not _maybe_free(lx[qx], ly[qy], qb * step, a_len, D, ox, oy, res, r_in):
                    continue
                hq = kernel_heuristic(qx, qy, qb, side, H)
                nk = 2 * qb + side
                mx = lx[qx] + sx[nk] - rx
                my = ly[qy] + sy[nk] - ry
                for j in range(J):
                    v = hq - al[j] * (ux[j] * mx + uy[j] * my)
                    if v < out[j, nk]:
                        out[j, nk] = v


def _levels(f: NDArray[np.float64], cut: NDArray[np.float64], clear: NDArray[np.float64],
            root: tuple[int, int], band: float) -> list[float]:
    """Bottleneck levels: along the 2D path from the root cell down the field ``f``, the values
    at the local minima of the clearance ``clear`` below ``NARROW`` × its median (at most
    ``MAX_CUTS``, the narrowest first, ``3·band`` apart in ``f``, above ``floor``)."""
    Hc, Wc = f.shape
    j, i = root
    path: list[tuple[int, int]] = []
    while np.isfinite(f[j, i]) and len(path) < 4 * (Hc + Wc):
        path.append((j, i))
        best = (f[j, i], j, i)
        for dj in (-1, 0, 1):
            for di in (-1, 0, 1):
                jj, ii = j + dj, i + di
                if 0 <= jj < Hc and 0 <= ii < Wc and np.isfinite(f[jj, ii]) and f[jj, ii] < best[0]:
                    best = (f[jj, ii], jj, ii)
        if best[1:] == (j, i):
            break
        j, i = best[1], best[2]
    if len(path) < 3:
        return []
    c = np.array([clear[p] for p in path])
    v = np.array([cut[p] for p in path])
    med = float(np.median(c))
    out: list[float] = []
    for k in np.argsort(c, kind="stable"):
        if c[k] > NARROW * med or len(out) >= MAX_CUTS:
            break
        if np.isfinite(v[k]) and all(abs(v[k] - o) >= 6 * band for o in out):
            out.append(float(v[k]))
    return sorted(out)


class CutBound:
    """Cuts for a planner's lattice (see the module docstring); :meth:`build` after calibration.

    Args:
        lattice, table, checker: The planner's lattice, step table and sole checker.
        forward: Search direction (the edges used are the search's).
    """

    def __init__(self, lattice: Any, table: Any, checker: Any, forward: bool) -> None:
        B = lattice.bins
        groups = table.forward if forward else table.backward
        start, dix, diy, nb = [0], [], [], []
        for b in range(B):
            for side in (0, 1):
                g = groups[2 * b + ((1 - side) if forward else side)]
                dix.append(np.asarray(g[0], np.int64))
                diy.append(np.asarray(g[1], np.int64))
                nb.append(np.asarray(g[2], np.int64))
                start.append(start[-1] + len(g[3]))
        self.start = np.asarray(start, np.int64)
        self.dix, self.diy, self.nb = (np.concatenate(v) for v in (dix, diy, nb))
        cs = lattice.cell_size
        self.step_len = float(np.hypot(self.dix, self.diy).max(initial=0.0)) * cs
        self.lattice, self.checker = lattice, checker
        a_half = checker.half[0]
        self.a_len = 0.0 if checker.mode == "incircle" else max(0.0, a_half - checker.r_in)
        self.levels: list[float] = []
        self.cidx = np.full(1, -1, np.int8)
        self.T = np.zeros(1)

    def _field(self, h: Any, grid: NDArray[np.float64]) -> NDArray[np.float64]:
        """A grid field per cell (see the module docstring): passable cells keep it, impassable
        ones that may hold a sole centre take the largest value within two cells, ``+∞`` where
        no sole centre fits."""
        k = max(1, round(h.cell / self.checker.res))
        res = self.checker.res
        Dp = np.full((grid.shape[0] * k, grid.shape[1] * k), -np.inf)
        Dp[:self.checker.D.shape[0], :self.checker.D.shape[1]] = self.checker.D
        self._clear = Dp.reshape(grid.shape[0], k, grid.shape[1], k).max(axis=(1, 3))
        # D(c) + |p - c| - res/2 bounds the distance from p to the nearest blocked square from above
        host = self._clear + 0.5 * res * math.sqrt(2) - 0.5 * res >= self.checker.r_in
        g = np.where(np.isfinite(grid), grid, -np.inf)
        dil = ndimage.maximum_filter(g, size=5, mode="constant", cval=-np.inf)
        f = np.where(np.isfinite(grid), grid, dil)
        f = np.where(host, f, np.inf)
        return np.where(np.isnan(f), -np.inf, f)

    def _root_field(self, h: Any, root_cell: tuple[int, int]) -> NDArray[np.float64] | None:
        """The 2D path length from the search's root (the same grid graph as ``h.grid``)."""
        idx = getattr(h, "_csidx", None)
        if idx is None or idx[root_cell] < 0:
            return None
        dist = dijkstra(h._csgraph, directed=False, indices=int(idx[root_cell]))
        out = np.full(idx.shape, np.inf)
        out[idx >= 0] = dist
        return out

    def build(self, h: Any) -> None:
        """Levels, per-cell cut index and the tables ``T`` (after ``h`` is bound and calibrated)."""
        ab = h.abstract
        lat = self.lattice
        nx, ny, B = lat.nx, lat.ny, lat.bins
        J = len(ab.ux)
        self.levels = []
        self.cidx = np.full(nx * ny, -1, np.int8)
        self.T = np.zeros(0)
        if h.grid is None or not len(h._lx) or h.root is None:
            return
        Hc, Wc = h.grid.shape
        ri, rj = np.floor((h.root - h.origin) / h.cell).astype(np.int64)
        if not (0 <= rj < Hc and 0 <= ri < Wc):
            return
        fr = self._root_field(h, (int(rj), int(ri)))
        if fr is None:
            return
        ft = self._field(h, h.grid)
        # the cut field Δ = f_target - f_root: it falls along the 2D path, and a bottleneck's
        # level separates the side of the root from the side of the target
        with np.errstate(invalid="ignore"):
            delta = np.where(np.isfinite(h.grid) & np.isfinite(fr), h.grid - fr, np.nan)
        f = self._field(h, np.where(np.isfinite(delta), delta, np.inf))
        ci = np.floor((h._lx - h.origin[0]) / h.cell).astype(np.int64)
        cj = np.floor((h._ly - h.origin[1]) / h.cell).astype(np.int64)
        inside = (ci[None, :] >= 0) & (ci[None, :] < Wc) & (cj[:, None] >= 0) & (cj[:, None] < Hc)

        def per_cell(a: NDArray[np.float64]) -> NDArray[np.float64]:
            v = np.where(inside, a[np.clip(cj, 0, Hc - 1)[:, None], np.clip(ci, 0, Wc - 1)[None, :]], np.inf)
            return np.ascontiguousarray(v.ravel())

        fcell = per_cell(f)
        band = self.step_len + 2 * h.cell
        link_f = float(np.max(fcell[h._link_cells])) if len(getattr(h, "_link_cells", [])) else -np.inf
        levels = [v + DELTA_MARGIN * band for v in _levels(ft, f, self._clear, (int(rj), int(ri)), band)]
        levels = [v for v in levels if v > link_f]
        if not levels:
            return
        K = math.ceil(self.step_len / h.cell) + 1
        fmin_cell = per_cell(ndimage.minimum_filter(f, size=2 * K + 1, mode="constant", cval=np.inf))
        T = np.zeros((len(levels), J, 2 * B))
        ck = self.checker
        n = 2 * B
        for c, r in enumerate(levels):
            self.T = T[:c].ravel().copy()
            self.levels = levels[:c]
            self._set_cidx(fcell)
            pack = h.kernel_pack()
            pcells = np.flatnonzero((fcell > r) & (fmin_cell <= r)).astype(np.int64)
            out = np.full((J, n), np.inf)
            _cut_sources(r, pcells, nx, ny, B, lat.angle_step, fcell, self.start, self.dix, self.diy, self.nb,
                         ck.D, float(ck.origin[0]), float(ck.origin[1]), ck.res, ck.r_in, self.a_len, pack, out)
            for j in range(J):
                dist = out[j].copy()
                _dijkstra_dense(n, ab.dst, ab.src, ab.reduced[j], dist)
                T[c, j] = dist
        self.levels = levels
        T[~np.isfinite(T)] = -np.inf  # a class without a way out of F: no bound from the cut
        self.T = np.ascontiguousarray(T.ravel())
        self._set_cidx(fcell)

    def _set_cidx(self, fcell: NDArray[np.float64]) -> None:
        c = np.zeros(len(fcell), np.int64) - 1
        for i, r in enumerate(self.levels):
            c[fcell > r] = i
        self.cidx = c.astype(np.int8)

    def at(self, ix: NDArray[np.int64], iy: NDArray[np.int64], mx: NDArray[np.float64], my: NDArray[np.float64],
           k: NDArray[np.int64], ab: Any) -> NDArray[np.float64]:
        """``h_cut`` at states (``-inf`` below the lowest cut)."""
        c = self.cidx[np.asarray(iy) * self.lattice.nx + np.asarray(ix)].astype(np.int64)
        out = np.full(np.shape(mx), -np.inf)
        if not self.levels:
            return out
        J, n = len(ab.ux), 2 * self.lattice.bins
        T = self.T.reshape(len(self.levels), J, n)
        px, py = mx - ab.ref[0], my - ab.ref[1]
        on = c >= 0
        cc, kk = np.where(on, c, 0), np.asarray(k) + np.zeros_like(c)
        for j in range(J):
            v = ab.alpha_u[j] * (ab.ux[j] * px + ab.uy[j] * py) + T[cc, j, kk]
            out = np.where(on, np.maximum(out, v), out)
        return out

    def kernel_pack(self) -> tuple[Any, ...]:
        """``(cidx, T, nx, on)`` for the compiled heuristic."""
        on = bool(self.levels)
        T = self.T if on and len(self.T) else np.zeros(1)
        return (np.ascontiguousarray(self.cidx), np.ascontiguousarray(T, dtype=float), int(self.lattice.nx), on)
