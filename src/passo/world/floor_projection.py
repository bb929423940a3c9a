"""Flattening the octree into a :class:`~passo.world.floor_map.FloorMap` (thesis ch. 6.1).

For a band of heights ``z_band = (z0, z1)`` above the floor (the robot's height), a floor
cell is

* ``OCCUPIED`` when an occupied leaf overlaps the cell's column inside the band
  (``top > z0`` and ``bottom < z1``) — conservative: any overlap of the footprints counts;
* ``FREE`` when it has something to stand on — an occupied leaf whose top is at or below ``z0``
  and at most ``stand_depth`` under it, or the assumed ground plane — and, if the tree knows
  free space at all (``--mark-free`` or sensor data), its band is known free;
* ``UNKNOWN`` otherwise.

The height map holds the top of the highest such standing leaf [m] (the ground height where only
the ground plane is under the cell, ``nan`` where nothing). Leaves are rasterized with 2-D
difference arrays (a ``+1/−1`` at each footprint's corners, then two cumulative sums), so the
cost is ``O(leaves + cells)`` whatever the leaf sizes and whatever the floor map resolution.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from passo.world.floor_map import FREE, OCCUPIED, UNKNOWN, FloorMap

STAND_DEPTH = 0.3  # [m] how far below the band a surface still counts as a floor
_TOL = 1e-6  # [m]
_CELL_TOL = 1e-3  # [cells] leaf faces this close to a cell face are on it (octomap's float32)


def _cells(lo: NDArray[np.float64], hi: NDArray[np.float64], origin: float, r: float, n: int,
           centre: bool) -> tuple[NDArray[np.int64], NDArray[np.int64]]:
    """Half-open cell index ranges ``[i0, i1)`` of intervals ``[lo, hi)``.

    ``centre=False``: every cell the interval overlaps; ``True``: cells whose centre it holds.
    """
    a = (lo - origin) / r
    b = (hi - origin) / r
    if centre:
        i0, i1 = np.ceil(a - 0.5 - _CELL_TOL), np.ceil(b - 0.5 - _CELL_TOL)
    else:
        i0, i1 = np.floor(a + _CELL_TOL), np.ceil(b - _CELL_TOL)
    return np.clip(i0, 0, n).astype(np.int64), np.clip(i1, 0, n).astype(np.int64)


def _raster(shape: tuple[int, int], ix0: NDArray[np.int64], ix1: NDArray[np.int64],
            iy0: NDArray[np.int64], iy1: NDArray[np.int64],
            weight: NDArray[np.float64] | None = None) -> NDArray[np.float64]:
    """Sum of ``weight`` over rectangles ``[iy0, iy1) × [ix0, ix1)`` per cell."""
    h, w = shape
    keep = (ix1 > ix0) & (iy1 > iy0)
    wt = np.ones(int(keep.sum())) if weight is None else weight[keep]
    ix0, ix1, iy0, iy1 = ix0[keep], ix1[keep], iy0[keep], iy1[keep]
    if ix0.size == 0:
        return np.zeros(shape)
    nx, ny = int((ix1 - ix0).max()), int((iy1 - iy0).max())
    if weight is None and nx * ny * ix0.size < 2 * h * w:
        # Small rectangles (voxels on a finer grid): set their cells directly.
        hit = np.zeros(shape, dtype=bool)
        for dy in range(ny):
            for dx in range(nx):
                ok = (ix0 + dx < ix1) & (iy0 + dy < iy1)
                hit[iy0[ok] + dy, ix0[ok] + dx] = True
        return hit.astype(float)
    d = np.zeros((h + 1) * (w + 1))
    stride = w + 1
    for yy, xx, sign in ((iy0, ix0, 1.0), (iy0, ix1, -1.0), (iy1, ix0, -1.0), (iy1, ix1, 1.0)):
        d += np.bincount(yy * stride + xx, weights=sign * wt, minlength=d.size)
    grid = d.reshape(h + 1, w + 1)
    np.cumsum(grid, axis=0, out=grid)
    np.cumsum(grid, axis=1, out=grid)
    return grid[:h, :w]


def project_floor(centres: NDArray[np.float64], sizes: NDArray[np.float64], occupied: NDArray[np.bool_],
                  *, resolution: float, xy_bounds: NDArray[np.float64], z_band: tuple[float, float],
                  ground_z: float | None, unknown: str = "occupied",
                  stand_depth: float = STAND_DEPTH) -> FloorMap:
    """A floor map from octree leaves (see the module docstring).

    Args:
        centres, sizes, occupied: The leaves (``OccupancyOctree.leaves()``).
        resolution: Floor cell size [m].
        xy_bounds: ``(2, 2)`` area to cover [m] (``[[x_min, y_min], [x_max, y_max]]``).
        z_band: ``(z0, z1)`` heights the robot's body occupies [m].
        ground_z: Height of a ground plane assumed under every cell, or ``None``.
        unknown: Policy for unknown cells (``"occupied"`` or ``"free"``).
        stand_depth: Lowest standing surface below ``z0`` [m].
    """
    z0, z1 = float(z_band[0]), float(z_band[1])
    r = float(resolution)
    origin = np.floor(np.asarray(xy_bounds[0], dtype=float) / r + _CELL_TOL) * r
    w = max(1, int(np.ceil((xy_bounds[1][0] - origin[0]) / r - _CELL_TOL)))
    h = max(1, int(np.ceil((xy_bounds[1][1] - origin[1]) / r - _CELL_TOL)))
    half = sizes / 2
    bottom, top = centres[:, 2] - half, centres[:, 2] + half
    near = (top > z0 - stand_depth - _TOL) & (bottom < z1)
    c, hs, occ, bot, tp = centres[near], half[near], occupied[near], bottom[near], top[near]
    x0, x1 = c[:, 0] - hs, c[:, 0] + hs
    y0, y1 = c[:, 1] - hs, c[:, 1] + hs

    in_band = occ & (tp > z0 + _TOL) & (bot < z1 - _TOL)
    ix0, ix1 = _cells(x0[in_band], x1[in_band], origin[0], r, w, centre=False)
    iy0, iy1 = _cells(y0[in_band], y1[in_band], origin[1], r, h, centre=False)
    blocked = _raster((h, w), ix0, ix1, iy0, iy1) > 0.5

    height = np.full((h, w), np.nan)
    stand = occ & (tp <= z0 + _TOL) & (tp >= z0 - stand_depth - _TOL)
    if stand.any():
        tops = np.round(tp[stand] / _TOL) * _TOL
        idx = np.flatnonzero(stand)
        for t in np.unique(tops)[::-1]:  # highest surface first
            g = idx[tops == t]
            ix0, ix1 = _cells(x0[g], x1[g], origin[0], r, w, centre=True)
            iy0, iy1 = _cells(y0[g], y1[g], origin[1], r, h, centre=True)
            cover = _raster((h, w), ix0, ix1, iy0, iy1) > 0.5
            height[cover & np.isnan(height)] = t
    if ground_z is not None:
        height[np.isnan(height)] = ground_z

    standable = ~np.isnan(height)
    free_leaf = ~occupied
    if free_leaf.any():
        # The tree knows free space: the band must be known free (up to the known top).
        known_top = min(z1, float((centres[:, 2] + half).max()))
        f = ~occ & (tp > z0 + _TOL) & (bot < known_top - _TOL)
        overlap = np.minimum(tp[f], known_top) - np.maximum(bot[f], z0)
        ix0, ix1 = _cells(x0[f], x1[f], origin[0], r, w, centre=True)
        iy0, iy1 = _cells(y0[f], y1[f], origin[1], r, h, centre=True)
        need = known_top - z0
        known = (_raster((h, w), ix0, ix1, iy0, iy1, overlap) >= need - 1e-3) & (need > _TOL)
    else:
        known = np.ones((h, w), dtype=bool)
    grid = np.full((h, w), UNKNOWN, dtype=np.int8)
    grid[standable & known] = FREE
    grid[blocked] = OCCUPIED
    return FloorMap(grid, r, origin=origin, height=height, unknown=unknown)
