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

Beyond the anchor, every kind also bounds the **turn** still to make: the footholds' headings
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

HEURISTICS = ("euclidean", "euclidean_step", "path_cost")


def _pair_slices(d: int, n: int) -> tuple[slice, slice]:
    """Slices pairing index ``i`` with ``i + d`` inside ``[0, n)``."""
    return (slice(0, n - d), slice(d, n)) if d >= 0 else (slice(-d, n), slice(0, n + d))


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
    """

    def __init__(self, kind: str, targets: Any, *, step_cost: float, max_step: float,
                 floor_map: Any = None, inradius: float = 0.0, cell: float | None = None,
                 root: Any = None, target_yaw: float | None = None, max_turn: float = 0.0,
                 min_step_cost: float = 0.0) -> None:
        if kind not in HEURISTICS:
            raise UnknownName("heuristic", kind, HEURISTICS)
        self.kind = kind
        self.targets = np.asarray(targets, dtype=float).reshape(-1, 2)
        self.factor = 1.0 if kind == "euclidean" else 1.0 + step_cost / max(max_step, 1e-9)
        self.grid: NDArray[np.float64] | None = None
        self.target_yaw = target_yaw
        self.max_turn = float(max_turn)
        self.min_step_cost = float(min_step_cost)
        if kind == "path_cost":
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
        self._m = self.targets.mean(axis=0)
        self._turn = None if bin_yaws is None or self.target_yaw is None or self.max_turn <= 0 \
            else self.turn_bound(bin_yaws)
        self._rho = float(np.hypot(*(self.targets - self._m).T).max())
        if self.grid is not None:
            # Bilinear interpolation between cell centres (separable weights per lattice row and
            # column): a piecewise-constant h would leave plateaus of equal f that weighted A*
            # floods breadth first. Unreached cells take their neighbours' largest value.
            H, W = self.grid.shape
            g = np.where(np.isfinite(self.grid), self.grid, -1e9)
            g = np.where(g > -1e9, g, ndimage.grey_dilation(g, size=3)) - 0.5 * self.cell * math.sqrt(2)
            self._gflat = g.ravel()
            fx = (self._lx - self.origin[0]) / self.cell - 0.5
            fy = (self._ly - self.origin[1]) / self.cell - 0.5
            i0 = np.clip(np.floor(fx), 0, W - 1).astype(np.int64)
            j0 = np.clip(np.floor(fy), 0, H - 1).astype(np.int64)
            self._i0, self._i1 = i0, np.minimum(i0 + 1, W - 1)
            self._j0, self._j1 = j0 * W, np.minimum(j0 + 1, H - 1) * W
            self._wx = np.clip(fx - i0, 0.0, 1.0)
            self._wy = np.clip(fy - j0, 0.0, 1.0)

    def at_cells(self, ix: NDArray[np.int64], iy: NDArray[np.int64],
                 b: NDArray[np.int64] | None = None) -> NDArray[np.float64]:
        """``h`` at lattice cells and heading bins (after :meth:`bind`)."""
        e = np.hypot(self._lx[ix] - self._m[0], self._ly[iy] - self._m[1]) - self._rho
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
