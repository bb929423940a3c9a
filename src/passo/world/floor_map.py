"""The floor map: a 2D occupancy grid, a height map and a Euclidean distance field.

The footstep planner of the thesis (ch. 6.1, after Hornung et al.'s ``footstep_planner``) works
on a flattened world: every cell of a horizontal grid says whether something the robot could
bump into lies in the band of heights the robot occupies above the floor. Alongside it passo
keeps

* a **height map** — the standing height of each cell [m] (``nan`` where nothing to stand on),
  for stepping onto platforms;
* a **distance field** — for each cell, the Euclidean distance [m] from its centre to the
  nearest blocked cell centre (0 inside obstacles), computed with
  :func:`scipy.ndimage.distance_transform_edt` (Maurer, Qi & Raghavan 2003, exact EDT in
  linear time). A footstep whose sole's circumscribed circle fits in the distance is free
  without looking at single cells (Hornung's quick test).

Grid layout: ``occupancy[iy, ix]`` (row = y, column = x), cell ``[0, 0]``'s lower-left corner at
``origin`` (world xy [m]); cell ``[iy, ix]`` covers
``[ox + ix·r, ox + (ix+1)·r) × [oy + iy·r, oy + (iy+1)·r)``. Values ``FREE = 0``,
``OCCUPIED = 1``, ``UNKNOWN = -1``. Whether unknown cells block is the map's ``unknown``
policy (``"occupied"``, the safe default, or ``"free"``); cells outside the map always block.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy import ndimage

from passo.errors import FileMissing, InvalidArgument, WorldError

FREE = 0
OCCUPIED = 1
UNKNOWN = -1
UNKNOWN_POLICIES = ("occupied", "free")


def _check_policy(unknown: str) -> str:
    if unknown not in UNKNOWN_POLICIES:
        raise InvalidArgument(
            f"unknown-cell policy must be one of {', '.join(UNKNOWN_POLICIES)}, got {unknown!r}"
        )
    return unknown


def _check_resolution(resolution: float) -> float:
    r = float(resolution)
    if not np.isfinite(r) or r <= 0:
        raise InvalidArgument(f"floor map resolution must be a positive number of metres, got {resolution!r}")
    return r


class FloorMap:
    """A 2D occupancy grid with height map and distance field (see the module docstring).

    Args:
        occupancy: ``(H, W)`` ints in ``{FREE, OCCUPIED, UNKNOWN}``, indexed ``[iy, ix]``.
        resolution: Cell size [m].
        origin: World xy [m] of cell ``[0, 0]``'s lower-left corner.
        height: ``(H, W)`` standing height per cell [m], ``nan`` where none; default 0.
        unknown: ``"occupied"`` (unknown cells block) or ``"free"``.

    Raises:
        InvalidArgument: On a non-2-D grid, values other than -1/0/1, a bad resolution or policy.
    """

    def __init__(
        self,
        occupancy: ArrayLike,
        resolution: float,
        origin: ArrayLike = (0.0, 0.0),
        height: ArrayLike | None = None,
        unknown: str = "occupied",
    ) -> None:
        occ = np.asarray(occupancy)
        if occ.ndim != 2 or occ.shape[0] == 0 or occ.shape[1] == 0:
            raise InvalidArgument(f"floor map occupancy must be a non-empty 2-D grid, got shape {occ.shape}")
        if occ.dtype == bool:
            occ = occ.astype(np.int8)
        bad = (occ < UNKNOWN) | (occ > OCCUPIED) | (occ != np.round(occ))
        if bad.any():
            raise InvalidArgument(
                "floor map occupancy values must be 0 (free), 1 (occupied) or -1 (unknown); "
                f"found {np.unique(occ[bad])[:5].tolist()}"
            )
        self.occupancy: NDArray[np.int8] = occ.astype(np.int8)
        self.resolution: float = _check_resolution(resolution)
        o = np.asarray(origin, dtype=float).reshape(-1)
        if o.shape != (2,) or not np.all(np.isfinite(o)):
            raise InvalidArgument(f"floor map origin must be two finite numbers (x, y), got {origin!r}")
        self.origin: NDArray[np.float64] = o
        if height is None:
            h = np.zeros(occ.shape, dtype=float)
        else:
            h = np.asarray(height, dtype=float)
            if h.shape != occ.shape:
                raise InvalidArgument(f"height map shape {h.shape} differs from occupancy shape {occ.shape}")
        self.height: NDArray[np.float64] = h
        self.unknown: str = _check_policy(unknown)
        # Distance from each cell centre to the nearest blocked cell centre [m] (Maurer EDT).
        blocked = self.blocked
        if blocked.any():
            # In cells, then scaled: the grid is isotropic, and scipy is faster without sampling.
            d = ndimage.distance_transform_edt(~blocked)
            d *= self.resolution
            self.distance: NDArray[np.float64] = d
        else:
            self.distance = np.full(occ.shape, np.inf)
        for a in (self.occupancy, self.height, self.distance, self.origin):
            a.setflags(write=False)

    # --- construction ----------------------------------------------------------------------

    @classmethod
    def from_occupancy(
        cls,
        occupancy: ArrayLike,
        resolution: float,
        origin: ArrayLike = (0.0, 0.0),
        height: ArrayLike | None = None,
        unknown: str = "occupied",
    ) -> FloorMap:
        """A floor map from a grid: bools (True = occupied) or ints in ``{-1, 0, 1}``."""
        return cls(occupancy, resolution, origin=origin, height=height, unknown=unknown)

    # --- shape -----------------------------------------------------------------------------

    @property
    def shape(self) -> tuple[int, int]:
        """``(H, W)``: rows (y) and columns (x)."""
        return (int(self.occupancy.shape[0]), int(self.occupancy.shape[1]))

    @property
    def bounds(self) -> NDArray[np.float64]:
        """``(2, 2)`` world xy [m]: ``[[x_min, y_min], [x_max, y_max]]`` of the covered area."""
        h, w = self.shape
        return np.array([self.origin, self.origin + self.resolution * np.array([w, h])])

    @property
    def blocked(self) -> NDArray[np.bool_]:
        """``(H, W)`` cells a foot may not touch: occupied, and unknown per the policy."""
        b = self.occupancy == OCCUPIED
        if self.unknown == "occupied":
            b = b | (self.occupancy == UNKNOWN)
        return b

    # --- coordinates -----------------------------------------------------------------------

    def world_to_cell(self, xy: ArrayLike) -> NDArray[np.int64]:
        """Cell indices ``(…, 2)`` as ``(iy, ix)`` (row, column) of world points ``(…, 2)`` [m].

        Points outside the map give indices outside ``[0, H) × [0, W)``; see :meth:`in_bounds`.
        """
        p = np.asarray(xy, dtype=float)
        ixy = np.floor((p - self.origin) / self.resolution).astype(np.int64)
        return ixy[..., ::-1]

    def cell_to_world(self, ij: ArrayLike) -> NDArray[np.float64]:
        """World xy ``(…, 2)`` [m] of the centres of cells ``(…, 2)`` given as ``(iy, ix)``."""
        c = np.asarray(ij, dtype=float)[..., ::-1]
        return self.origin + (c + 0.5) * self.resolution

    def in_bounds(self, xy: ArrayLike) -> NDArray[np.bool_]:
        """Whether world points ``(…, 2)`` lie on the map."""
        ij = self.world_to_cell(xy)
        h, w = self.shape
        return (ij[..., 0] >= 0) & (ij[..., 0] < h) & (ij[..., 1] >= 0) & (ij[..., 1] < w)

    def _lookup(self, grid: NDArray[Any], xy: ArrayLike, outside: Any) -> NDArray[Any]:
        ij = self.world_to_cell(xy)
        inside = self.in_bounds(xy)
        h, w = self.shape
        iy = np.clip(ij[..., 0], 0, h - 1)
        ix = np.clip(ij[..., 1], 0, w - 1)
        return np.where(inside, grid[iy, ix], outside)

    def distance_at(self, xy: ArrayLike) -> NDArray[np.float64]:
        """Distance field [m] at world points ``(…, 2)`` (cell lookup; 0 outside the map)."""
        return self._lookup(self.distance, xy, 0.0)

    def height_at(self, xy: ArrayLike) -> NDArray[np.float64]:
        """Standing height [m] at world points ``(…, 2)`` (``nan`` outside the map)."""
        return self._lookup(self.height, xy, np.nan)

    def occupied_at(self, xy: ArrayLike) -> NDArray[np.bool_]:
        """Whether world points ``(…, 2)`` are blocked (occupied, unknown per policy, or off the map)."""
        return self._lookup(self.blocked, xy, True)

    # --- files -----------------------------------------------------------------------------

    def save(self, path: str | os.PathLike[str]) -> None:
        """Write the map to ``path`` (``.npz``), atomically."""
        from passo._io import atomic_path

        p = Path(path)
        if p.suffix != ".npz":
            raise InvalidArgument(f"floor map files end in .npz, got {p.name}")
        with atomic_path(p) as tmp, open(tmp, "wb") as f:
            np.savez_compressed(
                f, occupancy=self.occupancy, resolution=self.resolution, origin=self.origin,
                height=self.height, unknown=np.array(self.unknown),
            )

    @classmethod
    def load(cls, path: str | os.PathLike[str]) -> FloorMap:
        """Read a map written by :meth:`save`.

        Raises:
            FileMissing: When ``path`` does not exist.
            WorldError: When the file is not a floor map ``.npz``.
        """
        p = Path(path)
        if not p.is_file():
            raise FileMissing(p, "floor map")
        try:
            with np.load(p, allow_pickle=False) as z:
                return cls(z["occupancy"], float(z["resolution"]), origin=z["origin"],
                           height=z["height"], unknown=str(z["unknown"]))
        except (OSError, ValueError, KeyError, EOFError) as e:
            raise WorldError(f"{p} is not a passo floor map (.npz written by FloorMap.save): {e}") from e

    def __repr__(self) -> str:
        h, w = self.shape
        n_occ = int((self.occupancy == OCCUPIED).sum())
        return (f"FloorMap({w}×{h} cells of {self.resolution} m at origin {self.origin.tolist()}, "
                f"{n_occ} occupied, unknown={self.unknown!r})")
