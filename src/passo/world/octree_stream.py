"""Building an OctoMap octree from millions of voxels at once: the ``.bt`` stream in numpy.

Inserting voxels into ``octomap.OcTree`` one ``updateNode`` at a time costs about 1.5 µs per
voxel and ray-cast ``insertPointCloud`` far more; a building at 2 cm has tens of millions of
surface voxels. OctoMap's binary format (``.bt``, ``OcTree::writeBinary``) is a pre-order walk
of the tree in which every inner node is two bytes: for each of its eight children two bits,
``00`` no child (unknown), ``01`` free leaf, ``10`` occupied leaf, ``11`` inner node (child
``i`` in bits ``2i, 2i+1`` of the little-endian 16-bit word; child ``i`` is the one with
``x = i & 1, y = i & 2, z = i & 4`` of the parent's key bits). Given all voxels sorted by
Morton code, every level of that tree is a ``unique`` of shifted codes, and the whole stream is
a handful of vectorized passes. ``octomap.OcTree.readBinary`` then builds the real tree in C++
(byte-for-byte the file OctoMap itself would write: the tests compare against ``writeBinary``).

The tree is pruned as OctoMap prunes it: eight occupied leaf siblings become one occupied leaf.
With ``free_box`` (binvox2bt's ``--mark-free``) every unknown cube inside the box becomes free,
as maximal cubes: a node is subdivided only where it holds an occupied voxel or crosses the
box's faces.
"""

from __future__ import annotations

import os
import tempfile

import numpy as np
import octomap
from numpy.typing import NDArray

from passo.world.voxelize import KEY_LIMIT

TREE_DEPTH = 16
_OCC, _FREE, _INNER = 2, 1, 3


def _spread_table() -> NDArray[np.int64]:
    """``T[k]``: the 16 bits of ``k`` spread to every third bit (bit b → bit 3b)."""
    k = np.arange(1 << TREE_DEPTH, dtype=np.int64)
    t = np.zeros_like(k)
    for b in range(TREE_DEPTH):
        t |= ((k >> b) & 1) << (3 * b)
    return t


_SPREAD = _spread_table()


def morton(keys: NDArray[np.int64], offset: int = 0) -> NDArray[np.int64]:
    """48-bit Morton codes of OctoMap keys ``(N, 3)`` (``keys + offset`` in ``[0, 65535]``, x lowest
    bit), in blocks small enough for the table and the block to stay in the cache (4× faster)."""
    k = np.asarray(keys, dtype=np.int64)
    code = np.empty(len(k), dtype=np.int64)
    block = 1 << 20
    for i in range(0, len(k), block):
        kb = k[i : i + block]
        if offset:
            kb = kb + offset
        c = _SPREAD[kb[:, 0]]
        c |= _SPREAD[kb[:, 1]] << 1
        c |= _SPREAD[kb[:, 2]] << 2
        code[i : i + block] = c
    return code


def demorton(code: NDArray[np.int64]) -> NDArray[np.int64]:
    """OctoMap keys ``(N, 3)`` of 48-bit Morton codes (inverse of :func:`morton`)."""
    code = np.asarray(code, dtype=np.int64)
    keys = np.zeros((len(code), 3), dtype=np.int64)
    for axis in range(3):
        c = code >> axis
        for b in range(TREE_DEPTH):
            keys[:, axis] |= ((c >> (3 * b)) & 1) << b
    return keys


def sorted_unique(a: NDArray[np.int64]) -> NDArray[np.int64]:
    """Sorted unique values (sort + compare: far faster than ``np.unique``'s hashing here)."""
    if a.size == 0:
        return a
    return _dedupe_sorted(np.sort(a))


def _dedupe_sorted(s: NDArray[np.int64]) -> NDArray[np.int64]:
    if s.size == 0:
        return s
    keep = np.empty(s.size, dtype=bool)
    keep[0] = True
    np.not_equal(s[1:], s[:-1], out=keep[1:])
    return s[keep]


def _in(sorted_set: NDArray[np.int64], x: NDArray[np.int64]) -> NDArray[np.bool_]:
    if sorted_set.size == 0:
        return np.zeros(x.shape, dtype=bool)
    i = np.minimum(np.searchsorted(sorted_set, x), sorted_set.size - 1)
    return sorted_set[i] == x


def _cube_vs_box(code: NDArray[np.int64], depth: int, lo: NDArray[np.int64], hi: NDArray[np.int64]
                 ) -> tuple[NDArray[np.bool_], NDArray[np.bool_]]:
    """(inside, outside) of the key cubes at ``depth`` against the key box ``[lo, hi]``."""
    side = 1 << (TREE_DEPTH - depth)
    k0 = demorton(code << (3 * (TREE_DEPTH - depth)))
    k1 = k0 + side - 1
    inside = np.all((k0 >= lo) & (k1 <= hi), axis=1)
    outside = np.any((k1 < lo) | (k0 > hi), axis=1)
    return inside, outside


class TreeLevels:
    """The nodes of a pruned octree, per depth, as sorted Morton prefixes.

    ``inner[d]``, ``occupied[d]``, ``free[d]`` hold the codes (``3·d`` bits) of the inner nodes,
    occupied leaves and free leaves at depth ``d`` (0 = root, 16 = finest voxels).

    Args:
        occupied_keys: ``(N, 3)`` voxel indices ``floor(x / r)`` (OctoMap key − 32768).
        free_box: ``(lo, hi)`` inclusive voxel index box whose unknown space becomes free.
    """

    def __init__(self, occupied_keys: NDArray[np.int64],
                 free_box: tuple[NDArray[np.int64], NDArray[np.int64]] | None = None) -> None:
        d_max = TREE_DEPTH
        self.inner: list[NDArray[np.int64]] = [np.zeros(0, np.int64) for _ in range(d_max + 1)]
        self.occupied = [np.zeros(0, np.int64) for _ in range(d_max + 1)]
        self.free = [np.zeros(0, np.int64) for _ in range(d_max + 1)]
        keys = np.asarray(occupied_keys, dtype=np.int64).reshape(-1, 3)
        occ = sorted_unique(morton(keys, KEY_LIMIT)) if len(keys) else np.zeros(0, np.int64)
        ancestors = [occ]
        for _ in range(d_max):  # shifting keeps the order: only adjacent repeats to drop
            ancestors.append(_dedupe_sorted(ancestors[-1] >> 3))
        ancestors.reverse()
        if free_box is None:
            for d in range(d_max):
                self.inner[d] = ancestors[d]
            self.occupied[d_max] = occ
        else:
            lo, hi = (np.asarray(b, dtype=np.int64) + KEY_LIMIT for b in free_box)
            mixed = np.zeros(1, dtype=np.int64)  # the root
            for d in range(1, d_max + 1):
                self.inner[d - 1] = mixed
                child = ((mixed[:, None] << 3) | np.arange(8)).ravel()
                inside, outside = _cube_vs_box(child, d, lo, hi)
                has_occ = _in(ancestors[d], child)
                if d == d_max:
                    self.occupied[d] = child[has_occ]
                    self.free[d] = child[~has_occ & inside]
                    break
                self.free[d] = child[~has_occ & inside]
                mixed = child[has_occ | (~inside & ~outside)]
        self._prune()
        if not self._root_has_children():
            self.inner[0] = np.zeros(0, np.int64)

    def _root_has_children(self) -> bool:
        return any(a.size for lvl in (self.inner, self.occupied, self.free) for a in lvl[1:])

    def _prune(self) -> None:
        for d in range(TREE_DEPTH, 1, -1):
            occ = self.occupied[d]
            if occ.size < 8:
                continue
            parent = occ >> 3
            starts = np.flatnonzero(np.r_[True, parent[1:] != parent[:-1]])
            counts = np.diff(np.r_[starts, parent.size])
            full = parent[starts[counts == 8]]
            if full.size == 0:
                continue
            # A parent with 8 occupied leaves has no other children: it becomes an occupied leaf.
            self.occupied[d] = occ[~_in(full, parent)]
            self.inner[d - 1] = self.inner[d - 1][~_in(full, self.inner[d - 1])]
            self.occupied[d - 1] = np.sort(np.concatenate([self.occupied[d - 1], full]))

    @property
    def size(self) -> int:
        """Number of nodes (inner and leaves), as OctoMap counts them."""
        return int(sum(a.size for lvl in (self.inner, self.occupied, self.free) for a in lvl))

    def stream(self) -> bytes:
        """The ``data`` part of a ``.bt`` file: two bytes per inner node, in pre-order."""
        words: list[NDArray[np.int64]] = []
        order_keys: list[NDArray[np.int64]] = []
        order_depth: list[NDArray[np.int64]] = []
        for d in range(TREE_DEPTH):
            parents = self.inner[d]
            if parents.size == 0:
                continue
            w = np.zeros(parents.size, dtype=np.int64)
            for nodes, code in ((self.inner[d + 1], _INNER), (self.occupied[d + 1], _OCC),
                                (self.free[d + 1], _FREE)):
                if nodes.size:
                    idx = np.searchsorted(parents, nodes >> 3)
                    w += np.bincount(idx, weights=(code << (2 * (nodes & 7))).astype(np.float64),
                                     minlength=parents.size).astype(np.int64)
            words.append(w)
            order_keys.append(parents << (3 * (TREE_DEPTH - d)))
            order_depth.append(np.full(parents.size, d, dtype=np.int64))
        if not words:
            return b""
        w_all = np.concatenate(words)
        order = np.lexsort((np.concatenate(order_depth), np.concatenate(order_keys)))
        return w_all[order].astype("<u2").tobytes()

    def leaves(self, resolution: float) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.bool_]]:
        """Leaf centres ``(N, 3)`` [m], sizes ``(N,)`` [m] and occupancy ``(N,)``."""
        cs, ss, os_ = [], [], []
        for d in range(TREE_DEPTH + 1):
            for nodes, occ in ((self.occupied[d], True), (self.free[d], False)):
                if nodes.size == 0:
                    continue
                side = 1 << (TREE_DEPTH - d)
                k0 = demorton(nodes << (3 * (TREE_DEPTH - d)))
                cs.append((k0 - KEY_LIMIT + side / 2) * resolution)
                ss.append(np.full(nodes.size, side * resolution))
                os_.append(np.full(nodes.size, occ))
        if not cs:
            return np.zeros((0, 3)), np.zeros(0), np.zeros(0, dtype=bool)
        return np.concatenate(cs), np.concatenate(ss), np.concatenate(os_)


def bt_header(size: int, resolution: float) -> bytes:
    """The text header of a ``.bt`` file, as ``OcTree::writeBinary`` writes it."""
    return (
        "# Octomap OcTree binary file\n"
        "# (feel free to add / change comments, but leave the first line as it is!)\n#\n"
        f"id OcTree\nsize {size}\nres {resolution!r}\ndata\n"
    ).encode()


def tree_from_levels(levels: TreeLevels, resolution: float) -> octomap.OcTree:
    """An ``octomap.OcTree`` read from the ``.bt`` stream of ``levels``."""
    tree = octomap.OcTree(resolution)
    if levels.size == 0:
        return tree
    fd, name = tempfile.mkstemp(suffix=".bt")
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(bt_header(levels.size, resolution))
            f.write(levels.stream())
        if not tree.readBinary(name.encode()):
            raise RuntimeError("octomap rejected the generated .bt stream")
    finally:
        os.unlink(name)
    return tree
