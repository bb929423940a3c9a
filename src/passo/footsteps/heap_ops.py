"""Sift operations of the 4-ary heaps of the compiled footstep search (numba), and a prefetch.

A heap is a tuple of four parallel arrays ``(f, h, g, s)`` ordered lexicographically by
``(f, h, g, s)`` — the keys of :mod:`passo.footsteps.ara_star`. Both sifts move a *hole* rather
than swapping: one entry written per level, the moving entry kept in registers. Written by
hand: numba has no heap over parallel arrays with these keys.
"""

from __future__ import annotations

import numba
from llvmlite import ir
from numba import types
from numba.core import cgutils
from numba.extending import intrinsic

ARITY = 4


def _prefetch_codegen(locality: int):
    def codegen(context, builder, signature, args):
        aryty = signature.args[0]
        ary = context.make_array(aryty)(context, builder, args[0])
        ptr = cgutils.get_item_pointer(context, builder, aryty, ary, [args[1]], wraparound=False)
        i8p = ir.IntType(8).as_pointer()
        i32 = ir.IntType(32)
        fn = cgutils.get_or_insert_function(builder.module, ir.FunctionType(ir.VoidType(), [i8p, i32, i32, i32]),
                                            "llvm.prefetch.p0i8")
        builder.call(fn, [builder.bitcast(ptr, i8p), i32(0), i32(locality), i32(1)])  # read, data
        return context.get_dummy_value()
    return codegen


@intrinsic
def prefetch(typingctx, arr, idx):
    """Hint the CPU to fetch ``arr[idx]`` into the cache (LLVM's ``prefetch``; no effect on results)."""
    return types.void(arr, idx), _prefetch_codegen(3)  # high locality: into L1


@intrinsic
def prefetch_l2(typingctx, arr, idx):
    """As :func:`prefetch`, with moderate locality (into L2): for look-ups an expansion ahead,
    which would otherwise compete with the current ones for L1's fill buffers."""
    return types.void(arr, idx), _prefetch_codegen(2)


@numba.njit(cache=True, inline="always")
def key_less(f1, h1, g1, s1, f2, h2, g2, s2):
    """``(f, h, g, s)`` keys, lexicographic."""
    if f1 != f2:
        return f1 < f2
    if h1 != h2:
        return h1 < h2
    if g1 != g2:
        return g1 < g2
    return s1 < s2


@numba.njit(cache=True, inline="always")
def _less(hf, hh, hg, hs, i, j):
    return key_less(hf[i], hh[i], hg[i], hs[i], hf[j], hh[j], hg[j], hs[j])


@numba.njit(cache=True, inline="always")
def sift_down_from(heap, n, i, f, h, g, s):
    """Place ``(f, h, g, s)`` at or below the hole ``i`` of the ``n``-entry heap (children of
    the next level prefetched: in a large heap the descent is a chain of cache misses)."""
    hf, hh, hg, hs = heap
    while True:
        first = ARITY * i + 1
        if first >= n:
            break
        gc = ARITY * first + 1
        if gc < n:
            for c in range(gc, min(gc + ARITY * ARITY, n), 8):  # 8 keys per cache line
                prefetch(hf, c)
        m = first
        for c in range(first + 1, min(first + ARITY, n)):
            if _less(hf, hh, hg, hs, c, m):
                m = c
        if key_less(hf[m], hh[m], hg[m], hs[m], f, h, g, s):
            hf[i], hh[i], hg[i], hs[i] = hf[m], hh[m], hg[m], hs[m]
            i = m
        else:
            break
    hf[i], hh[i], hg[i], hs[i] = f, h, g, s


@numba.njit(cache=True, inline="always")
def sift_up(heap, i, f, h, g, s):
    """Place ``(f, h, g, s)`` at or above the hole ``i`` (a new last entry)."""
    hf, hh, hg, hs = heap
    while i > 0:
        p = (i - 1) // ARITY
        if key_less(f, h, g, s, hf[p], hh[p], hg[p], hs[p]):
            hf[i], hh[i], hg[i], hs[i] = hf[p], hh[p], hg[p], hs[p]
            i = p
        else:
            break
    hf[i], hh[i], hg[i], hs[i] = f, h, g, s
