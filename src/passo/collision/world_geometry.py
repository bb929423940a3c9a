"""The world as the collision checkers see it: occupied voxels of one resolution.

A :class:`passo.world.World` stores an OctoMap octree; its merged occupied boxes
(``World.occupied_boxes()``: ``cx, cy, cz, sx, sy, sz``) are unions of leaf voxels. Both
checkers in this package need the same set of occupied space, so it is expanded once here into
leaf-voxel centres on OctoMap's grid (centres at ``(k + ½)·r``), from which

* the exact checker builds a ``coal.OcTree`` (``coal.makeOctree``: coal's Python bindings build
  an octree from a point cloud, not from OctoMap's binary stream, so the leaves are handed over
  as points at the same resolution — the same cells, the same grid);
* the batched checker rasterizes a 3D occupancy grid for its distance field.

The floor a robot stands on is occupied space too; :meth:`WorldGeometry.above` drops the voxels
whose centre lies below a height (the sole plane) so that standing is not a collision.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from passo.errors import InvalidArgument, ResourceLimit, WorldError

#: Most leaf voxels the expansion of merged boxes may produce (≈ 400 MB of float64 centres).
MAX_VOXELS = 15_000_000


@dataclass(frozen=True)
class WorldGeometry:
    """Occupied leaf voxels of a world.

    Attributes:
        centers: ``(N, 3)`` voxel centres in the world frame [m].
        resolution: voxel edge [m].
        name: the world's name (for messages).
        floor_z: the world's floor height [m] (:attr:`passo.world.World.floor_z`), or ``None``.
    """

    centers: np.ndarray
    resolution: float
    name: str = "world"
    floor_z: float | None = None

    def __post_init__(self) -> None:
        c = np.asarray(self.centers, dtype=float).reshape(-1, 3)
        if not np.all(np.isfinite(c)):
            raise WorldError(f"world {self.name!r} has non-finite voxel centres")
        if not (np.isfinite(self.resolution) and self.resolution > 0):
            raise InvalidArgument(f"voxel resolution must be > 0, got {self.resolution}")
        object.__setattr__(self, "centers", c)

    @classmethod
    def from_boxes(cls, boxes: np.ndarray, resolution: float, name: str = "world") -> WorldGeometry:
        """Expand axis-aligned boxes ``(N, 6)`` (centre, size) into leaf voxels of ``resolution``.

        Each box is cut into ``round(size / r)`` voxels per axis (at least one); the voxel
        centres are snapped to OctoMap's grid ``(k + ½)·r``. Vectorized over all boxes.
        """
        b = np.asarray(boxes, dtype=float).reshape(-1, 6)
        r = float(resolution)
        if not (np.isfinite(r) and r > 0):
            raise InvalidArgument(f"voxel resolution must be > 0, got {resolution}")
        if len(b) == 0:
            return cls(np.zeros((0, 3)), r, name)
        counts = np.maximum(np.rint(b[:, 3:] / r).astype(np.int64), 1)  # (N, 3)
        per_box = counts.prod(axis=1)
        total = int(per_box.sum())
        if total > MAX_VOXELS:
            raise ResourceLimit(
                f"world {name!r} expands to {total} voxels at {r} m (limit {MAX_VOXELS}); "
                "load it at a coarser resolution or crop it with bbox"
            )
        box_of = np.repeat(np.arange(len(b)), per_box)
        local = np.arange(total) - np.repeat(np.cumsum(per_box) - per_box, per_box)
        nx, ny = counts[box_of, 0], counts[box_of, 1]
        ix = local % nx
        iy = (local // nx) % ny
        iz = local // (nx * ny)
        lo = b[box_of, :3] - 0.5 * counts[box_of] * r
        idx = np.stack([ix, iy, iz], axis=1)
        raw = lo + (idx + 0.5) * r
        snapped = (np.floor(raw / r) + 0.5) * r  # snap onto the octree grid
        centers = np.unique(np.round(snapped / r * 2).astype(np.int64), axis=0) * (r / 2)
        return cls(centers, r, name)

    @classmethod
    def from_world(cls, world: Any) -> WorldGeometry:
        """The occupied voxels of a :class:`passo.world.World`.

        Its leaf voxels (``occupied_centers()``) when it has them, else its merged boxes
        (``occupied_boxes()``) cut back into voxels.
        """
        if isinstance(world, WorldGeometry):
            return world
        name = getattr(world, "name", "world")
        floor = getattr(world, "floor_z", None)
        floor = None if floor is None else float(floor)
        if callable(getattr(world, "occupied_centers", None)):
            centers, size = world.occupied_centers()
            if abs(float(size) - float(world.resolution)) < 1e-9:
                return cls(np.asarray(centers, dtype=float), float(size), name, floor)
        try:
            boxes = world.occupied_boxes()
            resolution = float(world.resolution)
        except AttributeError as e:
            raise InvalidArgument(
                f"expected a passo World (with occupied_boxes() and resolution), got {type(world).__name__}"
            ) from e
        return replace(cls.from_boxes(boxes, resolution, name), floor_z=floor)

    def above(self, z: float) -> WorldGeometry:
        """The voxels whose centre is at or above height ``z`` [m] (drops the floor below it)."""
        if not np.isfinite(z):
            raise InvalidArgument(f"floor height must be finite, got {z}")
        keep = self.centers[:, 2] >= z
        return WorldGeometry(self.centers[keep], self.resolution, self.name, self.floor_z)

    def within(self, lo: np.ndarray, hi: np.ndarray) -> WorldGeometry:
        """The voxels whose cube meets the box ``[lo, hi]``."""
        h = 0.5 * self.resolution
        c = self.centers
        keep = np.all((c + h >= np.asarray(lo)) & (c - h <= np.asarray(hi)), axis=1)
        return WorldGeometry(c[keep], self.resolution, self.name, self.floor_z)

    @property
    def bounds(self) -> np.ndarray:
        """``(2, 3)`` min/max corners of the occupied voxels [m] (zeros when empty)."""
        if len(self.centers) == 0:
            return np.zeros((2, 3))
        h = 0.5 * self.resolution
        return np.stack([self.centers.min(axis=0) - h, self.centers.max(axis=0) + h])

    def __len__(self) -> int:
        return len(self.centers)

    def coal_octree(self) -> Any:
        """A ``coal.OcTree`` holding the same voxels (``None`` when the world is empty)."""
        import coal

        if len(self.centers) == 0:
            return None
        return coal.makeOctree(np.ascontiguousarray(self.centers), self.resolution)
