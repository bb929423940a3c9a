"""Rotation helpers shared by the compiled kernels (numba, inlined into their callers).

Written by hand: the kernels that use them (the numerical leg IK, the batched sphere check's
forward kinematics) run without numpy calls per joint, where pinocchio and scipy's
``Rotation`` would each cost a Python round trip.
"""

from __future__ import annotations

import numba


@numba.njit(cache=True, inline="always")
def rodrigues(ax: float, ay: float, az: float, c: float, s: float, out) -> None:  # type: ignore[no-untyped-def]
    """``out`` (3 × 3) ← the rotation by angle ``θ`` about the unit axis ``a``, from
    ``c = cos θ`` and ``s = sin θ``: ``aaᵀ + c (I − aaᵀ) + s [a]×`` (Rodrigues)."""
    t = 1.0 - c
    out[0, 0] = c + t * ax * ax
    out[0, 1] = t * ax * ay - s * az
    out[0, 2] = t * ax * az + s * ay
    out[1, 0] = t * ax * ay + s * az
    out[1, 1] = c + t * ay * ay
    out[1, 2] = t * ay * az - s * ax
    out[2, 0] = t * ax * az - s * ay
    out[2, 1] = t * ay * az + s * ax
    out[2, 2] = c + t * az * az
