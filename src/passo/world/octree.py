"""The occupancy octree: a real ``octomap.OcTree`` (Hornung et al., Autonomous Robots 2013).

:class:`OccupancyOctree` wraps the OctoMap tree (``.tree``) and keeps what numpy code needs
beside it: the leaves as arrays (centres, sizes, occupancy), rebuilt from the tree after it is
edited. Bulk construction goes through :mod:`passo.world.octree_stream` (the ``.bt`` stream
built in numpy); edits — point clouds with their sensor origin (rays free, end points occupied,
as ``octomap_server`` integrates a ``PointCloud2``), boxes added or cleared — go through
OctoMap's own ``insertPointCloud`` / ``updateNodes``.

Occupancy semantics are OctoMap's: a leaf is occupied when its probability exceeds the
occupancy threshold (0.5), free below it, and space with no node is unknown. A cell at a coarser
depth (multi-resolution query) is occupied if any leaf inside it is occupied, else free if any
is free, else unknown — the maximum-of-children rule of ``updateInnerOccupancy``.
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import octomap
from numpy.typing import ArrayLike, NDArray

from passo._io import native_stderr_silenced, write_bytes
from passo.errors import FileMissing, InvalidArgument, OctreeError, UnsupportedFormat
from passo.world.octree_stream import TREE_DEPTH, TreeLevels, tree_from_levels
from passo.world.voxelize import KEY_LIMIT, check_resolution

OCCUPIED, FREE, UNKNOWN = 1, 0, -1
_BT_MAGIC = b"# Octomap OcTree binary file"
_CLAMP = 1000.0  # log-odds step that saturates a node at the clamping threshold


class OccupancyOctree:
    """An OctoMap octree with numpy views of its leaves.

    Args:
        tree: The ``octomap.OcTree``.
        levels: The numpy description it was built from (saves reading the leaves back).
    """

    def __init__(self, tree: octomap.OcTree, levels: TreeLevels | None = None) -> None:
        self.tree = tree
        self.resolution: float = float(tree.getResolution())
        self._levels = levels
        self._leaves: tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.bool_]] | None = None

    # --- construction ----------------------------------------------------------------------

    @classmethod
    def from_voxels(cls, keys: ArrayLike, resolution: float, *,
                    free_box: tuple[ArrayLike, ArrayLike] | None = None) -> OccupancyOctree:
        """An octree whose occupied voxels are ``keys`` ``(N, 3)`` (indices ``floor(x / r)``).

        Args:
            keys: Voxel indices; repeats are fine.
            resolution: Voxel size [m].
            free_box: Inclusive voxel index box ``(lo, hi)`` whose other voxels become free
                (``--mark-free``); without it they stay unknown.
        """
        r = check_resolution(resolution)
        fb = None
        if free_box is not None:
            fb = (np.asarray(free_box[0], dtype=np.int64), np.asarray(free_box[1], dtype=np.int64))
        levels = TreeLevels(np.asarray(keys, dtype=np.int64).reshape(-1, 3), fb)
        return cls(tree_from_levels(levels, r), levels)

    @classmethod
    def empty(cls, resolution: float) -> OccupancyOctree:
        """An octree with nothing known."""
        return cls(octomap.OcTree(check_resolution(resolution)))

    @classmethod
    def read(cls, path: str | os.PathLike[str]) -> OccupancyOctree:
        """Read an OctoMap binary file (``.bt``).

        Raises:
            FileMissing: When ``path`` does not exist.
            UnsupportedFormat: When it is not a ``.bt`` file.
            OctreeError: When the file is truncated or corrupt.
        """
        p = Path(path)
        if not p.is_file():
            raise FileMissing(p, "OctoMap file")
        if p.suffix.lower() != ".bt":
            raise UnsupportedFormat(p, [".bt"], "OctoMap")
        with open(p, "rb") as f:
            head = f.read(len(_BT_MAGIC))
        if head != _BT_MAGIC:
            raise OctreeError(f"{p} is not an OctoMap binary file (no '{_BT_MAGIC.decode()}' header); "
                              "write it with octomap's writeBinary or passo map")
        size, res = _parse_header(p)
        tree = octomap.OcTree(res)
        with native_stderr_silenced():  # octomap's own complaint; passo's is below
            ok = tree.readBinary(str(p).encode())
        if not ok or tree.size() != size:
            raise OctreeError(f"{p} is truncated or corrupt: expected {size} nodes, read "
                              f"{tree.size()}; rebuild it with passo map")
        return cls(tree)

    def write(self, path: str | os.PathLike[str]) -> None:
        """Write the tree as an OctoMap binary file (``.bt``, what octovis and octomap_server read)."""
        p = Path(path)
        if p.suffix.lower() != ".bt":
            raise InvalidArgument(f"OctoMap files end in .bt, got {p.name}")
        data = self.to_bytes()  # written by passo, flushed and its size checked (a full disk)
        if not data.startswith(_BT_MAGIC):
            raise OctreeError(f"octomap could not serialize the tree for {p}")
        write_bytes(p, data)

    def to_bytes(self) -> bytes:
        """The whole ``.bt`` file as bytes (for coal's ``OcTree`` or a network)."""
        return bytes(self.tree.writeBinary())

    # --- edits -----------------------------------------------------------------------------

    def _edited(self) -> None:
        self._levels = None
        self._leaves = None

    def insert_point_cloud(self, points: ArrayLike, origin: ArrayLike, *, max_range: float = -1.0) -> None:
        """Integrate a sensor scan: rays from ``origin`` free, end ``points`` ``(N, 3)`` occupied [m].

        Each call is one probabilistic update (OctoMap's hit/miss log-odds), so a voxel seen
        free once after being occupied may need more scans to flip.
        """
        pts = np.ascontiguousarray(np.asarray(points, dtype=np.float64).reshape(-1, 3))
        o = np.asarray(origin, dtype=np.float64).reshape(3)
        if not (np.all(np.isfinite(pts)) and np.all(np.isfinite(o))):
            raise InvalidArgument("point cloud and sensor origin must be finite")
        self.tree.insertPointCloud(pts, o, maxrange=float(max_range), lazy_eval=True)
        self.tree.updateInnerOccupancy()
        self._edited()

    def _box_centres(self, lo: ArrayLike, hi: ArrayLike) -> NDArray[np.float64]:
        a, b = np.asarray(lo, dtype=float).reshape(3), np.asarray(hi, dtype=float).reshape(3)
        if not (np.all(np.isfinite(a)) and np.all(np.isfinite(b))):
            raise InvalidArgument("box corners must be finite")
        if np.any(a > b):
            raise InvalidArgument(f"box min {a.tolist()} exceeds max {b.tolist()} on some axis")
        r = self.resolution
        k0 = np.floor(a / r).astype(np.int64)
        k1 = np.ceil(b / r).astype(np.int64) - 1
        k1 = np.maximum(k1, k0)
        axes = [np.arange(k0[i], k1[i] + 1) for i in range(3)]
        grid = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, 3)
        return (grid + 0.5) * r

    def add_box(self, lo: ArrayLike, hi: ArrayLike) -> None:
        """Mark every voxel overlapping the box ``[lo, hi]`` [m] occupied (a new obstacle)."""
        self.tree.updateNodes(self._box_centres(lo, hi), _CLAMP, lazy_eval=True)
        self.tree.updateInnerOccupancy()
        self._edited()

    def clear_box(self, lo: ArrayLike, hi: ArrayLike) -> None:
        """Mark every voxel overlapping the box ``[lo, hi]`` [m] free (an obstacle moved away)."""
        self.tree.updateNodes(self._box_centres(lo, hi), -_CLAMP, lazy_eval=True)
        self.tree.updateInnerOccupancy()
        self._edited()

    # --- leaves and queries ----------------------------------------------------------------

    def leaves(self) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.bool_]]:
        """Every leaf: centres ``(N, 3)`` [m], edge lengths ``(N,)`` [m], occupied ``(N,)``."""
        if self._leaves is None:
            if self._levels is not None:
                self._leaves = self._levels.leaves(self.resolution)
            else:
                self._leaves = _read_leaves(self.tree)
        return self._leaves

    def occupied_leaves(self) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Centres ``(N, 3)`` and edge lengths ``(N,)`` [m] of the occupied leaves."""
        c, s, o = self.leaves()
        return c[o], s[o]

    def occupancy(self, points: ArrayLike, *, depth: int | None = None) -> NDArray[np.int8]:
        """Occupancy of world points ``(N, 3)``: 1 occupied, 0 free, -1 unknown.

        Args:
            points: Query points [m].
            depth: Tree depth of the query cells (16 = voxels; 15 = cubes of 2 voxels…);
                ``None`` for the leaves themselves.
        """
        p = np.ascontiguousarray(np.asarray(points, dtype=np.float64).reshape(-1, 3))
        if depth is None or depth >= TREE_DEPTH:
            return np.asarray(self.tree.getLabels(p), dtype=np.int8)
        if not 0 <= depth <= TREE_DEPTH:
            raise InvalidArgument(f"depth must be in 0..{TREE_DEPTH}, got {depth}")
        return self._coarse_occupancy(p, int(depth))

    def _coarse_occupancy(self, p: NDArray[np.float64], depth: int) -> NDArray[np.int8]:
        shift = TREE_DEPTH - depth
        c, s, o = self.leaves()
        r = self.resolution
        q = (np.floor(p / r).astype(np.int64) + KEY_LIMIT) >> shift
        # Leaves at least as coarse as the query cell contain it; finer ones are inside it.
        k0 = np.round((c - s[:, None] / 2) / r).astype(np.int64) + KEY_LIMIT
        cell = k0 >> shift
        res = np.full(len(p), UNKNOWN, dtype=np.int8)
        for state, occ in ((FREE, False), (OCCUPIED, True)):
            sel = o == occ
            if not sel.any():
                continue
            big = sel & (s >= r * (1 << shift))
            small = sel & ~big
            hits = np.zeros(len(p), dtype=bool)
            if small.any():
                hits |= _rows_in(cell[small], q)
            if big.any():
                lvl = np.round(np.log2(s[big] / r)).astype(np.int64)
                for ls in np.unique(lvl):
                    g = np.flatnonzero(big)[lvl == ls]
                    hits |= _rows_in(k0[g] >> ls, (q << shift) >> ls)
            res[hits] = state
        return res

    def occupied_voxels(self, *, depth: int = TREE_DEPTH) -> NDArray[np.int64]:
        """Indices ``(N, 3)`` of the occupied cells at ``depth`` (cells of ``r·2^(16−depth)``).

        Coarse occupied leaves are split into the cells they cover (mind the count for
        big filled volumes); cells at ``depth`` are indexed ``floor(x / (r·2^(16−depth)))``.
        """
        shift = TREE_DEPTH - depth
        c, s = self.occupied_leaves()
        r = self.resolution
        out = []
        k0 = np.round((c - s[:, None] / 2) / r).astype(np.int64) + KEY_LIMIT
        n = np.maximum(np.round(s / r).astype(np.int64) >> shift, 1)
        for m in np.unique(n):
            g = k0[n == m] >> shift
            off = np.stack(np.meshgrid(*[np.arange(m)] * 3, indexing="ij"), axis=-1).reshape(-1, 3)
            out.append((g[:, None, :] + off[None]).reshape(-1, 3))
        if not out:
            return np.zeros((0, 3), dtype=np.int64)
        keys = np.unique(np.concatenate(out), axis=0)
        return keys - (KEY_LIMIT >> shift)

    def occupied_centers(self, *, depth: int | None = None) -> tuple[NDArray[np.float64], float]:
        """Centres ``(N, 3)`` [m] of the occupied cells at ``depth`` and the cell size [m]."""
        d = TREE_DEPTH if depth is None else int(depth)
        size = self.resolution * (1 << (TREE_DEPTH - d))
        centres = ((self.occupied_voxels(depth=d) + 0.5) * size).astype(np.float64)
        return centres, size

    # --- summary ---------------------------------------------------------------------------

    def bounds(self) -> NDArray[np.float64]:
        """``(2, 3)`` min/max corner [m] of the known (occupied or free) leaves."""
        c, s, _ = self.leaves()
        if len(c) == 0:
            return np.zeros((2, 3))
        return np.array([(c - s[:, None] / 2).min(axis=0), (c + s[:, None] / 2).max(axis=0)])

    def stats(self) -> dict[str, float | int | list[list[float]]]:
        """Counts and volumes: what ``passo map-info`` prints."""
        c, s, o = self.leaves()
        vol = s**3
        occ_b = (np.array([(c[o] - s[o, None] / 2).min(axis=0), (c[o] + s[o, None] / 2).max(axis=0)])
                 if o.any() else np.zeros((2, 3)))
        return {
            "resolution_m": self.resolution,
            "nodes": int(self.tree.size()),
            "leaves": len(c),
            "occupied_leaves": int(o.sum()),
            "free_leaves": int((~o).sum()),
            "occupied_volume_m3": float(vol[o].sum()),
            "free_volume_m3": float(vol[~o].sum()),
            "occupied_bounds_m": occ_b.tolist(),
            "memory_bytes": int(self.tree.memoryUsage()),
        }


def _rows_in(table: NDArray[np.int64], q: NDArray[np.int64]) -> NDArray[np.bool_]:
    """Whether each row of ``q`` ``(N, 3)`` is a row of ``table`` ``(M, 3)`` (non-negative ints)."""
    def pack(a: NDArray[np.int64]) -> NDArray[np.int64]:
        return (a[:, 0] << 34) | (a[:, 1] << 17) | a[:, 2]
    t = np.sort(pack(table))
    x = pack(q)
    i = np.minimum(np.searchsorted(t, x), t.size - 1)
    return t[i] == x


def _read_leaves(tree: octomap.OcTree) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.bool_]]:
    """The leaves of an OctoMap tree, by its leaf iterator (about 1.5 µs per leaf)."""
    n = int(tree.getNumLeafNodes()) if tree.size() else 0
    c = np.empty((n, 3))
    s = np.empty(n)
    o = np.empty(n, dtype=bool)
    if n == 0:
        return c, s, o
    thres = tree.getOccupancyThresLog()
    i = 0
    for it in tree.begin_leafs():
        c[i] = it.getCoordinate()
        s[i] = it.getSize()
        o[i] = it.getValue() > thres
        i += 1
    c, s, o = c[:i], s[:i], o[:i]
    # octomap computes coordinates in float32: snap the cubes back onto the voxel grid.
    r = float(tree.getResolution())
    s = r * np.round(s / r)
    c = (np.round((c - s[:, None] / 2) / r) * r) + s[:, None] / 2
    return c, s, o


def _parse_header(path: Path) -> tuple[int, float]:
    """``(size, resolution)`` from a ``.bt`` header, or :class:`OctreeError`."""
    size, res = None, None
    with open(path, "rb") as f:
        for _ in range(64):
            line = f.readline()
            if not line:
                break
            text = line.decode("ascii", errors="replace").strip()
            if text.startswith("size "):
                size = text.split()[1]
            elif text.startswith("res "):
                res = text.split()[1]
            elif text == "data":
                break
    try:
        n, r = int(size), float(res)  # type: ignore[arg-type]
    except (TypeError, ValueError) as e:
        raise OctreeError(f"{path} has a corrupt OctoMap header (size {size!r}, res {res!r}); "
                          "rebuild it with passo map") from e
    if n < 0 or not np.isfinite(r) or r <= 0:
        raise OctreeError(f"{path} has a corrupt OctoMap header (size {n}, res {r})")
    return n, r
