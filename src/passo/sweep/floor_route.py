"""Is there a route on the floor? Free stances and their connection on a :class:`FloorMap`.

A stance is *free* with clearance ``r`` when every floor cell within ``r`` of it is walkable:
the floor map's distance field (distance from a cell centre to the nearest blocked cell
centre) is at least ``r`` there. A *route* exists when the start and goal cells lie in the same
4-connected component of those cells (``scipy.ndimage.label``): a disc of radius ``r`` can
slide from one to the other, so a robot whose body fits in that disc can walk it. This is the
guarantee the scene generators give; the footstep planner then decides whether the robot's
steps really get through.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy import ndimage

from passo.world.floor_map import FREE, OCCUPIED, FloorMap

Box = tuple[float, float, float, float, float, float]


def box_floor_map(boxes: Sequence[Box], floor_xy: tuple[float, float, float, float], *,
                  resolution: float = 0.02, inflate: float = 0.05) -> FloorMap:
    """The floor map of boxes standing on a floor (every box blocks the floor under it).

    Args:
        boxes: ``(x_min, y_min, z_min, x_max, y_max, z_max)`` obstacles [m] (the floor slab
            itself is not one of them).
        floor_xy: ``(x_min, y_min, x_max, y_max)`` of the floor [m]; the map covers it.
        resolution: cell size [m].
        inflate: how much each footprint grows on every side [m] — the voxels a world is
            built from reach up to one voxel beyond a box's faces, so a route that exists here
            exists on the pipeline's own floor map too.
    """
    x0, y0, x1, y1 = (float(v) for v in floor_xy)
    w = int(np.ceil((x1 - x0) / resolution))
    h = int(np.ceil((y1 - y0) / resolution))
    occ = np.full((h, w), FREE, dtype=np.int8)
    cx = x0 + (np.arange(w) + 0.5) * resolution
    cy = y0 + (np.arange(h) + 0.5) * resolution
    for b in boxes:
        ix = (cx > b[0] - inflate) & (cx < b[3] + inflate)
        iy = (cy > b[1] - inflate) & (cy < b[4] + inflate)
        occ[np.ix_(iy, ix)] = OCCUPIED
    # the floor's own edge: beyond it the map is unknown (blocked), so its border cells are too
    occ[[0, -1], :] = OCCUPIED
    occ[:, [0, -1]] = OCCUPIED
    return FloorMap.from_occupancy(occ, resolution, origin=(x0, y0))


def walkable(fm: FloorMap, clearance: float) -> NDArray[np.bool_]:
    """``(H, W)`` cells at least ``clearance`` [m] from every blocked cell."""
    return np.asarray(fm.distance >= clearance - 1e-9)


def stance_free(fm: FloorMap, xy: ArrayLike, clearance: float) -> bool:
    """Whether a stance at ``xy`` keeps ``clearance`` [m] from everything blocked."""
    if not bool(fm.in_bounds(np.asarray(xy, dtype=float))):
        return False
    return bool(fm.distance_at(np.asarray(xy, dtype=float)) >= clearance - 1e-9)


def route_exists(fm: FloorMap, start_xy: ArrayLike, goal_xy: ArrayLike, clearance: float) -> bool:
    """Whether a disc of radius ``clearance`` slides from start to goal (module docstring)."""
    if not (stance_free(fm, start_xy, clearance) and stance_free(fm, goal_xy, clearance)):
        return False
    labels, _ = ndimage.label(walkable(fm, clearance))
    (si, sj), (gi, gj) = (fm.world_to_cell(np.asarray(p, dtype=float)) for p in (start_xy, goal_xy))
    return bool(labels[si, sj] != 0 and labels[si, sj] == labels[gi, gj])


def pick_pair(fm: FloorMap, rng: np.random.Generator, *, distance: float, clearance: float,
              tolerance: float = 0.1, tries: int = 200, stance_clearance: float | None = None
              ) -> tuple[NDArray[np.float64], NDArray[np.float64]] | None:
    """A random start and goal on the free floor, ``distance`` ± ``tolerance`` apart [m], each
    ``stance_clearance`` (default ``clearance``) from anything blocked, joined by a route of
    ``clearance``; ``None`` when ``tries`` draws found none."""
    labels, _ = ndimage.label(walkable(fm, clearance))
    ok = walkable(fm, max(clearance, clearance if stance_clearance is None else stance_clearance))
    iy, ix = np.nonzero(ok)
    if len(iy) == 0:
        return None
    centres = fm.origin + (np.column_stack([ix, iy]) + 0.5) * fm.resolution
    for _ in range(tries):
        k = int(rng.integers(len(iy)))
        d = np.linalg.norm(centres - centres[k], axis=1)
        same = labels[iy, ix] == labels[iy[k], ix[k]]
        near = np.flatnonzero(same & (np.abs(d - distance) <= tolerance))
        if len(near):
            g = int(near[rng.integers(len(near))])
            return centres[k].copy(), centres[g].copy()
    return None
