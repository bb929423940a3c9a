"""Merging voxels into few axis-aligned boxes (for MuJoCo geoms and coal collision objects).

Greedy run merging, one axis after the other: boxes that share their extent on the two other
axes and touch along the third are joined (sort, then a cumulative sum over "starts a new run"
flags). Three passes (x, y, z) turn a filled wall of thousands of voxels into a handful of
boxes. The union of the boxes is exactly the union of the input cubes.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray


def merge_boxes(lo: NDArray[np.int64], hi: NDArray[np.int64]) -> tuple[NDArray[np.int64], NDArray[np.int64]]:
    """Merge disjoint integer boxes ``[lo, hi)`` ``(N, 3)`` along x, then y, then z."""
    lo, hi = np.asarray(lo, dtype=np.int64).copy(), np.asarray(hi, dtype=np.int64).copy()
    for axis in range(3):
        if len(lo) < 2:
            break
        o1, o2 = (axis + 1) % 3, (axis + 2) % 3
        order = np.lexsort((lo[:, axis], hi[:, o2], lo[:, o2], hi[:, o1], lo[:, o1]))
        lo, hi = lo[order], hi[order]
        same = np.all(lo[1:, [o1, o2]] == lo[:-1, [o1, o2]], axis=1) & np.all(
            hi[1:, [o1, o2]] == hi[:-1, [o1, o2]], axis=1)
        cont = np.r_[False, same & (lo[1:, axis] == hi[:-1, axis])]
        starts = np.flatnonzero(~cont)
        ends = np.r_[starts[1:], len(lo)] - 1
        new_lo, new_hi = lo[starts].copy(), hi[starts].copy()
        new_hi[:, axis] = hi[ends, axis]
        lo, hi = new_lo, new_hi
    return lo, hi


def cubes_to_boxes(centres: NDArray[np.float64], sizes: NDArray[np.float64], resolution: float
                   ) -> NDArray[np.float64]:
    """Merged boxes ``(M, 6)`` as ``cx, cy, cz, sx, sy, sz`` [m] from cubes (octree leaves)."""
    if len(centres) == 0:
        return np.zeros((0, 6))
    r = float(resolution)
    half = np.round(sizes / r).astype(np.int64)
    lo = np.round((centres - sizes[:, None] / 2) / r).astype(np.int64)
    lo, hi = merge_boxes(lo, lo + half[:, None])
    return np.concatenate([(lo + hi) * (r / 2), (hi - lo) * r], axis=1)
