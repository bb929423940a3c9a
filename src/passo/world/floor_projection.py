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

**Standing surfaces** (:class:`SurfaceBand`, for 3-D footstep planning on stairs and
platforms): instead of one global band, each cell gets its own. The octree is swept in
horizontal layers one voxel thick; a cell's standing height ``h`` is the highest *exposed* top
(an occupied voxel holding the cell centre with no occupied voxel above it) between
``z0 - stand_depth`` and ``z0 + max_height``, or the ground plane; the cell is ``OCCUPIED`` when
an occupied leaf overlaps its column in ``(h + clearance, h + body_height)``, so a stair tread is
free at its top while a wall, a riser seen from the floor below it or a shelf over a floor
stays occupied. Occupied space less than ``clearance`` above ``h`` is uneven ground, left to
the footstep planner's flatness test. Cells beside a height jump larger than ``max_step`` are
occupied too (a partition's top is no floor; a ledge is an obstacle on both sides). The sweep loops over layers (not cells): two rasters per
layer, ``O(layers · (leaves + cells))``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from passo.errors import InvalidArgument
from passo.world.floor_map import FREE, OCCUPIED, UNKNOWN, FloorMap

STAND_DEPTH = 0.3  # [m] how far below the band a surface still counts as a floor
_TOL = 1e-6  # [m]
_CELL_TOL = 1e-3  # [cells] leaf faces this close to a cell face are on it (octomap's float32)


@dataclass(frozen=True)
class SurfaceBand:
    """The robot's band relative to each cell's own standing surface ``h`` (module docstring).

    Attributes:
        clearance: Occupied space up to ``h + clearance`` is uneven ground, not an obstacle [m].
        body_height: A cell is occupied when something lies in ``(h + clearance, h + body_height)``
            [m]: the robot's height (with a margin).
        max_height: Highest standing surface above the floor ``z0`` [m]; higher tops (walls,
            shelves, ceilings) are never floors.
        max_step: Cells whose height differs from a side neighbour's by more than this [m] are
            occupied (both sides of a wall's or a ledge's edge: a thin partition lower than
            ``max_height`` is no floor, and a cliff is an obstacle in the distance field);
            ``None``: no edge rule. Set it to the robot's step-up limit (or more).
    """

    clearance: float = 0.02
    body_height: float = 0.4
    max_height: float = 1.5
    max_step: float | None = 0.3

    def __post_init__(self) -> None:
        for name in ("clearance", "body_height", "max_height", "max_step"):
            v = getattr(self, name)
            if name == "max_step" and v is None:
                continue
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v >= 0):
                raise InvalidArgument(f"surface band {name} must be a finite number ≥ 0 [m], got {v!r}")
        if not self.body_height > self.clearance:
            raise InvalidArgument(f"surface band body_height ({self.body_height} m) must exceed its "
                                  f"clearance ({self.clearance} m)")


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


def _grid(xy_bounds: NDArray[np.float64], r: float) -> tuple[NDArray[np.float64], int, int]:
    """Origin (cell ``[0, 0]``'s corner, on a multiple of ``r``), rows and columns covering the area."""
    origin = np.floor(np.asarray(xy_bounds[0], dtype=float) / r + _CELL_TOL) * r
    w = max(1, int(np.ceil((xy_bounds[1][0] - origin[0]) / r - _CELL_TOL)))
    h = max(1, int(np.ceil((xy_bounds[1][1] - origin[1]) / r - _CELL_TOL)))
    return origin, h, w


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
                  stand_depth: float = STAND_DEPTH, surfaces: SurfaceBand | None = None) -> FloorMap:
    """A floor map from octree leaves (see the module docstring).

    Args:
        centres, sizes, occupied: The leaves (``OccupancyOctree.leaves()``).
        resolution: Floor cell size [m].
        xy_bounds: ``(2, 2)`` area to cover [m] (``[[x_min, y_min], [x_max, y_max]]``).
        z_band: ``(z0, z1)`` heights the robot's body occupies [m].
        ground_z: Height of a ground plane assumed under every cell, or ``None``.
        unknown: Policy for unknown cells (``"occupied"`` or ``"free"``).
        stand_depth: Lowest standing surface below ``z0`` [m].
        surfaces: Per-cell bands above each standing surface instead of the global ``z_band``
            (then only ``z0`` is used, as the floor the surfaces' heights count from).
    """
    z0, z1 = float(z_band[0]), float(z_band[1])
    r = float(resolution)
    origin, h, w = _grid(xy_bounds, r)
    if surfaces is not None:
        return _project_surfaces(centres, sizes, occupied, r=r, origin=origin, shape=(h, w), z0=z0,
                                 ground_z=ground_z, unknown=unknown, stand_depth=stand_depth,
                                 band=surfaces)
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


def _project_surfaces(centres: NDArray[np.float64], sizes: NDArray[np.float64], occupied: NDArray[np.bool_], *,
                      r: float, origin: NDArray[np.float64], shape: tuple[int, int], z0: float,
                      ground_z: float | None, unknown: str, stand_depth: float,
                      band: SurfaceBand) -> FloorMap:
    """The floor map with a band above each cell's own standing surface (module docstring)."""
    v = float(sizes.min()) if len(sizes) else r  # voxel size: the layer thickness
    half = sizes / 2
    kb = np.round((centres[:, 2] - half) / v).astype(np.int64)  # leaf layers [kb, kt)
    kt = np.round((centres[:, 2] + half) / v).astype(np.int64)
    k_lo = math.floor((z0 - stand_depth) / v + 1e-6)
    k_stand = math.floor((z0 + band.max_height) / v + 1e-6)  # highest standing top: layer k_stand - 1
    k_hi = math.ceil((z0 + band.max_height + band.body_height) / v - 1e-6)
    near = (kt > k_lo) & (kb < k_hi)
    c, hs, occ, kb, kt = centres[near], half[near], occupied[near], kb[near], kt[near]
    x0, x1 = c[:, 0] - hs, c[:, 0] + hs
    y0, y1 = c[:, 1] - hs, c[:, 1] + hs
    h, w = shape
    cx0, cx1 = _cells(x0, x1, origin[0], r, w, centre=True)
    cy0, cy1 = _cells(y0, y1, origin[1], r, h, centre=True)
    ox0, ox1 = _cells(x0, x1, origin[0], r, w, centre=False)
    oy0, oy1 = _cells(y0, y1, origin[1], r, h, centre=False)

    def layer(k: int, which: NDArray[np.bool_], centre: bool) -> NDArray[np.bool_]:
        g = which & (kb <= k) & (kt > k)
        if centre:
            return _raster(shape, cx0[g], cx1[g], cy0[g], cy1[g]) > 0.5
        return _raster(shape, ox0[g], ox1[g], oy0[g], oy1[g]) > 0.5

    # Pass 1, upwards: the highest exposed top (occupied under the centre, free or unknown above).
    height = np.full(shape, np.nan if ground_z is None else float(ground_z))
    below = layer(k_lo, occ, True)
    for k in range(k_lo, k_stand):
        above = layer(k + 1, occ, True)
        top = (k + 1) * v
        if ground_z is None or top >= ground_z - _TOL:
            height[below & ~above] = top
        below = above
    # Pass 2: anything occupied in each cell's band blocks it; free leaves tell what is known.
    base = np.where(np.isnan(height), z0, height)
    lo_band, hi_band = base + band.clearance, base + band.body_height
    blocked = np.zeros(shape, dtype=bool)
    free_leaf = ~occupied
    has_free = bool(free_leaf.any())
    unseen = np.zeros(shape, dtype=bool)
    known_top = float((centres[:, 2] + sizes / 2).max()) if len(sizes) else z0
    for k in range(k_lo, k_hi):
        in_band = (k * v < hi_band - _TOL) & ((k + 1) * v > lo_band + _TOL)
        if not in_band.any():
            continue
        blocked |= in_band & layer(k, occ, False)
        if has_free and k * v < known_top - _TOL:
            unseen |= in_band & ~layer(k, ~occ, True)
    if band.max_step is not None:  # height jumps: both sides of an edge (nan: no neighbour)
        hp = np.pad(height, 1, constant_values=np.nan)
        for nb in (hp[:-2, 1:-1], hp[2:, 1:-1], hp[1:-1, :-2], hp[1:-1, 2:]):
            blocked |= np.abs(height - nb) > band.max_step + _TOL
    grid = np.full(shape, UNKNOWN, dtype=np.int8)
    grid[~np.isnan(height) & ~unseen] = FREE
    grid[blocked] = OCCUPIED
    return FloorMap(grid, r, origin=origin, height=height, unknown=unknown)
