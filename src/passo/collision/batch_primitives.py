"""Exact tests between boxes and spheres, vectorized over a batch (batch last).

Boxes are where a sphere covering is loosest: a sphere cannot cover a box's edge without
bulging past it, and the built-in robots' links are boxes a few millimetres apart when
standing. So the batched checker refines a box–box pair with the separating-axis test of
Gottschalk, Lin & Manocha ("OBBTree", 1996: 15 candidate axes: 3 + 3 face normals, 9 edge
cross products) and a box–sphere pair with the closest point of the box (clamp the centre into
the box). Both are exact, so the refinement adds no false alarm and loses no collision;
touching counts as colliding, as it does for coal.

Arrays: rotations ``(3, 3, n)``, centres ``(3, n)``, half-sides ``(3,)`` constant per box.
"""

from __future__ import annotations

import numpy as np

#: Added to |C_ij| so that near-parallel edges (a degenerate cross product) do not separate.
SAT_EPS = 1e-6


def obb_overlap(Ra: np.ndarray, ca: np.ndarray, ha: np.ndarray,
                Rb: np.ndarray, cb: np.ndarray, hb: np.ndarray) -> np.ndarray:
    """``(n,)`` True where box A and box B overlap (or touch).

    Args:
        Ra, Rb: ``(3, 3, n)`` world rotations (columns are the box axes).
        ca, cb: ``(3, n)`` world centres [m].
        ha, hb: ``(3,)`` half-sides [m].
    """
    # C = Raᵀ Rb, t = Raᵀ (cb − ca): B and the offset in A's frame
    C = np.einsum("kin,kjn->ijn", Ra, Rb)
    t = np.einsum("kin,kn->in", Ra, cb - ca)
    absC = np.abs(C) + SAT_EPS
    ha = ha.astype(C.dtype)[:, None]
    hb = hb.astype(C.dtype)[:, None]
    sep = np.zeros(C.shape[-1], dtype=bool)
    # A's face normals
    rb = np.einsum("ijn,jk->ikn", absC, hb)[:, 0]  # Σ_j |C_ij| hb_j  (3, n)
    sep |= np.any(np.abs(t) > ha + rb, axis=0)
    # B's face normals
    ra = np.einsum("ijn,ik->jkn", absC, ha)[:, 0]  # Σ_i |C_ij| ha_i  (3, n)
    tb = np.einsum("ijn,in->jn", C, t)
    sep |= np.any(np.abs(tb) > ra + hb, axis=0)
    # edge × edge: L = a_i × b_j
    for i in range(3):
        i1, i2 = (i + 1) % 3, (i + 2) % 3
        for j in range(3):
            j1, j2 = (j + 1) % 3, (j + 2) % 3
            lhs = np.abs(t[i2] * C[i1, j] - t[i1] * C[i2, j])
            rhs = (ha[i1, 0] * absC[i2, j] + ha[i2, 0] * absC[i1, j]
                   + hb[j1, 0] * absC[i, j2] + hb[j2, 0] * absC[i, j1])
            sep |= lhs > rhs
    return ~sep


def box_spheres_overlap(R: np.ndarray, c: np.ndarray, h: np.ndarray,
                        centres: np.ndarray, radii: np.ndarray) -> np.ndarray:
    """``(n,)`` True where the box meets any of the spheres.

    Args:
        R, c, h: the box (``(3, 3, n)``, ``(3, n)``, ``(3,)``).
        centres: ``(3, S, n)`` sphere centres in the world [m].
        radii: ``(S,)`` radii [m].
    """
    local = np.einsum("kin,ksn->isn", R, centres - c[:, None, :])  # (3, S, n) in the box frame
    hh = h.astype(local.dtype)[:, None, None]
    excess = np.maximum(np.abs(local) - hh, 0.0)
    d2 = (excess**2).sum(axis=0)  # (S, n)
    return np.any(d2 <= (radii.astype(local.dtype) ** 2)[:, None], axis=0)
