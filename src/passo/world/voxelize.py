"""Surface voxelization by exact triangle–box overlap (binvox's job, vectorized with numpy).

A voxel is occupied when a triangle touches it: the separating axis theorem (Akenine-Möller,
"Fast 3D triangle-box overlap testing", J. Graphics Tools 6(1), 2001) says a triangle and a box
are disjoint exactly when one of 13 axes separates them — the 3 box normals, the triangle
normal, and the 9 cross products of the triangle edges with the box axes. Point sampling on the
surface (trimesh's ``voxelized``) leaves holes and, on a whole building, exhausts the memory;
this test leaves no holes by construction.

Candidates are kept near-minimal with the column method: each triangle is projected along the
axis ``w`` of its largest normal component; for every grid column ``(u, v)`` its projection
touches (a 2-D triangle–square test), only the 1–3 voxels the triangle's plane crosses in that
column are tested. So the work is proportional to the surface area over ``r²``, not to the
triangles' bounding boxes (a diagonal wall's box is mostly empty). Everything runs in chunks
of ``(triangle, column)`` pairs over numpy arrays.

Voxels are OctoMap's: voxel ``i`` along an axis is ``[i·r, (i+1)·r)`` (``key = floor(x / r)``),
half-open. A triangle merely touching a voxel's face, edge or corner does not occupy it (boxes
are tested shrunk by ε = 10⁻⁹ voxel on every side), so a wall ending on a grid line does not
spill into the next voxel. A face lying exactly on a voxel face (a floor at ``z = 0``, a wall on a grid line) would touch
the voxels on both sides of it; it is moved by 10⁻⁶ voxel against its normal first, so it fills
only the voxel on the solid's side: a floor's voxels end at its top, where a foot stands, and
a wall's start at its base. (Outward normals: for a mesh with flipped normals the face goes to
the other side, still within one voxel of the surface; a face given with both windings is a
two-sided sheet and stays where it is: on a boundary it fills the voxel above, as a point on it
is looked up by ``coordToKey``.)

Why hand-written: trimesh's ``voxelized`` samples points (holes) and is too memory-hungry, and
no library in the dependency set offers exact surface voxelization.
"""

from __future__ import annotations

from collections.abc import Iterator

import numpy as np
from numpy.typing import NDArray

from passo.errors import InvalidArgument, ResourceLimit
from passo.progress import progress
from passo.validate import available_memory

_EPS = 1e-9  # [voxel units] shrinks each box on every side: touching a face is not overlapping
_INSET = 1e-6  # [voxel units] triangles move this far against their normal (into the solid)
_CHUNK = 250_000  # (triangle, row) and (triangle, column) pairs per numpy chunk
KEY_LIMIT = 32768  # OctoMap keys are 16 bits, centred: voxel indices in [-32768, 32767]
BYTES_PER_VOXEL = 120  # peak bytes per surface voxel: keys, Morton codes, the octree's nodes


def check_resolution(resolution: float) -> float:
    """``resolution`` as a float, or :class:`InvalidArgument` when it is not a positive number."""
    try:
        r = float(resolution)
    except (TypeError, ValueError) as e:
        raise InvalidArgument(f"resolution must be a number of metres, got {resolution!r}") from e
    if not np.isfinite(r) or r <= 0:
        raise InvalidArgument(f"resolution must be > 0 m, got {resolution!r}; try 0.05")
    return r


def estimate_voxels(triangles: NDArray[np.float64], resolution: float) -> int:
    """Estimated number of surface voxels of ``triangles`` ``(F, 3, 3)`` [m] at ``resolution``.

    Each triangle touches about ``A_w / r² + P / r + 1`` voxels, with ``A_w`` its area projected
    along its dominant normal axis and ``P`` its perimeter (the columns its edges cross). The
    estimate costs ``O(F)`` and runs before any voxel is made.
    """
    r = check_resolution(resolution)
    e0 = triangles[:, 1] - triangles[:, 0]
    e1 = triangles[:, 2] - triangles[:, 0]
    n = np.cross(e0, e1)
    a_w = 0.5 * np.abs(n).max(axis=1)
    perim = (np.linalg.norm(e0, axis=1) + np.linalg.norm(e1, axis=1)
             + np.linalg.norm(triangles[:, 2] - triangles[:, 1], axis=1))
    return int(np.sum(1.5 * a_w / r**2 + 2.0 * perim / r + 1.0))


def check_memory(n_voxels: int, resolution: float, what: str, max_bytes: int | None = None) -> None:
    """Raise :class:`ResourceLimit` when ``n_voxels`` would not fit in the memory available."""
    need = int(n_voxels) * BYTES_PER_VOXEL
    limit = available_memory() if max_bytes is None else int(max_bytes)
    if need > limit:
        raise ResourceLimit(
            f"{what} at resolution {resolution:g} m would make about {n_voxels:.3g} voxels and "
            f"need about {need / 2**30:.1f} GiB of memory, more than the {limit / 2**30:.1f} GiB "
            "available; use a coarser --resolution or crop with --bbox"
        )


def _rows(lo_v: NDArray[np.int64], n_v: NDArray[np.int64]
          ) -> Iterator[tuple[NDArray[np.int64], NDArray[np.int64]]]:
    """Chunks of ``(triangle, iv)``: every grid row each triangle's projection spans."""
    cum = np.cumsum(n_v)
    cuts = np.searchsorted(cum, np.arange(_CHUNK, int(cum[-1]) + _CHUNK, _CHUNK), side="right")
    start = 0
    for stop in np.unique(np.append(cuts, n_v.size)):
        if stop <= start:
            continue
        sel = np.arange(start, int(stop))
        if stop == start + 1 and n_v[start] > _CHUNK:  # one huge triangle: cut its rows
            for r0 in range(0, int(n_v[start]), _CHUNK):
                iv = lo_v[start] + np.arange(r0, min(int(n_v[start]), r0 + _CHUNK))
                yield np.full(iv.size, start, dtype=np.int64), iv
        else:
            c = n_v[sel]
            tri = np.repeat(sel, c)
            local = np.arange(tri.size, dtype=np.int64) - np.repeat(np.cumsum(c) - c, c)
            yield tri, lo_v[tri] + local
        start = int(stop)


def _strip_extent(p: NDArray[np.float64], a: NDArray[np.float64], b: NDArray[np.float64]
                  ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """u-extent of projected triangles ``p`` ``(K, 3, 2)`` clipped to strips ``a ≤ v ≤ b``.

    The clipped polygon is convex, so its extreme points are endpoints of the edges clipped to
    the strip; a triangle meeting the (unbounded) strip has an edge inside it.
    """
    u_min = np.full(len(p), np.inf)
    u_max = np.full(len(p), -np.inf)
    for i in range(3):
        p0, p1 = p[:, i], p[:, (i + 1) % 3]
        dv = p1[:, 1] - p0[:, 1]
        horizontal = dv == 0
        inv = 1.0 / np.where(horizontal, 1.0, dv)
        ta = (a - p0[:, 1]) * inv
        tb = (b - p0[:, 1]) * inv
        t_lo = np.where(horizontal, 0.0, np.maximum(0.0, np.minimum(ta, tb)))
        t_hi = np.where(horizontal, 1.0, np.minimum(1.0, np.maximum(ta, tb)))
        inside = np.where(horizontal, (p0[:, 1] >= a) & (p0[:, 1] <= b), t_lo <= t_hi)
        du = p1[:, 0] - p0[:, 0]
        u0 = p0[:, 0] + t_lo * du
        u1 = p0[:, 0] + t_hi * du
        u_min = np.where(inside, np.minimum(u_min, np.minimum(u0, u1)), u_min)
        u_max = np.where(inside, np.maximum(u_max, np.maximum(u0, u1)), u_max)
    return u_min, u_max


def triangle_box_overlap(tri: NDArray[np.float64], centre: NDArray[np.float64],
                         half: float) -> NDArray[np.bool_]:
    """Exact overlap of triangles ``(K, 3, 3)`` with axis-aligned cubes (SAT, 13 axes).

    Args:
        tri: Triangle vertices.
        centre: ``(K, 3)`` cube centres.
        half: Cube half size (same units).

    Returns:
        ``(K,)`` True where triangle ``k`` touches cube ``k`` (closed sets).
    """
    v = tri - centre[:, None, :]
    ok = np.all(v.min(axis=1) <= half, axis=1) & np.all(v.max(axis=1) >= -half, axis=1)
    e = np.stack([v[:, 1] - v[:, 0], v[:, 2] - v[:, 1], v[:, 0] - v[:, 2]], axis=1)
    n = np.cross(e[:, 0], e[:, 1])
    d = np.einsum("kj,kj->k", n, v[:, 0])
    ok &= np.abs(d) <= half * np.abs(n).sum(axis=1)
    for i in range(3):
        ei = e[:, i]
        for axis in range(3):
            a = np.zeros_like(ei)
            # a = e_i × unit(axis)
            j, k = (axis + 1) % 3, (axis + 2) % 3
            a[:, j] = ei[:, k]
            a[:, k] = -ei[:, j]
            p = np.einsum("kvj,kj->kv", v, a)
            rad = half * np.abs(a).sum(axis=1)
            ok &= (p.min(axis=1) <= rad) & (p.max(axis=1) >= -rad)
    return ok


def _aligned_runs(iu0: NDArray[np.int64], n_u: NDArray[np.int64], iv: NDArray[np.int64],
                  k: NDArray[np.int64], axes: tuple[int, int, int]) -> list[NDArray[np.int64]]:
    """Voxels ``(3, n)`` of runs ``iu0 … iu0 + n_u − 1`` in rows ``iv`` at layers ``k`` (all ``n_u > 0``).

    The run indices come from one cumulative sum of steps (1 inside a run, the jump to the
    next run's start at its first voxel), in blocks that stay in the cache.
    """
    u, v, w = axes
    res = []
    cum = np.cumsum(n_u)
    cuts = np.searchsorted(cum, np.arange(4 * _CHUNK, int(cum[-1]) + 4 * _CHUNK, 4 * _CHUNK), side="right")
    start = 0
    for stop in np.unique(np.append(cuts, n_u.size)):
        s = slice(start, max(int(stop), start + 1))
        start = s.stop
        if s.start >= n_u.size:
            break
        nb, first = n_u[s], iu0[s]
        tot = int(nb.sum())
        step = np.ones(tot, dtype=np.int64)
        heads = np.cumsum(nb) - nb
        step[0] = first[0]
        step[heads[1:]] = first[1:] - (first[:-1] + nb[:-1] - 1)
        block = np.empty((3, tot), dtype=np.int64)
        np.cumsum(step, out=block[u])
        block[v] = np.repeat(iv[s], nb)
        block[w] = np.repeat(k[s], nb)
        res.append(block)
    return res


def _column_voxels(tw: NDArray[np.float64], planes: tuple[NDArray[np.float64], ...],
                   tri_i: NDArray[np.int64], iu: NDArray[np.int64], iv: NDArray[np.int64],
                   axes: tuple[int, int, int], half: float) -> list[NDArray[np.int64]]:
    """The voxels triangles ``tri_i`` touch in columns ``(iu, iv)`` that their projections touch.

    ``tw`` holds the triangles with the dominant axis last; ``planes`` their plane data.
    """
    flat, d0, slope_u, slope_v, spread_uv, wmin, wmax = planes
    u, v, w = axes
    # The plane's w range over the column (all of [wmin, wmax] for degenerate triangles).
    wc = d0[tri_i] + slope_u[tri_i] * (iu + 0.5) + slope_v[tri_i] * (iv + 0.5)
    f = flat[tri_i]
    lo_t, hi_t = wmin[tri_i], wmax[tri_i]
    w_lo = np.where(f, np.clip(wc - spread_uv[tri_i], lo_t, hi_t), lo_t)
    w_hi = np.where(f, np.clip(wc + spread_uv[tri_i], lo_t, hi_t), hi_t)
    k0 = np.floor(w_lo + _EPS).astype(np.int64)
    nk = np.maximum(np.floor(w_hi - _EPS).astype(np.int64) - k0 + 1, 0)
    # One candidate in a column the triangle's projection touches: it is touched.
    one = (nk == 1) & f
    found = np.empty((3, int(one.sum())), dtype=np.int64)
    found[u], found[v], found[w] = iu[one], iv[one], k0[one]
    res = [found]
    many = np.flatnonzero(~one & (nk > 0))
    if many.size:
        nkm = nk[many]
        rep = np.repeat(many, nkm)
        kk = k0[rep] + (np.arange(rep.size) - np.repeat(np.cumsum(nkm) - nkm, nkm))
        cand = np.stack([iu[rep], iv[rep], kk], axis=1)
        hit = triangle_box_overlap(tw[tri_i[rep]], cand + 0.5, half)
        found = np.empty((3, int(hit.sum())), dtype=np.int64)
        found[[u, v, w]] = cand[hit].T
        res.append(found)
    return res


def voxelize_surface(triangles: NDArray[np.float64], resolution: float, *,
                     max_bytes: int | None = None, unique: bool = True) -> NDArray[np.int64]:
    """Every voxel the triangles touch, as unique integer indices ``(N, 3)`` (sorted).

    Args:
        triangles: ``(F, 3, 3)`` vertices [m].
        resolution: Voxel size [m].
        max_bytes: Memory budget; default the memory available now.
        unique: Sort and drop repeats (``False``: raw, with the repeats of shared edges).

    Returns:
        Voxel indices ``i = floor(x / r)`` (OctoMap keys minus 32768), lexicographically sorted.

    Raises:
        InvalidArgument: On a bad resolution or non-finite vertices.
        ResourceLimit: When the voxels would not fit in memory or in OctoMap's 16-bit keys.
    """
    r = check_resolution(resolution)
    tri = np.asarray(triangles, dtype=np.float64).reshape(-1, 3, 3)
    if tri.size == 0:
        return np.zeros((0, 3), dtype=np.int64)
    if not np.all(np.isfinite(tri)):
        raise InvalidArgument("triangles have NaN or infinite vertices")
    tri, two_sided = drop_repeated_triangles(tri)
    check_memory(estimate_voxels(tri, r), r, "the surface voxels", max_bytes)
    t = tri * (1.0 / r)  # voxel units, as octomap's coordToKey computes them
    lo_all, hi_all = np.floor(t.min(axis=(0, 1))), np.floor(t.max(axis=(0, 1)))
    if lo_all.min() < -KEY_LIMIT or hi_all.max() > KEY_LIMIT - 1:
        span = KEY_LIMIT * r
        raise ResourceLimit(
            f"the world reaches beyond ±{span:g} m, the extent OctoMap's 16-bit keys cover at "
            f"resolution {r:g} m; use a coarser --resolution or crop with --bbox"
        )
    normal = np.cross(t[:, 1] - t[:, 0], t[:, 2] - t[:, 0])
    ext = t.max(axis=1) - t.min(axis=1)
    degenerate = np.linalg.norm(normal, axis=1) <= 1e-12 * np.maximum(ext.max(axis=1), 1e-300) ** 2
    w_axis = np.where(degenerate, ext.argmin(axis=1), np.abs(normal).argmax(axis=1))
    # A face lying exactly on a voxel face goes to the voxel behind it (inside the solid).
    n_len = np.linalg.norm(normal, axis=1)
    solid_face = ~degenerate & ~two_sided
    inward = np.where(solid_face[:, None], normal / np.where(degenerate, 1.0, n_len)[:, None], 0.0)
    t = t - _INSET * inward[:, None, :]
    half = 0.5 - _EPS
    out: list[NDArray[np.int64]] = []
    for w in range(3):
        sel = np.flatnonzero(w_axis == w)
        if sel.size == 0:
            continue
        u, v = (w + 1) % 3, (w + 2) % 3
        tw = t[sel][:, :, [u, v, w]]  # permuted so that the dominant axis is last
        nw = normal[sel][:, [u, v, w]]
        v_lo = np.floor(tw[:, :, 1].min(axis=1) + _EPS).astype(np.int64)
        v_hi = np.floor(tw[:, :, 1].max(axis=1) - _EPS).astype(np.int64)
        wmin, wmax = tw[:, :, 2].min(axis=1), tw[:, :, 2].max(axis=1)
        flat = ~degenerate[sel]
        inv = np.where(flat, 1.0 / np.where(flat, nw[:, 2], 1.0), 0.0)
        slope_u, slope_v = -nw[:, 0] * inv, -nw[:, 1] * inv
        spread_uv = half * (np.abs(slope_u) + np.abs(slope_v))
        d0 = np.einsum("kj,kj->k", nw, tw[:, 0]) * inv
        planes = (flat, d0, slope_u, slope_v, spread_uv, wmin, wmax)
        n_v = np.maximum(v_hi - v_lo + 1, 0)
        chunks = _rows(v_lo, n_v)
        est = int(n_v.sum()) // _CHUNK + 1
        if est >= 4:  # a bar only for work that takes a while
            chunks = progress(chunks, desc=f"voxelizing {'xyz'[w]}-facing triangles", total=est, unit="chunk")
        for tri_r, iv_r in chunks:
            # Columns of each row: the u-extent of the triangle clipped to the row's strip.
            strip_lo = iv_r.astype(np.float64) + _EPS
            u_min, u_max = _strip_extent(tw[tri_r, :, :2], strip_lo, strip_lo + (1 - 2 * _EPS))
            hit_row = np.isfinite(u_min)  # a row the triangle only touches is empty
            iu0 = np.floor(np.where(hit_row, u_min, 0.0) + _EPS).astype(np.int64)
            iu1 = np.floor(np.where(hit_row, u_max, 0.0) - _EPS).astype(np.int64)
            n_u = np.where(hit_row, iu1 - iu0 + 1, 0)
            n_u = np.maximum(n_u, 0)
            # Axis-aligned triangles (most of a building) fill one voxel layer: no plane per column.
            aligned = (slope_u[tri_r] == 0) & (slope_v[tri_r] == 0) & flat[tri_r] & (n_u > 0)
            if aligned.any():
                ia = np.flatnonzero(aligned)
                k_row = np.floor(wmin[tri_r[ia]] + _EPS).astype(np.int64)
                out.extend(_aligned_runs(iu0[ia], n_u[ia], iv_r[ia], k_row, (u, v, w)))
                n_u = np.where(aligned, 0, n_u)
            cum = np.cumsum(n_u)
            cuts = np.searchsorted(cum, np.arange(_CHUNK, int(cum[-1]) + _CHUNK, _CHUNK), side="right")
            start = 0
            for stop in np.unique(np.append(cuts, n_u.size)):
                s = slice(start, max(int(stop), start + 1))
                start = s.stop
                if s.start >= n_u.size:
                    break
                nu_s = n_u[s]
                rep = np.repeat(np.arange(nu_s.size), nu_s)
                iu = iu0[s][rep] + (np.arange(rep.size) - np.repeat(np.cumsum(nu_s) - nu_s, nu_s))
                out.extend(_column_voxels(tw, planes, tri_r[s][rep], iu, iv_r[s][rep], (u, v, w), half))
    if not out:
        return np.zeros((0, 3), dtype=np.int64)
    keys = np.concatenate(out, axis=1).T  # (N, 3), each coordinate contiguous
    return unique_voxels(keys) if unique else keys


def drop_repeated_triangles(tri: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.bool_]]:
    """``tri`` without repeats (same three vertices in any order), and which are two-sided.

    Meshes exported from SketchUp (Willow Garage) model every face twice, once per side; the
    voxels are the same, the work would be double. A triangle present with both windings is a
    two-sided sheet, not the face of a solid (see :func:`voxelize_surface`).
    """
    f = len(tri)
    v = tri.reshape(-1, 3)
    order = np.lexsort((v[:, 2], v[:, 1], v[:, 0], np.repeat(np.arange(f), 3)))
    canon = np.ascontiguousarray(v[order].reshape(f, 9))
    perm = order.reshape(f, 3) - 3 * np.arange(f)[:, None]
    odd = ((perm[:, 0] > perm[:, 1]).astype(int) + (perm[:, 0] > perm[:, 2]) + (perm[:, 1] > perm[:, 2])) % 2
    _, first, inv = np.unique(canon.view(np.dtype((np.void, canon.dtype.itemsize * 9))).ravel(),
                              return_index=True, return_inverse=True)
    n_odd = np.bincount(inv, weights=odd, minlength=first.size)
    n_all = np.bincount(inv, minlength=first.size)
    two_sided = (n_odd > 0) & (n_odd < n_all)
    keep = np.argsort(first)
    return tri[first[keep]], two_sided[keep]


def unique_voxels(keys: NDArray[np.int64]) -> NDArray[np.int64]:
    """Sorted unique rows of voxel indices ``(N, 3)`` (packed into one int64 per row)."""
    if len(keys) == 0:
        return np.zeros((0, 3), dtype=np.int64)
    k = keys + KEY_LIMIT
    packed = (k[:, 0] << 32) | (k[:, 1] << 16) | k[:, 2]
    packed = np.sort(packed)
    keep = np.empty(packed.size, dtype=bool)
    keep[0] = True
    np.not_equal(packed[1:], packed[:-1], out=keep[1:])
    packed = packed[keep]
    res = np.empty((packed.size, 3), dtype=np.int64)
    res[:, 0] = (packed >> 32) & 0xFFFF
    res[:, 1] = (packed >> 16) & 0xFFFF
    res[:, 2] = packed & 0xFFFF
    return res - KEY_LIMIT
