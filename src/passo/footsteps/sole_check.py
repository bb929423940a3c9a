"""Is a sole free? Circle tests on the floor map's distance field, split recursively.

Sprunk et al.'s test (as in Hornung's ``footstep_planner``): a rectangle whose circumscribed
circle lies in free space is free; one whose inscribed circle contains an obstacle is in
collision; otherwise split it in two along its long side and test the halves. With the distance
field ``D(c)`` (from a cell centre ``c`` to the nearest blocked cell centre) and a query point
``p`` in cell ``c`` of half size ``h``, the distance from ``p`` to the nearest blocked *square* is
bounded by

    D(c) - |p - c| - h√2  ≤  dist(p, blocked)  ≤  D(c) + |p - c|,

so a (sub-)rectangle of circumradius ``R`` and inradius ``r`` centred at ``p`` is

* **free** when ``D(c) - |p - c| - h√2 ≥ R`` — rigorous: no blocked square touches it;
* **occupied** when ``D(c) + |p - c| < r`` — rigorous: a blocked cell centre lies in it;
* split otherwise; a piece smaller than a quarter cell still undecided counts as occupied.

The recursive mode is therefore exact up to a conservative margin near obstacles. The
``"circumcircle"`` mode (free iff the circumcircle test passes) is conservative; the
``"incircle"`` mode (free iff the incircle is free) is the anchor's permissive quick mode and may
let sole corners touch obstacles. Cells outside the map block (their distance is clamped to the
map border). Written by hand because the recursion is the point and it is batched over all
candidate soles at once with numpy; no library offers it.

3D mode (beyond the anchor): the sole also has to rest flat on the height map — the heights
sampled on a grid over the sole (spacing ≤ one cell for soles up to 24 × 14 cells, so an
axis-aligned sole sees every cell it covers) must all exist and span at most
``flat_tolerance`` — and the standing height of a foot is the highest sample.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import NDArray

from passo.errors import InvalidArgument, UnknownName
from passo.footsteps.foot_spec import FootSpec

COLLISION_MODES = ("recursive", "circumcircle", "incircle")


class SoleChecker:
    """Batched sole tests against a :class:`~passo.world.floor_map.FloorMap`.

    Args:
        floor_map: The map (``distance``, ``height``, ``origin``, ``resolution``).
        spec: Sole size.
        mode: ``"recursive"`` (default), ``"circumcircle"`` or ``"incircle"``.
        flat_tolerance: 3D mode: largest height spread under a sole [m].
    """

    def __init__(self, floor_map: Any, spec: FootSpec, *, mode: str = "recursive",
                 flat_tolerance: float = 0.01, clearance: float = 0.0) -> None:
        if mode not in COLLISION_MODES:
            raise UnknownName("collision check mode", mode, COLLISION_MODES)
        if not (math.isfinite(clearance) and clearance >= 0):
            raise InvalidArgument(f"sole clearance must be a finite distance ≥ 0 [m], got {clearance!r}")
        self.clearance = float(clearance)
        self.mode = mode
        self.spec = spec
        self.flat_tolerance = float(flat_tolerance)
        self.res = float(floor_map.resolution)
        self.origin = np.asarray(floor_map.origin, dtype=float)
        self.height = np.asarray(floor_map.height, dtype=float)
        self.set_distance(np.asarray(floor_map.distance, dtype=float))
        self.half_cell_diag = 0.5 * self.res * math.sqrt(2.0)
        a, b = spec.half_size
        self.half = (a, b)
        self.r_circ = math.hypot(a, b)
        self.r_in = min(a, b)
        n_l = min(25, max(2, math.ceil(2 * a / self.res) + 1))
        n_w = min(15, max(2, math.ceil(2 * b / self.res) + 1))
        u, v = np.meshgrid(np.linspace(-a, a, n_l), np.linspace(-b, b, n_w))
        self._samples = np.stack([u.ravel(), v.ravel()], -1)
        self._build_tree()

    def set_distance(self, distance: NDArray[np.float64]) -> None:
        """Use a new distance field (after the map changed); clamped by the map border.

        The field is stored padded by ``-inf`` cells (off the map everything blocks), so that
        lookups near the border need no clipping. With a clearance ``c`` the field is lowered by
        ``c``: every circle test ``D ≥ r`` becomes ``D ≥ r + c``, which checks the sole grown by
        ``c`` in every direction (its Minkowski sum with a disc of radius ``c``).
        """
        h, w = distance.shape
        iy = np.arange(h)[:, None]
        ix = np.arange(w)[None, :]
        border = self.res * np.minimum(np.minimum(ix + 1, w - ix), np.minimum(iy + 1, h - iy))
        self.D = np.minimum(distance, border) - self.clearance
        self.shape = (h, w)
        self.pad = P = math.ceil(0.5 * math.hypot(self.spec.sole_length, self.spec.sole_width) / self.res) + 2
        self._Dp = np.full((h + 2 * P, w + 2 * P), -np.inf)
        self._Dp[P:P + h, P:P + w] = self.D
        self.cache: dict[int, bool] = {}  # recursive results per lattice (cell, bin), see FootstepGraph

    # --- the circle tests --------------------------------------------------------------------

    def _lookup(self, x: NDArray[np.float64], y: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """``D(c)`` and ``|p - c|`` for points ``p``; outside the map ``D = -inf``."""
        fx = (x - self.origin[0]) / self.res
        fy = (y - self.origin[1]) / self.res
        ix = np.floor(fx)
        iy = np.floor(fy)
        off = self.res * np.hypot(fx - ix - 0.5, fy - iy - 0.5)
        P = self.pad
        jx = ix.astype(np.int64) + P
        jy = iy.astype(np.int64) + P
        hp, wp = self._Dp.shape
        bad = (jx < 0) | (jx >= wp) | (jy < 0) | (jy >= hp)
        if bad.any():
            jx[bad] = 0
            jy[bad] = 0
        return self._Dp[jy, jx], off

    def free(self, x: Any, y: Any, yaw: Any) -> NDArray[np.bool_]:
        """Whether soles centred at ``(x, y)`` with heading ``yaw`` touch no blocked cell."""
        x = np.atleast_1d(np.asarray(x, dtype=float))
        y = np.atleast_1d(np.asarray(y, dtype=float))
        yaw = np.broadcast_to(np.asarray(yaw, dtype=float), x.shape)
        d, off = self._lookup(x, y)
        lo = d - off - self.half_cell_diag
        if self.mode == "circumcircle":
            return lo >= self.r_circ
        if self.mode == "incircle":
            return lo >= self.r_in
        ok = lo >= self.r_circ
        und = ~ok & (d + off >= self.r_in)
        if und.any():
            idx = np.flatnonzero(und)
            ok[idx] = self._split(x[idx], y[idx], yaw[idx])
        return ok

    def _build_tree(self) -> None:
        """The binary tree of the recursive split, in the sole frame, breadth first.

        Node ``i`` has children ``2i+1`` and ``2i+2``: the two halves of its rectangle cut
        across its longer side. Depth stops once pieces are below half a cell.
        """
        a0, b0 = self.half
        centres = [np.zeros((1, 2))]
        sizes = [np.array([[a0, b0]])]
        while sizes[-1][0].max() >= 0.5 * self.res and len(sizes) < 9:
            c, hs = centres[-1], sizes[-1]
            long_x = hs[:, 0] >= hs[:, 1]
            step = np.where(long_x[:, None], [[1.0, 0.0]], [[0.0, 1.0]]) * (0.5 * hs.max(axis=1))[:, None]
            new_hs = np.where(long_x[:, None], hs * [0.5, 1.0], hs * [1.0, 0.5])
            centres.append(np.stack([c + step, c - step], 1).reshape(-1, 2))
            sizes.append(np.repeat(new_hs, 2, axis=0))
        self._tree_c = np.concatenate(centres)
        hs = np.concatenate(sizes)
        self._tree_rc = np.hypot(hs[:, 0], hs[:, 1])
        self._tree_ri = hs.min(axis=1)
        self._tree_levels = [(2**k - 1, 2 ** (k + 1) - 1) for k in range(len(sizes))]

    def _split(self, x: NDArray[np.float64], y: NDArray[np.float64], yaw: NDArray[np.float64]) -> NDArray[np.bool_]:
        """Recursive halving of undecided soles (Sprunk et al.), every tree node tested at once.

        A node is free if its circumcircle test passes, or if its incircle test finds no
        obstacle and both halves are free; a leaf that passes neither counts as occupied. The
        first four levels are tried alone first; only soles they leave open get the full tree.
        """
        out = np.zeros(len(x), dtype=bool)
        shallow = min(len(self._tree_levels), 4)
        free, maybe = self._tests(x, y, yaw, self._tree_levels[shallow - 1][1])
        certain = self._resolve_tree(free, maybe, self._tree_levels[:shallow])
        blocked = ~maybe.all(axis=1)
        out[certain] = True
        rest = ~certain & ~blocked
        if rest.any() and shallow < len(self._tree_levels):
            r = np.flatnonzero(rest)
            free, maybe = self._tests(x[r], y[r], yaw[r], len(self._tree_c))
            out[r] = self._resolve_tree(free, maybe, self._tree_levels)
        return out

    def _tests(self, x: NDArray[np.float64], y: NDArray[np.float64], yaw: NDArray[np.float64],
               n: int) -> tuple[NDArray[np.bool_], NDArray[np.bool_]]:
        """Circle tests of the first ``n`` tree nodes: (free for sure, not occupied for sure)."""
        c, s = np.cos(yaw)[:, None], np.sin(yaw)[:, None]
        u, v = self._tree_c[:n, 0][None, :], self._tree_c[:n, 1][None, :]
        d, off = self._lookup(x[:, None] + c * u - s * v, y[:, None] + s * u + c * v)
        return d - off - self.half_cell_diag >= self._tree_rc[:n], d + off >= self._tree_ri[:n]

    @staticmethod
    def _resolve_tree(free: NDArray[np.bool_], maybe: NDArray[np.bool_],
                      levels: list[tuple[int, int]]) -> NDArray[np.bool_]:
        first, last = levels[-1]
        val = free[:, first:last]
        for first, last in reversed(levels[:-1]):
            val = free[:, first:last] | (maybe[:, first:last] & val[:, 0::2] & val[:, 1::2])
        return val[:, 0]

    # --- 3D: heights under the sole ---------------------------------------------------------

    def sole_height(self, x: Any, y: Any, yaw: Any) -> tuple[NDArray[np.float64], NDArray[np.bool_]]:
        """Standing height [m] and flatness of soles: ``(z, flat)``; ``z`` is the highest sample."""
        x = np.atleast_1d(np.asarray(x, dtype=float))
        y = np.atleast_1d(np.asarray(y, dtype=float))
        yaw = np.broadcast_to(np.asarray(yaw, dtype=float), x.shape)
        c, s = np.cos(yaw)[:, None], np.sin(yaw)[:, None]
        u, v = self._samples[:, 0][None, :], self._samples[:, 1][None, :]
        px = x[:, None] + c * u - s * v
        py = y[:, None] + s * u + c * v
        ix = np.floor((px - self.origin[0]) / self.res).astype(np.int64)
        iy = np.floor((py - self.origin[1]) / self.res).astype(np.int64)
        h, w = self.shape
        inside = (ix >= 0) & (ix < w) & (iy >= 0) & (iy < h)
        z = np.where(inside, self.height[np.clip(iy, 0, h - 1), np.clip(ix, 0, w - 1)], np.nan)
        bad = np.isnan(z).any(axis=1)
        zz = np.where(np.isnan(z), 0.0, z)
        top = zz.max(axis=1)
        flat = ~bad & (top - zz.min(axis=1) <= self.flat_tolerance + 1e-12)
        return np.where(bad, np.nan, top), flat
