"""Heuristics: estimates of the cost from a foothold to the search target.

The three of Hornung's ``footstep_planner``, each vectorized over positions:

* ``"euclidean"`` — ``h = min_k |p - t_k|`` over the target soles ``t_k``. Admissible and
  consistent: every edge costs at least the distance between its sole centres.
* ``"euclidean_step"`` — ``h = d · (1 + step_cost / L)`` with ``L`` the longest step: at least
  ``d / L`` steps remain, each costing ``step_cost`` on top of its length. Still consistent,
  because an edge of length ``ℓ ≤ L`` costs ``ℓ + step_cost ≥ ℓ · (1 + step_cost / L)``.
* ``"path_cost"`` — the 2D shortest path length from a Dijkstra on the grid inflated by the
  sole's inscribed radius (a cell is passable when some point of it keeps the incircle free),
  times ``(1 + step_cost / L)``, never below the Euclidean value. It sees walls and so
  guides the search around them; like the anchor's it is not strictly admissible (footsteps may
  step over obstacles too thin to stop a foot), so ARA*'s ε bound is then indicative only.
  The Dijkstra runs in :func:`scipy.sparse.csgraph.dijkstra` on a grid of ``cell`` metres
  (the floor map's resolution or a multiple of it); cells it cannot reach fall back to the
  Euclidean estimate, so infeasibility is still decided by the footstep search itself.

Beyond the anchor, two **stance-centre** kinds measure from ``m``, the point ``w`` beside the
sole centre towards the other foot (see :func:`stance_factor`): footholds alternate sides, so
the sideways part of every step — paid in full by ``|Δp|`` — barely moves ``m``, and
``α = min c / |Δm|`` over the discretized step table is about ``1.7×`` the sole-centre factor
``1 + step_cost / L`` (2.23 against 1.31 for passo-mini, 2.13 against 1.31 for NAO):

* ``"stance"`` — ``h = max(0, α·|m - m*| - κ)``, ``m*`` the target feet's stance centres and
  ``κ`` the smallest offset keeping ``h ≤ c`` on the exact first / last steps into the target
  (:meth:`Heuristic.calibrate`). Admissible and consistent by construction: every other edge
  is a table step, where ``c ≥ α·|Δm|``.
* ``"stance_path"`` — the same with the 2D path length of ``"path_cost"`` (Dijkstra on the
  inflated grid, from ``m*``) in place of ``|m - m*|``. It sees walls; as ``"path_cost"`` it
  is admissible only as far as the grid path is a lower bound (the tests check it against an
  exhaustive search at every state of a small map), and the grid interpolation is not exactly
  1-Lipschitz (edges measured up to 2.4 % off consistency), which is why ARA*'s last search
  at ε = 1 re-opens states.
* ``"stance_heading"`` — ``"stance_path"`` raised to ``max_j (α_j·d(m) + β_j·|θ - θ*| - κ_j)``
  over a few points of the table's cost trade-off between advancing the stance centre and
  turning towards the target heading ``θ*`` (:mod:`passo.footsteps.heading_bound`): a foot
  facing the wrong way pays for its turning steps on top of the distance.

Every kind also bounds the **turn** still to make: the footholds' headings
change by at most ``T`` (the largest turn of a step) per step, and every step costs at least
``c_min = max_inward + step_cost`` (a step moves the foot sideways by ``max_inward`` at
least), so ``h_turn = ⌈|θ - θ_target| / T⌉ · c_min``. It is consistent (one step lowers the
ceiling by at most one), so ``h = max(h_distance, h_turn)`` keeps ARA*'s bound while steering
the search away from the wrong headings near the target, where the distance says nothing.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import NDArray
from scipy import ndimage
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import dijkstra

from passo.errors import UnknownName

HEURISTICS = ("euclidean", "euclidean_step", "path_cost", "stance", "stance_path", "stance_heading",
              "heading_lattice")
STANCE_HEURISTICS = ("stance", "stance_path", "stance_heading", "heading_lattice")  # the stance-centre bound (see stance_factor)


def _pair_slices(d: int, n: int) -> tuple[slice, slice]:
    """Slices pairing index ``i`` with ``i + d`` inside ``[0, n)``."""
    return (slice(0, n - d), slice(d, n)) if d >= 0 else (slice(-d, n), slice(0, n + d))


def stance_offsets(yaw: NDArray[np.float64], side: NDArray[np.int64], w: float) -> tuple[NDArray[np.float64], ...]:
    """Offset from a sole centre to its stance centre ``m``: ``w`` towards the other foot
    (to the right of a left foot, side 0; to the left of a right foot)."""
    sgn = np.where(np.asarray(side) == 0, 1.0, -1.0)
    return sgn * w * np.sin(yaw), -sgn * w * np.cos(yaw)


def stance_factor(table: Any, separation: float) -> tuple[float, float]:
    """``(α, w)``: the largest ``α`` with ``c ≥ α·|Δm|`` on every step of the table.

    ``m`` is the point ``w`` beside a sole centre towards the other foot. Footholds alternate
    sides, so the sideways part of a step (at least ``max_inward``, paid in ``|Δp|``) moves
    ``m`` by only ``|dy - 2w|``: walking straight, ``m`` advances ``dx`` per step while the
    step costs ``√(dx² + dy²) + step_cost`` — about twice ``dx`` for a small humanoid, where
    the sole-centre bound ``1 + step_cost / L`` counts little more than the distance. ``α`` is
    the exact minimum over the discretized steps of every heading bin and side (turns move
    ``m`` too: they are in the table), for ``w`` the best of a few values in
    ``[0, separation]`` (``w = 0`` is the sole centre itself).
    """
    best = (0.0, 0.0)
    for w in np.linspace(0.0, separation, 9)[1:]:
        dm, _, cost = stance_moves(table, float(w))
        mv = dm > 1e-12
        alpha = float(np.min(cost[mv] / dm[mv])) if mv.any() else np.inf
        if np.isfinite(alpha) and alpha * (1 - 1e-9) > best[0]:
            best = (alpha * (1 - 1e-9), float(w))
    return best


def stance_moves(table: Any, w: float) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """``(|Δm|, |Δθ|, c)`` of every step of the table (all heading bins and sides): the move of
    the stance centre (offset ``w``), the wrapped heading change [rad] and the cost."""
    cs, step, B = table.lattice.cell_size, table.lattice.angle_step, table.lattice.bins
    dms, dts, cost = [np.zeros(0)], [np.zeros(0)], [np.zeros(0)]
    for k, (dix, diy, nb, c, _) in enumerate(table.forward):
        if not len(c):
            continue
        b, swing = divmod(k, 2)
        ox0, oy0 = stance_offsets(np.array(b * step), np.array(1 - swing), w)
        ox1, oy1 = stance_offsets(nb * step, np.full(len(nb), swing), w)
        dms.append(np.hypot(dix * cs + ox1 - ox0, diy * cs + oy1 - oy0))
        dts.append(np.abs(((nb - b + B // 2) % B) - B // 2) * step)
        cost.append(c)
    return np.concatenate(dms), np.concatenate(dts), np.concatenate(cost)


class Heuristic:
    """Cost-to-target estimate ``h(x, y)`` towards a set of target sole centres.

    Args:
        kind: One of :data:`HEURISTICS`.
        targets: ``(K, 2)`` target sole centres [m].
        step_cost: Per-step cost of the edge model.
        max_step: Longest distance between consecutive sole centres [m].
        floor_map: Needed by ``"path_cost"``.
        inradius: Sole inscribed radius [m] (``"path_cost"``).
        cell: Grid cell of the 2D Dijkstra [m] (``"path_cost"``); rounded to a multiple of the
            map resolution. ``None``: the finest multiple with at most 250 000 cells.
        root: Where the search starts (``"path_cost"``): the Dijkstra stops at a cost bound
            that covers it with a margin (``limit`` of scipy's Dijkstra, doubled until the
            root is reached), so distant parts of a large map cost nothing.
        target_yaw, max_turn, min_step_cost: The turn bound ``h_turn`` (off when ``max_turn``
            is 0 or ``target_yaw`` is ``None``).
        stance: ``(α, w)`` of the stance-centre bound (see :func:`stance_factor`): distances
            are measured from the point ``w`` beside the foot towards the other foot and
            scaled by ``α`` instead of ``1 + step_cost / L``; ``None``: the sole centre.
    """

    def __init__(self, kind: str, targets: Any, *, step_cost: float, max_step: float,
                 floor_map: Any = None, inradius: float = 0.0, cell: float | None = None,
                 root: Any = None, target_yaw: float | None = None, max_turn: float = 0.0,
                 min_step_cost: float = 0.0, stance: tuple[float, float] | None = None,
                 heading: list[tuple[float, float]] | None = None) -> None:
        if kind not in HEURISTICS:
            raise UnknownName("heuristic", kind, HEURISTICS)
        self.kind = kind
        self.targets = np.asarray(targets, dtype=float).reshape(-1, 2)
        self.factor = 1.0 if kind == "euclidean" else 1.0 + step_cost / max(max_step, 1e-9)
        self.stance = stance
        self.offset = 0.0  # κ of the stance bound, set by :meth:`calibrate`
        # (α_j, β_j) of the heading terms (see passo.footsteps.heading_bound) and their κ_j
        self.heading = list(heading or []) if stance is not None and target_yaw is not None else []
        self.heading_offsets = np.zeros(len(self.heading))
        if stance is not None:
            self.factor = float(stance[0])
        self.grid: NDArray[np.float64] | None = None
        # "heading_lattice": the HeadingLattice bound (passo.footsteps.heading_lattice), set by the planner
        self.abstract: Any = None
        # cut bounds through the path field's bottlenecks (passo.footsteps.cut_bound), set by the planner
        self.cuts: Any = None
        # the slack still to be spent (passo.footsteps.slack_field), set by the planner; with
        # defer_slack, calibrate leaves its Dijkstra to the search (compiled_ara_star)
        self.slack: Any = None
        self.defer_slack = False
        self.target_yaw = target_yaw
        self.max_turn = float(max_turn)
        self.min_step_cost = float(min_step_cost)
        if kind in ("path_cost", "stance_path", "stance_heading", "heading_lattice"):
            self._dijkstra(floor_map, inradius, cell, root)

    def covers(self, xy: Any) -> bool:
        """Whether the 2D path cost is known at ``xy`` (always true without a grid)."""
        if self.grid is None:
            return True
        H, W = self.grid.shape
        ix, iy = np.floor((np.asarray(xy, float) - self.origin) / self.cell).astype(np.int64)
        return bool(0 <= ix < W and 0 <= iy < H and np.isfinite(self.grid[iy, ix]))

    def _dijkstra(self, fm: Any, inradius: float, cell: float | None, root: Any) -> None:
        res = float(fm.resolution)
        self.root = None if root is None else np.asarray(root, dtype=float)
        h, w = fm.shape
        if cell is None:
            k = 1
            while (h / k) * (w / k) > 250_000 or (k == 1 and h * w > 250_000):
                k += 1
        else:
            k = max(1, round(cell / res))
        H, W = -(-h // k), -(-w // k)
        d = np.zeros((H * k, W * k))
        d[:h, :w] = np.where(np.isfinite(fm.distance), fm.distance, 1e9)
        best = d.reshape(H, k, W, k).max(axis=(1, 3))
        passable = best >= inradius
        self.cell = k * res
        self.origin = np.asarray(fm.origin, dtype=float)
        idx = np.full((H, W), -1, dtype=np.int64)
        n = int(passable.sum())
        idx[passable] = np.arange(n)
        src_cells = np.floor((self.targets - self.origin) / self.cell).astype(np.int64)
        rows, cols, wts = [], [], []
        for dy, dx, wt in ((0, 1, 1.0), (1, 0, 1.0), (1, 1, math.sqrt(2)), (1, -1, math.sqrt(2))):
            (ya, yb), (xa, xb) = _pair_slices(dy, H), _pair_slices(dx, W)
            a, b = idx[ya, xa], idx[yb, xb]
            m = (a >= 0) & (b >= 0)
            rows.append(a[m])
            cols.append(b[m])
            wts.append(np.full(int(m.sum()), wt * self.cell))
        sources = []
        for ix, iy in src_cells:
            if 0 <= iy < H and 0 <= ix < W and idx[iy, ix] >= 0:
                sources.append(int(idx[iy, ix]))
        grid = np.full((H, W), np.inf)
        if sources and n:
            g = coo_matrix((np.concatenate(wts), (np.concatenate(rows), np.concatenate(cols))),
                           shape=(n, n)).tocsr()
            self._csgraph, self._csidx = g, idx  # for the root field of passo.footsteps.cut_bound
            limit = np.inf
            root_id = -1
            if root is not None:
                rx, ry = np.floor((np.asarray(root, float) - self.origin) / self.cell).astype(np.int64)
                if 0 <= ry < H and 0 <= rx < W and idx[ry, rx] >= 0:
                    root_id = int(idx[ry, rx])
                    limit = 1.5 * float(np.hypot(*(self.targets - root).T).min()) + 2.0
            while True:
                dist = dijkstra(g, directed=False, indices=sources, min_only=True, limit=limit)
                if root_id < 0 or np.isfinite(dist[root_id]) or not np.isfinite(dist).sum() < n:
                    break
                reached = np.isfinite(dist)
                if limit >= 4 * float(dist[reached].max(initial=0.0)) + 4 * self.cell * (H + W):
                    break  # the root lies in another connected component
                limit *= 2.0
            grid[passable] = dist
        self.grid = grid

    def turn_bound(self, yaw: Any) -> NDArray[np.float64]:
        """``h_turn`` of headings ``yaw`` [rad] (zeros when off)."""
        yaw = np.asarray(yaw, dtype=float)
        if self.target_yaw is None or self.max_turn <= 0:
            return np.zeros(yaw.shape)
        d = np.abs((yaw - self.target_yaw + math.pi) % (2 * math.pi) - math.pi)
        return np.ceil(d / self.max_turn - 1e-9) * self.min_step_cost

    def bind(self, x_centres: NDArray[Any], y_centres: NDArray[Any],
             bin_yaws: NDArray[Any] | None = None) -> None:
        """Precompute lookups for a lattice whose cell centres are ``x_centres`` × ``y_centres``.

        After this :meth:`at_cells` evaluates ``h`` from lattice indices with a handful of
        numpy operations: the Euclidean part uses the target centroid ``m`` and radius ``ρ``
        (``min_k |p - t_k| ≥ |p - m| - ρ``, a slightly weaker but cheaper bound).
        """
        self._lx, self._ly = np.asarray(x_centres, float), np.asarray(y_centres, float)
        self._nbins = 1 if bin_yaws is None else len(bin_yaws)
        self._m = self.targets.mean(axis=0)
        self._turn = None if bin_yaws is None or self.target_yaw is None or self.max_turn <= 0 \
            else self.turn_bound(bin_yaws)
        self._rho = float(np.hypot(*(self.targets - self._m).T).max())
        self._sx = self._sy = None
        if self.stance is not None and bin_yaws is not None:
            # offset (per bin · 2 + side) from the sole centre to its stance centre: w towards
            # the other foot, i.e. to the right of a left foot (side 0), to the left of a right one
            t = np.repeat(np.asarray(bin_yaws, float), 2)
            self._sx, self._sy = stance_offsets(t, np.tile([0, 1], len(t) // 2), float(self.stance[1]))
            if self.heading and self.target_yaw is not None:
                yaws = np.asarray(bin_yaws, float)
                self._dth = np.abs((yaws - self.target_yaw + math.pi) % (2 * math.pi) - math.pi)
            if self.grid is not None:
                # the grid padded by its edge values (clamping, 1-Lipschitz like the grid) far
                # enough that every stance centre indexes it without clipping
                pad = math.ceil(float(self.stance[1]) / self.cell) + 2
                H, W = self.grid.shape
                gp = np.pad(self._filled_grid(), pad, mode="edge")
                self._spW = W + 2 * pad
                self._spG = gp.ravel()
                self._spFX = (self._lx - self.origin[0]) / self.cell - 0.5 + pad
                self._spFY = (self._ly - self.origin[1]) / self.cell - 0.5 + pad
                self._spSX, self._spSY = self._sx / self.cell, self._sy / self.cell
        if self.grid is not None:
            # Bilinear interpolation between cell centres (separable weights per lattice row and
            # column): a piecewise-constant h would leave plateaus of equal f that weighted A*
            # floods breadth first. Unreached cells take their neighbours' largest value.
            H, W = self.grid.shape
            self._gflat = self._filled_grid().ravel()
            fx = (self._lx - self.origin[0]) / self.cell - 0.5
            fy = (self._ly - self.origin[1]) / self.cell - 0.5
            i0 = np.clip(np.floor(fx), 0, W - 1).astype(np.int64)
            j0 = np.clip(np.floor(fy), 0, H - 1).astype(np.int64)
            self._i0, self._i1 = i0, np.minimum(i0 + 1, W - 1)
            self._j0, self._j1 = j0 * W, np.minimum(j0 + 1, H - 1) * W
            self._wx = np.clip(fx - i0, 0.0, 1.0)
            self._wy = np.clip(fy - j0, 0.0, 1.0)

    def _filled_grid(self) -> NDArray[np.float64]:
        """The 2D grid as the lookups use it, made once per grid: unreached cells take their
        neighbours' largest value, and every value is lowered by half a cell diagonal (a point
        anywhere in a cell is at most that far from its centre)."""
        assert self.grid is not None
        if getattr(self, "_filled_of", None) is not self.grid:
            g = np.where(np.isfinite(self.grid), self.grid, -1e9)
            self._filled = np.where(g > -1e9, g, ndimage.grey_dilation(g, size=3)) - 0.5 * self.cell * math.sqrt(2)
            self._filled_of = self.grid
        return self._filled

    def at_cells(self, ix: NDArray[np.int64], iy: NDArray[np.int64],
                 b: NDArray[np.int64] | None = None, side: NDArray[np.int64] | int | None = None
                 ) -> NDArray[np.float64]:
        """``h`` at lattice cells, heading bins and sides (after :meth:`bind`)."""
        if self._sx is not None:
            if b is None or side is None:
                return np.zeros(np.shape(ix))  # the stance bound needs the heading and side
            return self._at_stance(ix, iy, b, side)
        dx, dy = self._lx[ix] - self._m[0], self._ly[iy] - self._m[1]
        e = np.sqrt(dx * dx + dy * dy) - self._rho  # as the search kernel computes it
        if self.grid is not None:
            G = self._gflat
            i0, i1, j0, j1 = self._i0[ix], self._i1[ix], self._j0[iy], self._j1[iy]
            wx, wy = self._wx[ix], self._wy[iy]
            top = G[j1 + i0] + wx * (G[j1 + i1] - G[j1 + i0])
            bot = G[j0 + i0] + wx * (G[j0 + i1] - G[j0 + i0])
            e = np.maximum(e, bot + wy * (top - bot))
        e = np.maximum(e, 0.0) * self.factor
        if self._turn is not None and b is not None:
            e = np.maximum(e, self._turn[b])
        return e

    def _stance_points(self, ix: NDArray[np.int64], iy: NDArray[np.int64], b: Any,
                       side: Any) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Stance centres ``m`` of lattice states."""
        k = 2 * np.asarray(b) + np.asarray(side)
        assert self._sx is not None and self._sy is not None  # set for the stance kinds
        return self._lx[ix] + self._sx[k], self._ly[iy] + self._sy[k]

    def _distance(self, x: NDArray[np.float64], y: NDArray[np.float64], ix: Any = None, iy: Any = None,
                  k: Any = None) -> NDArray[np.float64]:
        """The unscaled distance bound at points: Euclidean, or the 2D path where known."""
        dx, dy = x - self._m[0], y - self._m[1]
        e = np.sqrt(dx * dx + dy * dy) - self._rho  # as the search kernel computes it
        if self.grid is not None and k is not None:
            # the bilinear lookup below, on the padded grid: no clipping needed
            fx = self._spFX[ix] + self._spSX[k]
            fy = self._spFY[iy] + self._spSY[k]
            i0 = fx.astype(np.int64)
            j0 = fy.astype(np.int64)
            wx, wy = fx - i0, fy - j0
            G, W = self._spG, self._spW
            a = j0 * W + i0
            g00, g10, g01, g11 = G[a], G[a + 1], G[a + W], G[a + W + 1]
            bot = g00 + wx * (g10 - g00)
            e = np.maximum(e, bot + wy * (g01 + wx * (g11 - g01) - bot))
        elif self.grid is not None:
            H, W = self.grid.shape
            G = self._gflat
            fx = (x - self.origin[0]) / self.cell - 0.5
            fy = (y - self.origin[1]) / self.cell - 0.5
            i0 = np.clip(np.floor(fx), 0, W - 1).astype(np.int64)
            j0 = np.clip(np.floor(fy), 0, H - 1).astype(np.int64)
            i1, j1 = np.minimum(i0 + 1, W - 1), np.minimum(j0 + 1, H - 1) * W
            wx, wy = np.clip(fx - i0, 0.0, 1.0), np.clip(fy - j0, 0.0, 1.0)
            j0 = j0 * W
            top = G[j1 + i0] + wx * (G[j1 + i1] - G[j1 + i0])
            bot = G[j0 + i0] + wx * (G[j0 + i1] - G[j0 + i0])
            e = np.maximum(e, bot + wy * (top - bot))
        return np.maximum(e, 0.0)

    def _at_stance(self, ix: NDArray[np.int64], iy: NDArray[np.int64], b: NDArray[np.int64],
                   side: NDArray[np.int64] | int) -> NDArray[np.float64]:
        """The stance-centre bound ``max(0, α·d(m) - κ)``, with the turn bound."""
        k = 2 * np.asarray(b) + side
        assert self._sx is not None and self._sy is not None  # set for the stance kinds
        x, y = self._lx[ix] + self._sx[k], self._ly[iy] + self._sy[k]
        d = self._distance(x, y, ix, iy, k)
        e = np.maximum(d * self.factor - self.offset, 0.0)
        if self.slack is not None:
            e = np.maximum(e, d * self.factor - self.offset + self.slack.at(ix, iy, k))
        if self.heading:
            dth = self._dth[b]
            for (a, be), kap in zip(self.heading, self.heading_offsets):
                e = np.maximum(e, a * d + be * dth - kap)
        if self._turn is not None:
            e = np.maximum(e, self._turn[b])
        if self.abstract is not None:
            e = np.maximum(e, self.abstract.at(x, y, k))
            if self.cuts is not None:
                e = np.maximum(e, self.cuts.at(ix, iy, x, y, k, self.abstract))
        return e

    def kernel_pack(self) -> tuple[Any, ...]:
        """The arrays of :func:`passo.footsteps.search_kernel.heuristic` (after :meth:`bind` and
        :meth:`calibrate`): the same ``h`` as :meth:`at_cells`, one state at a time."""
        B = self._nbins
        f64 = np.float64
        sx = np.zeros(2 * B) if self._sx is None else np.ascontiguousarray(self._sx, f64)
        sy = np.zeros(2 * B) if self._sy is None else np.ascontiguousarray(self._sy, f64)
        has_grid = self.grid is not None
        if has_grid and self._sx is not None:
            G, W, FX, FY = self._spG, self._spW, self._spFX, self._spFY
            SXc, SYc = self._spSX, self._spSY
        elif has_grid:
            assert self.grid is not None
            pad = 2
            _H, Wg = self.grid.shape
            G, W = np.pad(self._filled_grid(), pad, mode="edge").ravel(), Wg + 2 * pad
            FX = (self._lx - self.origin[0]) / self.cell - 0.5 + pad
            FY = (self._ly - self.origin[1]) / self.cell - 0.5 + pad
            SXc, SYc = np.zeros(2 * B), np.zeros(2 * B)
        else:
            G, W, FX, FY = np.zeros(4), 2, np.zeros(len(self._lx)), np.zeros(len(self._ly))
            SXc, SYc = np.zeros(2 * B), np.zeros(2 * B)
        ha = np.array([a for a, _ in self.heading], f64)
        hb = np.array([be for _, be in self.heading], f64)
        hk = np.asarray(self.heading_offsets, f64)[:len(ha)].copy()
        dth = np.ascontiguousarray(getattr(self, "_dth", np.zeros(B)), f64) if len(ha) else np.zeros(B)
        turn = np.zeros(B) if self._turn is None else np.ascontiguousarray(self._turn, f64)
        ab = self.abstract
        abs_pack = (np.zeros(1), np.zeros(1), np.zeros(1), np.zeros(1), 0.0, 0.0, False) if ab is None \
            else ab.kernel_pack()
        cut_pack = (np.full(1, -1, np.int8), np.zeros(1), 1, False) if self.cuts is None or ab is None \
            else self.cuts.kernel_pack()
        slack_pack = (np.zeros(1), 1, 1, 1, False) if self.slack is None or self._sx is None \
            else self.slack.kernel_pack()
        return (np.ascontiguousarray(self._lx, f64), np.ascontiguousarray(self._ly, f64), sx, sy,
                float(self._m[0]), float(self._m[1]), float(self._rho), float(self.factor), float(self.offset),
                bool(has_grid), np.ascontiguousarray(G, f64), int(W), np.ascontiguousarray(FX, f64),
                np.ascontiguousarray(FY, f64), np.ascontiguousarray(SXc, f64), np.ascontiguousarray(SYc, f64),
                ha, hb, hk, dth, turn, bool(self._turn is not None), *abs_pack, *cut_pack, *slack_pack)

    def calibrate(self, ix: NDArray[np.int64], iy: NDArray[np.int64], b: NDArray[np.int64],
                  side: NDArray[np.int64], cost: NDArray[np.float64],
                  passable: NDArray[np.bool_] | None = None) -> None:
        """Set κ so that ``h ≤ c`` on every edge into the target (stance bound only).

        The states with an edge into the target (the exact first or last steps) are known, so
        ``κ = max(0, max_s α·d(m_s) - c(s))`` keeps ``h(s) ≤ c(s, target) + h(target)`` there;
        every other edge is a step of the table, where ``α·|Δm| ≤ c`` holds by construction of
        ``α``, and ``max(0, α·d - κ)`` changes along an edge by no more than ``α·d`` does. (The
        turn bound is consistent on its own, the maximum of consistent bounds is too.)
        """
        if self._sx is None or not len(ix):
            return
        mx, my = self._stance_points(np.asarray(ix), np.asarray(iy), b, side)
        d = self._distance(mx, my)
        cost = np.asarray(cost, float)
        if self.abstract is not None:
            self.abstract.calibrate(mx, my, 2 * np.asarray(b) + np.asarray(side), cost, self._m)
        self.offset = max(0.0, float(np.max(d * self.factor - cost)) + 1e-12)
        if self.heading:
            dth = self._dth[np.asarray(b)]
            self.heading_offsets = np.array([max(0.0, float(np.max(a * d + be * dth - cost)) + 1e-12)
                                             for a, be in self.heading])
        if self.slack is not None and passable is not None:
            self.slack.prepare(passable, np.asarray(ix), np.asarray(iy), np.asarray(b), np.asarray(side))
            if not self.defer_slack:  # else the compiled search computes it in a thread
                self.slack.compute()
        if self.cuts is not None and self.abstract is not None:
            self._link_cells = np.asarray(iy, np.int64) * len(self._lx) + np.asarray(ix, np.int64)
            self.cuts.build(self)

    def __call__(self, x: Any, y: Any) -> NDArray[np.float64]:
        """``h`` at positions ``(x, y)`` [m] (arrays of equal shape)."""
        x = np.asarray(x, dtype=float)
        y = np.asarray(y, dtype=float)
        t = self.targets
        e = np.hypot(x[..., None] - t[:, 0], y[..., None] - t[:, 1]).min(axis=-1)
        if self.grid is None:
            return e * self.factor
        H, W = self.grid.shape
        ix = np.clip(np.floor((x - self.origin[0]) / self.cell).astype(np.int64), 0, W - 1)
        iy = np.clip(np.floor((y - self.origin[1]) / self.cell).astype(np.int64), 0, H - 1)
        p = self.grid[iy, ix] - self.cell * math.sqrt(2)
        p = np.where(np.isfinite(p), p, e)
        return np.maximum(e, p) * self.factor

    def with_turn(self, x: Any, y: Any, yaw: Any) -> NDArray[np.float64]:
        """``h`` at poses: ``max(h(x, y), h_turn(yaw))``."""
        return np.maximum(self(x, y), self.turn_bound(yaw))
