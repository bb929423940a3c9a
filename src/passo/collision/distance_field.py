"""A conservative 3D distance field of the world's occupied voxels (scipy's exact EDT).

The occupied leaf voxels (edge ``r``) are rasterized on a finer grid of edge ``h = r / m``
aligned with OctoMap's grid, so the occupied fine cells are exactly the occupied space ``O``.
``scipy.ndimage.distance_transform_edt`` gives, for each fine cell centre ``q``, the distance
``D(q)`` to the nearest occupied cell centre (Maurer et al. 2003). Every point of an occupied
cell lies within ``(√3/2)h`` of its centre, and distance is 1-Lipschitz, so for a point ``x`` in
the cell of centre ``q``

    dist(x, O) ≥ D(q) − (√3/2)·h − |x − q|,

which is what :meth:`VoxelDistanceField.lower_bound` returns (at most ``√3·h`` below the truth):
a sphere of radius ``ρ`` centred at ``x`` is free when ``lower_bound(x) > ρ``. Occupied voxels
farther than ``pad`` outside the region are left out, so ``D`` is clipped at ``pad`` (still a
lower bound).
"""

from __future__ import annotations

import numpy as np
from scipy.ndimage import distance_transform_edt

from passo.collision.world_geometry import WorldGeometry
from passo.errors import InvalidArgument, ResourceLimit

#: Largest number of grid cells a field may hold (≈ 200 MB as float32).
MAX_CELLS = 50_000_000


class VoxelDistanceField:
    """Lower bounds on the distance to the world's occupied space.

    Args:
        world: the occupied voxels.
        region: ``(lo, hi)`` corners [m] where queries will fall; ``None`` = the voxels'
            bounds (then every point outside the grid is at least ``pad`` from anything).
        pad: how far beyond the region occupied voxels are taken into account [m].
        max_cell: the finest grid edge wanted [m]; the edge is ``r / ceil(r / max_cell)``.

    Attributes:
        origin: world position of grid cell ``[0, 0, 0]``'s corner [m].
        cell: grid edge ``h`` [m].
        bound: ``(nx, ny, nz)`` float32 ``min(D, pad) − (√3/2)h`` [m]: lower bounds at the cell
            centres.
        outside: the bound returned outside the grid (``-inf`` when the region crops the
            world: unknown there, so colliding).
    """

    def __init__(
        self,
        world: WorldGeometry,
        region: tuple[np.ndarray, np.ndarray] | None = None,
        *,
        pad: float = 0.2,
        max_cell: float = 0.01,
    ) -> None:
        if not (np.isfinite(pad) and pad > 0):
            raise InvalidArgument(f"pad must be > 0 [m], got {pad}")
        if not (np.isfinite(max_cell) and max_cell > 0):
            raise InvalidArgument(f"max_cell must be > 0 [m], got {max_cell}")
        r = world.resolution
        m = max(1, int(np.ceil(r / max_cell - 1e-9)))
        h = r / m
        self.cell = h
        self.slack = float(0.5 * np.sqrt(3.0) * h)
        cropped = region is not None
        if region is None:
            lo, hi = world.bounds if len(world) else (np.zeros(3), np.zeros(3))
        else:
            lo, hi = (np.asarray(v, dtype=float).reshape(3) for v in region)
            if not (np.all(np.isfinite(lo)) and np.all(np.isfinite(hi)) and np.all(hi > lo)):
                raise InvalidArgument(f"region must be finite with hi > lo, got {region}")
        glo = np.floor((np.asarray(lo) - pad) / r) * r
        ghi = np.ceil((np.asarray(hi) + pad) / r) * r
        shape = np.maximum(np.rint((ghi - glo) / h).astype(np.int64), 1)
        cells = int(np.prod(shape))
        if cells > MAX_CELLS:
            raise ResourceLimit(
                f"distance field of {tuple(shape)} cells at {h:.4f} m exceeds {MAX_CELLS}; "
                "give a smaller region (around the robot) or a coarser max_cell"
            )
        self.origin = glo
        self.shape = tuple(int(s) for s in shape)
        occ = np.zeros(self.shape, dtype=bool)
        inside = world.within(glo, ghi)
        if len(inside):
            base = np.rint((inside.centers - 0.5 * r - glo) / h).astype(np.int64)  # (V, 3)
            off = np.stack(np.meshgrid(*(np.arange(m),) * 3, indexing="ij"), axis=-1).reshape(-1, 3)
            idx = (base[:, None, :] + off[None]).reshape(-1, 3)
            ok = np.all((idx >= 0) & (idx < shape), axis=1)
            idx = idx[ok]
            occ[idx[:, 0], idx[:, 1], idx[:, 2]] = True
        if occ.any():
            D = distance_transform_edt(~occ, sampling=h)
        else:
            D = np.full(self.shape, np.inf)
        self.bound = (np.minimum(D, pad) - self.slack).astype(np.float32)
        self.outside = -np.inf if cropped else float(pad - self.slack)
        self._flat = self.bound.ravel()
        self._strides = np.array([self.shape[1] * self.shape[2], self.shape[2], 1], dtype=np.int64)

    def lower_bound(self, points: np.ndarray) -> np.ndarray:
        """Lower bounds on ``dist(x, O)`` [m] for points ``(3, …)`` (coordinates first)."""
        x = np.asarray(points)
        dt = x.dtype.type if x.dtype.kind == "f" else np.float64
        shape_b = (3, *([1] * (x.ndim - 1)))
        u = (x - self.origin.reshape(shape_b).astype(dt)) / dt(self.cell)
        idx = np.floor(u)
        off = (u - idx - dt(0.5)) * dt(self.cell)  # x − q
        away = np.sqrt((off * off).sum(axis=0))
        idx = idx.astype(np.int64)
        shape = np.asarray(self.shape).reshape(shape_b)
        inside = np.all((idx >= 0) & (idx < shape), axis=0)
        flat = np.tensordot(self._strides, np.where(inside, idx, 0), axes=1)
        out = self._flat[flat] - away
        return np.where(inside, out, np.float32(self.outside))
