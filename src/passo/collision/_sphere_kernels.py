"""Compiled inner loop of the batched sphere check: blocks of configurations, early exit.

Why compiled: the numpy path (:meth:`SphereCollisionChecker._evaluate`) works on the whole
batch at once, so it cannot stop testing a configuration once it is flagged, and each link or
pair it looks at costs a few numpy calls (microseconds each) whatever the number of rows. Here
(numba ``@njit(cache=True)``, float64) the batch is taken :data:`BLOCK` configurations at a
time:

1. forward kinematics of the block, joint by joint in pinocchio's order
   (``oMᵢ = oM_parent · Xᵢ · Mᵢ(qᵢ)``, the plan of :class:`~passo.collision.batch_fk.BatchKinematics`),
   each joint for all the block's configurations in one branch-free loop that vectorizes
   (sin/cos by :func:`_sincos`); joints that do not move within the batch once;
2. the block's link bounding-sphere centres and pair bounding-sphere overlaps, and the box
   pairs whose bounding spheres nearly always meet (``vpairs``) settled for the whole block
   (:func:`_sat_lanes`);
3. per configuration the tests in the order given (most often flagging first): a world test of
   a link is its bounding sphere against the distance field, then its spheres; a self test of a
   link pair is the two bounding spheres, then geometry against geometry — boxes exactly (the
   15 separating axes of Gottschalk, Lin & Manocha 1996), box against spheres by the box's
   closest point, spheres against spheres — and the configuration stops at its first flag (the
   answer is "may collide" either way).

With ``defer`` (the checker's ``refine_exact``), an overlap that coal must settle is not a
flag: it is written to an item list (the row, the test, the two geometries and the joint
placements) for the caller to hand to ``coal.collide``, and the row goes on; a later exact
flag (two boxes) drops its items.

Row status: 0 free, 1 flagged by spheres, 2 flagged by the geometries' own shapes (boxes),
3 items deferred to coal.
"""

from __future__ import annotations

from typing import Any

import numba as nb
import numpy as np

from passo.collision._gjk import _diff, _reduce
from passo.kinematics.rotation_kernels import rodrigues

#: Kinds of joints in the compiled plan.
REVOLUTE, CONTINUOUS, PRISMATIC, FREE, TRANSLATION, SPHERICAL, PLANAR = range(7)

#: Added to |C_ij| so that near-parallel edges do not separate (as in batch_primitives).
SAT_EPS = 1e-6

#: Configurations whose joint placements are computed together (the vectorized lanes).
BLOCK = 64

#: Floats stored per deferred item: two joint placements (R row-major, p).
ITEM_FLOATS = 24

#: :func:`pair_apart`'s answers besides 0 (nothing proved).
PROVED_APART, PROVED_OVERLAP = 1, 2


@nb.njit(cache=True, inline="always")
def _rot_mul(A: np.ndarray, B: np.ndarray, out: np.ndarray) -> None:
    for i in range(3):
        for j in range(3):
            out[i, j] = A[i, 0] * B[0, j] + A[i, 1] * B[1, j] + A[i, 2] * B[2, j]


@nb.njit(cache=True, inline="always")
def _quat(x: float, y: float, z: float, w: float, out: np.ndarray) -> None:
    n = np.sqrt(x * x + y * y + z * z + w * w)
    x, y, z, w = x / n, y / n, z / n, w / n
    out[0, 0] = 1 - 2 * (y * y + z * z)
    out[0, 1] = 2 * (x * y - z * w)
    out[0, 2] = 2 * (x * z + y * w)
    out[1, 0] = 2 * (x * y + z * w)
    out[1, 1] = 1 - 2 * (x * x + z * z)
    out[1, 2] = 2 * (y * z - x * w)
    out[2, 0] = 2 * (x * z - y * w)
    out[2, 1] = 2 * (y * z + x * w)
    out[2, 2] = 1 - 2 * (x * x + y * y)


@nb.njit(cache=True, inline="always")
def _sincos(x: float) -> tuple[float, float]:
    """``(sin x, cos x)``: Cody–Waite reduction to ``|r| ≤ π/4``, Taylor to ``r¹⁵`` / ``r¹⁶``
    (error < 1e-15 for joint angles, far inside ``EPS``), the quadrant picked without
    branches so that a loop over a block of configurations vectorizes (libm's calls do not)."""
    k = np.floor(x * 0.6366197723675814 + 0.5)
    r = (x - k * 1.5707963267341256) - k * 6.077100506506192e-11
    r2 = r * r
    s = r * (1.0 + r2 * (-1.0 / 6 + r2 * (1.0 / 120 + r2 * (-1.0 / 5040 + r2 * (
        1.0 / 362880 + r2 * (-1.0 / 39916800 + r2 * (1.0 / 6227020800
                                                    - r2 / 1307674368000.0)))))))
    c = 1.0 + r2 * (-0.5 + r2 * (1.0 / 24 + r2 * (-1.0 / 720 + r2 * (1.0 / 40320 + r2 * (
        -1.0 / 3628800 + r2 * (1.0 / 479001600 + r2 * (-1.0 / 87178291200.0
                                                       + r2 / 20922789888000.0)))))))
    m = np.int64(k) & 3
    sw = np.float64(m & 1)  # odd quadrant: sin and cos swap
    sg = np.float64(1 - (m & 2))  # third and fourth: both change sign
    return sg * (s + sw * (c - s)), sg * (c - sw * (c + s))


@nb.njit(cache=True)
def place_joint(i: int, q: np.ndarray, parent: np.ndarray, kind: np.ndarray, axis: np.ndarray,
                aligned: np.ndarray, iq: np.ndarray, MR: np.ndarray, Mp: np.ndarray,
                ident: np.ndarray, R: np.ndarray, p: np.ndarray, R0: np.ndarray,
                M: np.ndarray) -> None:
    """World placement ``R[i]``, ``p[i]`` of joint ``i`` at ``q`` from its parent's
    (``oMᵢ = oM_parent · Xᵢ · Mᵢ(qᵢ)``). ``R0``, ``M`` are 3×3 scratch."""
    pr = parent[i]
    for r in range(3):
        p[i, r] = p[pr, r] + R[pr, r, 0] * Mp[i, 0] + R[pr, r, 1] * Mp[i, 1] + R[pr, r, 2] * Mp[i, 2]
    if ident[i]:
        for r in range(3):
            for k in range(3):
                R0[r, k] = R[pr, r, k]
    else:
        for r in range(3):
            for k in range(3):
                R0[r, k] = R[pr, r, 0] * MR[i, 0, k] + R[pr, r, 1] * MR[i, 1, k] + R[pr, r, 2] * MR[i, 2, k]
    k = kind[i]
    j = iq[i]
    if k == REVOLUTE or k == CONTINUOUS or k == PLANAR:
        if k == REVOLUTE:
            s, c = _sincos(q[j])
        elif k == CONTINUOUS:
            n = np.sqrt(q[j] ** 2 + q[j + 1] ** 2)
            c, s = q[j] / n, q[j + 1] / n
        else:
            n = np.sqrt(q[j + 2] ** 2 + q[j + 3] ** 2)
            c, s = q[j + 2] / n, q[j + 3] / n
            for r in range(3):
                p[i, r] += R0[r, 0] * q[j] + R0[r, 1] * q[j + 1]
        a = aligned[i]
        if a >= 0:  # about a coordinate axis: R0·Rq(θ) mixes two columns of R0
            u, v = (a + 1) % 3, (a + 2) % 3
            sg = s if axis[i, a] > 0 else -s
            for r in range(3):
                R[i, r, a] = R0[r, a]
                R[i, r, u] = R0[r, u] * c + R0[r, v] * sg
                R[i, r, v] = R0[r, v] * c - R0[r, u] * sg
        else:  # Rodrigues: aaᵀ + c (I − aaᵀ) + s K
            rodrigues(axis[i, 0], axis[i, 1], axis[i, 2], c, s, M)
            _rot_mul(R0, M, R[i])
        return
    if k == FREE or k == TRANSLATION:
        for r in range(3):
            p[i, r] += R0[r, 0] * q[j] + R0[r, 1] * q[j + 1] + R0[r, 2] * q[j + 2]
    elif k == PRISMATIC:
        for r in range(3):
            p[i, r] += (R0[r, 0] * axis[i, 0] + R0[r, 1] * axis[i, 1] + R0[r, 2] * axis[i, 2]) * q[j]
    if k == FREE or k == SPHERICAL:
        o = j + 3 if k == FREE else j
        _quat(q[o], q[o + 1], q[o + 2], q[o + 3], M)
        _rot_mul(R0, M, R[i])
    else:
        for r in range(3):
            for kk in range(3):
                R[i, r, kk] = R0[r, kk]


@nb.njit(cache=True)
def fk_block(Qt: np.ndarray, b0: int, nb: int, joints: np.ndarray, parent: np.ndarray,
             kind: np.ndarray, axis: np.ndarray, aligned: np.ndarray, iq: np.ndarray,
             MR: np.ndarray, Mp: np.ndarray, ident: np.ndarray, RB: np.ndarray, T: np.ndarray,
             cs: np.ndarray, R0: np.ndarray, M: np.ndarray, R1: np.ndarray, p1: np.ndarray) -> None:
    """Placements ``RB (nj, 12, B)`` (R row-major, then p; lane = configuration) of
    ``joints`` (parents first) for configurations ``b0 … b0 + nb − 1`` of ``Qt (nq, N)``.

    The loops over the lanes are innermost and branch-free for the common joint (a revolute
    about a coordinate axis), so they vectorize; other kinds go lane by lane through
    :func:`place_joint`. ``T (9, B)``, ``cs (2, B)`` are scratch.
    """
    for i in joints:
        pr = parent[i]
        k = kind[i]
        j = iq[i]
        a = aligned[i]
        if (k == REVOLUTE or k == CONTINUOUS) and a >= 0:
            if ident[i]:
                for e in range(9):
                    for n in range(nb):
                        T[e, n] = RB[pr, e, n]
            else:
                for r in range(3):
                    for kk in range(3):
                        m0, m1, m2 = MR[i, 0, kk], MR[i, 1, kk], MR[i, 2, kk]
                        for n in range(nb):
                            T[3 * r + kk, n] = (RB[pr, 3 * r, n] * m0 + RB[pr, 3 * r + 1, n] * m1
                                                + RB[pr, 3 * r + 2, n] * m2)
            t0, t1, t2 = Mp[i, 0], Mp[i, 1], Mp[i, 2]
            for r in range(3):
                for n in range(nb):
                    RB[i, 9 + r, n] = (RB[pr, 9 + r, n] + RB[pr, 3 * r, n] * t0
                                       + RB[pr, 3 * r + 1, n] * t1 + RB[pr, 3 * r + 2, n] * t2)
            sg = 1.0 if axis[i, a] > 0 else -1.0
            if k == REVOLUTE:
                for n in range(nb):
                    sn, cn = _sincos(Qt[j, b0 + n])
                    cs[0, n] = sg * sn
                    cs[1, n] = cn
            else:
                for n in range(nb):
                    h = np.sqrt(Qt[j, b0 + n] ** 2 + Qt[j + 1, b0 + n] ** 2)
                    cs[0, n] = sg * Qt[j + 1, b0 + n] / h
                    cs[1, n] = Qt[j, b0 + n] / h
            u, v = (a + 1) % 3, (a + 2) % 3
            for r in range(3):
                for n in range(nb):
                    sn, cn = cs[0, n], cs[1, n]
                    RB[i, 3 * r + a, n] = T[3 * r + a, n]
                    RB[i, 3 * r + u, n] = T[3 * r + u, n] * cn + T[3 * r + v, n] * sn
                    RB[i, 3 * r + v, n] = T[3 * r + v, n] * cn - T[3 * r + u, n] * sn
            continue
        for n in range(nb):
            for e in range(9):
                R1[pr, e // 3, e % 3] = RB[pr, e, n]
            for r in range(3):
                p1[pr, r] = RB[pr, 9 + r, n]
            place_joint(i, Qt[:, b0 + n], parent, kind, axis, aligned, iq, MR, Mp, ident, R1, p1,
                        R0, M)
            for e in range(9):
                RB[i, e, n] = R1[i, e // 3, e % 3]
            for r in range(3):
                RB[i, 9 + r, n] = p1[i, r]


@nb.njit(cache=True, inline="always")
def _load(j: int, row: int, n: int, RB: np.ndarray, R: np.ndarray, p: np.ndarray,
          jstamp: np.ndarray) -> None:
    """Joint ``j``'s placement of lane ``n`` into ``R[j]``, ``p[j]`` (once a row)."""
    if jstamp[j] == row:
        return
    for r in range(3):
        for k in range(3):
            R[j, r, k] = RB[j, 3 * r + k, n]
        p[j, r] = RB[j, 9 + r, n]
    jstamp[j] = row


def forward_kinematics_py(q: np.ndarray, plan: tuple[np.ndarray, ...]) -> np.ndarray:
    """Every joint's placement ``(nj, 12)`` (R row-major, p) at ``q`` by the block kernel."""
    nj = plan[0].shape[0]
    RB = np.zeros((nj, 12, 1))
    RB[0, [0, 4, 8], 0] = 1.0
    R1, p1 = np.zeros((nj, 3, 3)), np.zeros((nj, 3))
    run: Any = fk_block_py  # numba's dispatcher hides the signature from mypy
    run(np.asarray(q, dtype=float).reshape(-1, 1).copy(), np.arange(1, nj), *plan, RB, R1, p1)
    return RB[:, :, 0]


@nb.njit(cache=True)
def fk_block_py(Qt: np.ndarray, joints: np.ndarray, parent: np.ndarray, kind: np.ndarray,
                axis: np.ndarray, aligned: np.ndarray, iq: np.ndarray, MR: np.ndarray,
                Mp: np.ndarray, ident: np.ndarray, RB: np.ndarray, R1: np.ndarray,
                p1: np.ndarray) -> None:
    B = RB.shape[2]
    fk_block(Qt, 0, B, joints, parent, kind, axis, aligned, iq, MR, Mp, ident, RB,
             np.empty((9, B)), np.empty((2, B)), np.empty((3, 3)), np.empty((3, 3)), R1, p1)


@nb.njit(cache=True, inline="always")
def _field_clear(x: float, y: float, z: float, r: float, origin: np.ndarray, cell: float,
                 shape: np.ndarray, flat: np.ndarray, outside: float, slack: float) -> bool:
    """``lower_bound(x) > r`` (:meth:`VoxelDistanceField.lower_bound`: the value at the cell
    centre ``q`` minus ``|x − q|``), without the square root where the cell's value alone
    decides (``|x − q| ≤ slack``, half a cell's diagonal)."""
    ux, uy, uz = (x - origin[0]) / cell, (y - origin[1]) / cell, (z - origin[2]) / cell
    if not (ux >= 0 and uy >= 0 and uz >= 0):
        return outside > r
    ix, iy, iz = int(ux), int(uy), int(uz)
    if ix >= shape[0] or iy >= shape[1] or iz >= shape[2]:
        return outside > r
    v = flat[(ix * shape[1] + iy) * shape[2] + iz] - r
    if v > slack:
        return True
    if v <= 0:
        return False
    ox, oy, oz = (ux - ix - 0.5) * cell, (uy - iy - 0.5) * cell, (uz - iz - 0.5) * cell
    return v * v > ox * ox + oy * oy + oz * oz


@nb.njit(cache=True, inline="always")
def _place(R: np.ndarray, p: np.ndarray, j: int, c: np.ndarray, out: np.ndarray, k: int) -> None:
    for r in range(3):
        out[k, r] = R[j, r, 0] * c[0] + R[j, r, 1] * c[1] + R[j, r, 2] * c[2] + p[j, r]


@nb.njit(cache=True, inline="always")
def _box_world(R: np.ndarray, p: np.ndarray, j: int, gR: np.ndarray, gp: np.ndarray,
               Rw: np.ndarray, cw: np.ndarray) -> None:
    _rot_mul(R[j], gR, Rw)
    for r in range(3):
        cw[r] = R[j, r, 0] * gp[0] + R[j, r, 1] * gp[1] + R[j, r, 2] * gp[2] + p[j, r]


@nb.njit(cache=True, inline="always")
def _box_pose(R: np.ndarray, p: np.ndarray, j: int, gR: np.ndarray, gp: np.ndarray,
              ident: bool) -> tuple[float, float, float, float, float, float, float, float,
                                    float, float, float, float]:
    """A box's world rotation (row-major) and centre as twelve scalars (kept in registers);
    ``ident``: the box is not rotated in its joint's frame."""
    cx = R[j, 0, 0] * gp[0] + R[j, 0, 1] * gp[1] + R[j, 0, 2] * gp[2] + p[j, 0]
    cy = R[j, 1, 0] * gp[0] + R[j, 1, 1] * gp[1] + R[j, 1, 2] * gp[2] + p[j, 1]
    cz = R[j, 2, 0] * gp[0] + R[j, 2, 1] * gp[1] + R[j, 2, 2] * gp[2] + p[j, 2]
    if ident:
        return (R[j, 0, 0], R[j, 0, 1], R[j, 0, 2], R[j, 1, 0], R[j, 1, 1], R[j, 1, 2],
                R[j, 2, 0], R[j, 2, 1], R[j, 2, 2], cx, cy, cz)
    return (R[j, 0, 0] * gR[0, 0] + R[j, 0, 1] * gR[1, 0] + R[j, 0, 2] * gR[2, 0],
            R[j, 0, 0] * gR[0, 1] + R[j, 0, 1] * gR[1, 1] + R[j, 0, 2] * gR[2, 1],
            R[j, 0, 0] * gR[0, 2] + R[j, 0, 1] * gR[1, 2] + R[j, 0, 2] * gR[2, 2],
            R[j, 1, 0] * gR[0, 0] + R[j, 1, 1] * gR[1, 0] + R[j, 1, 2] * gR[2, 0],
            R[j, 1, 0] * gR[0, 1] + R[j, 1, 1] * gR[1, 1] + R[j, 1, 2] * gR[2, 1],
            R[j, 1, 0] * gR[0, 2] + R[j, 1, 1] * gR[1, 2] + R[j, 1, 2] * gR[2, 2],
            R[j, 2, 0] * gR[0, 0] + R[j, 2, 1] * gR[1, 0] + R[j, 2, 2] * gR[2, 0],
            R[j, 2, 0] * gR[0, 1] + R[j, 2, 1] * gR[1, 1] + R[j, 2, 2] * gR[2, 1],
            R[j, 2, 0] * gR[0, 2] + R[j, 2, 1] * gR[1, 2] + R[j, 2, 2] * gR[2, 2],
            cx, cy, cz)


@nb.njit(cache=True, inline="always")
def boxes_overlap(R: np.ndarray, p: np.ndarray, ja: int, gRa: np.ndarray, gpa: np.ndarray,
                  ha: np.ndarray, ia: bool, jb: int, gRb: np.ndarray, gpb: np.ndarray,
                  hb: np.ndarray, ib: bool) -> bool:
    """Separating-axis test of two boxes (as :func:`batch_primitives.obb_overlap`: A's and
    B's face normals, then the nine edge cross products), on scalars: ``C = R_Aᵀ R_B``,
    ``t = R_Aᵀ (c_B − c_A)``."""
    a00, a01, a02, a10, a11, a12, a20, a21, a22, ax, ay, az = _box_pose(R, p, ja, gRa, gpa, ia)
    b00, b01, b02, b10, b11, b12, b20, b21, b22, bx, by, bz = _box_pose(R, p, jb, gRb, gpb, ib)
    dx, dy, dz = bx - ax, by - ay, bz - az
    t0 = a00 * dx + a10 * dy + a20 * dz
    t1 = a01 * dx + a11 * dy + a21 * dz
    t2 = a02 * dx + a12 * dy + a22 * dz
    h0, h1, h2 = ha[0], ha[1], ha[2]
    k0, k1, k2 = hb[0], hb[1], hb[2]
    c00 = a00 * b00 + a10 * b10 + a20 * b20
    c01 = a00 * b01 + a10 * b11 + a20 * b21
    c02 = a00 * b02 + a10 * b12 + a20 * b22
    e00, e01, e02 = abs(c00) + SAT_EPS, abs(c01) + SAT_EPS, abs(c02) + SAT_EPS
    if abs(t0) > h0 + e00 * k0 + e01 * k1 + e02 * k2:
        return False
    c10 = a01 * b00 + a11 * b10 + a21 * b20
    c11 = a01 * b01 + a11 * b11 + a21 * b21
    c12 = a01 * b02 + a11 * b12 + a21 * b22
    e10, e11, e12 = abs(c10) + SAT_EPS, abs(c11) + SAT_EPS, abs(c12) + SAT_EPS
    if abs(t1) > h1 + e10 * k0 + e11 * k1 + e12 * k2:
        return False
    c20 = a02 * b00 + a12 * b10 + a22 * b20
    c21 = a02 * b01 + a12 * b11 + a22 * b21
    c22 = a02 * b02 + a12 * b12 + a22 * b22
    e20, e21, e22 = abs(c20) + SAT_EPS, abs(c21) + SAT_EPS, abs(c22) + SAT_EPS
    if abs(t2) > h2 + e20 * k0 + e21 * k1 + e22 * k2:
        return False
    if abs(c00 * t0 + c10 * t1 + c20 * t2) > e00 * h0 + e10 * h1 + e20 * h2 + k0:
        return False
    if abs(c01 * t0 + c11 * t1 + c21 * t2) > e01 * h0 + e11 * h1 + e21 * h2 + k1:
        return False
    if abs(c02 * t0 + c12 * t1 + c22 * t2) > e02 * h0 + e12 * h1 + e22 * h2 + k2:
        return False
    # L = a_i × b_j: |t[i2] C[i1, j] − t[i1] C[i2, j]| against
    # ha[i1] A[i2, j] + ha[i2] A[i1, j] + hb[j1] A[i, j2] + hb[j2] A[i, j1]
    if abs(t2 * c10 - t1 * c20) > h1 * e20 + h2 * e10 + k1 * e02 + k2 * e01:
        return False
    if abs(t2 * c11 - t1 * c21) > h1 * e21 + h2 * e11 + k2 * e00 + k0 * e02:
        return False
    if abs(t2 * c12 - t1 * c22) > h1 * e22 + h2 * e12 + k0 * e01 + k1 * e00:
        return False
    if abs(t0 * c20 - t2 * c00) > h2 * e00 + h0 * e20 + k1 * e12 + k2 * e11:
        return False
    if abs(t0 * c21 - t2 * c01) > h2 * e01 + h0 * e21 + k2 * e10 + k0 * e12:
        return False
    if abs(t0 * c22 - t2 * c02) > h2 * e02 + h0 * e22 + k0 * e11 + k1 * e10:
        return False
    if abs(t1 * c00 - t0 * c10) > h0 * e10 + h1 * e00 + k1 * e22 + k2 * e21:
        return False
    if abs(t1 * c01 - t0 * c11) > h0 * e11 + h1 * e01 + k2 * e20 + k0 * e22:
        return False
    return not abs(t1 * c02 - t0 * c12) > h0 * e12 + h1 * e02 + k0 * e21 + k1 * e20


@nb.njit(cache=True)
def _sat_lanes(RB: np.ndarray, ja: int, gpa: np.ndarray, ha: np.ndarray, jb: int,
               gpb: np.ndarray, hb: np.ndarray, nb: int, out: np.ndarray) -> None:
    """:func:`boxes_overlap` of two boxes unrotated in their joints' frames, for every lane
    of the block at once (branch-free, so the loop vectorizes)."""
    h0, h1, h2, k0, k1, k2 = ha[0], ha[1], ha[2], hb[0], hb[1], hb[2]
    for n in range(nb):
        a00, a01, a02 = RB[ja, 0, n], RB[ja, 1, n], RB[ja, 2, n]
        a10, a11, a12 = RB[ja, 3, n], RB[ja, 4, n], RB[ja, 5, n]
        a20, a21, a22 = RB[ja, 6, n], RB[ja, 7, n], RB[ja, 8, n]
        b00, b01, b02 = RB[jb, 0, n], RB[jb, 1, n], RB[jb, 2, n]
        b10, b11, b12 = RB[jb, 3, n], RB[jb, 4, n], RB[jb, 5, n]
        b20, b21, b22 = RB[jb, 6, n], RB[jb, 7, n], RB[jb, 8, n]
        dx = (b00 * gpb[0] + b01 * gpb[1] + b02 * gpb[2] + RB[jb, 9, n]
              - a00 * gpa[0] - a01 * gpa[1] - a02 * gpa[2] - RB[ja, 9, n])
        dy = (b10 * gpb[0] + b11 * gpb[1] + b12 * gpb[2] + RB[jb, 10, n]
              - a10 * gpa[0] - a11 * gpa[1] - a12 * gpa[2] - RB[ja, 10, n])
        dz = (b20 * gpb[0] + b21 * gpb[1] + b22 * gpb[2] + RB[jb, 11, n]
              - a20 * gpa[0] - a21 * gpa[1] - a22 * gpa[2] - RB[ja, 11, n])
        t0 = a00 * dx + a10 * dy + a20 * dz
        t1 = a01 * dx + a11 * dy + a21 * dz
        t2 = a02 * dx + a12 * dy + a22 * dz
        c00 = a00 * b00 + a10 * b10 + a20 * b20
        c01 = a00 * b01 + a10 * b11 + a20 * b21
        c02 = a00 * b02 + a10 * b12 + a20 * b22
        c10 = a01 * b00 + a11 * b10 + a21 * b20
        c11 = a01 * b01 + a11 * b11 + a21 * b21
        c12 = a01 * b02 + a11 * b12 + a21 * b22
        c20 = a02 * b00 + a12 * b10 + a22 * b20
        c21 = a02 * b01 + a12 * b11 + a22 * b21
        c22 = a02 * b02 + a12 * b12 + a22 * b22
        e00, e01, e02 = abs(c00) + SAT_EPS, abs(c01) + SAT_EPS, abs(c02) + SAT_EPS
        e10, e11, e12 = abs(c10) + SAT_EPS, abs(c11) + SAT_EPS, abs(c12) + SAT_EPS
        e20, e21, e22 = abs(c20) + SAT_EPS, abs(c21) + SAT_EPS, abs(c22) + SAT_EPS
        sep = ((abs(t0) > h0 + e00 * k0 + e01 * k1 + e02 * k2)
               | (abs(t1) > h1 + e10 * k0 + e11 * k1 + e12 * k2)
               | (abs(t2) > h2 + e20 * k0 + e21 * k1 + e22 * k2)
               | (abs(c00 * t0 + c10 * t1 + c20 * t2) > e00 * h0 + e10 * h1 + e20 * h2 + k0)
               | (abs(c01 * t0 + c11 * t1 + c21 * t2) > e01 * h0 + e11 * h1 + e21 * h2 + k1)
               | (abs(c02 * t0 + c12 * t1 + c22 * t2) > e02 * h0 + e12 * h1 + e22 * h2 + k2)
               | (abs(t2 * c10 - t1 * c20) > h1 * e20 + h2 * e10 + k1 * e02 + k2 * e01)
               | (abs(t2 * c11 - t1 * c21) > h1 * e21 + h2 * e11 + k2 * e00 + k0 * e02)
               | (abs(t2 * c12 - t1 * c22) > h1 * e22 + h2 * e12 + k0 * e01 + k1 * e00)
               | (abs(t0 * c20 - t2 * c00) > h2 * e00 + h0 * e20 + k1 * e12 + k2 * e11)
               | (abs(t0 * c21 - t2 * c01) > h2 * e01 + h0 * e21 + k2 * e10 + k0 * e12)
               | (abs(t0 * c22 - t2 * c02) > h2 * e02 + h0 * e22 + k0 * e11 + k1 * e10)
               | (abs(t1 * c00 - t0 * c10) > h0 * e10 + h1 * e00 + k1 * e22 + k2 * e21)
               | (abs(t1 * c01 - t0 * c11) > h0 * e11 + h1 * e01 + k2 * e20 + k0 * e22)
               | (abs(t1 * c02 - t0 * c12) > h0 * e12 + h1 * e02 + k0 * e21 + k1 * e20))
        out[n] = not sep


@nb.njit(cache=True)
def check_rows(Q: np.ndarray, row0: int,
               parent: np.ndarray, kind: np.ndarray, axis: np.ndarray, aligned: np.ndarray,
               iq: np.ndarray, MR: np.ndarray, Mp: np.ndarray, ident: np.ndarray,
               joints_all: np.ndarray, joints_moving: np.ndarray,
               lj: np.ndarray, lbc: np.ndarray, lbr: np.ndarray, ls0: np.ndarray, ls1: np.ndarray,
               lg0: np.ndarray, lg1: np.ndarray, sc: np.ndarray, sr: np.ndarray,
               gbox: np.ndarray, gs0: np.ndarray, gs1: np.ndarray, gR: np.ndarray,
               gp: np.ndarray, gh: np.ndarray, gid: np.ndarray, gbc: np.ndarray, gbr: np.ndarray,
               pa: np.ndarray, pb: np.ndarray,
               pr2: np.ndarray, origin: np.ndarray, cell: float, shape: np.ndarray, flat: np.ndarray,
               outside: float, slack: float, defer_world: bool, defer_pairs: bool,
               order: np.ndarray,
               status: np.ndarray, flag: np.ndarray, items_i: np.ndarray, items_f: np.ndarray,
               row_items: int, every: bool, hits: np.ndarray,
               vpairs: np.ndarray) -> tuple[int, int]:
    """Test configurations ``row0 …`` (rows of ``Q (N, nq)``); see the module doc.

    Joint placements come by blocks of :data:`BLOCK` configurations (:func:`fk_block`): every
    joint for the first block, then only ``joints_moving`` (the others are the same in the
    whole batch). Tests ``t < L`` are the world test of link ``t``; ``t ≥ L`` the self test of
    pair ``t − L``. ``status``/``flag`` (the flagging test, −1) are written per row; deferred
    items go to ``items_i (cap, 4)`` = (row, test, geometry a, geometry b; −1 for the world)
    and ``items_f (cap, 24)``. Stops before a row that might not fit in the item buffer.
    With ``every``, a flag does not stop the row: every flagging test is marked in
    ``hits (N, L + P)`` (to learn the order; pass the ``defer`` flags False then).
    ``vpairs``: pairs of two single, unrotated boxes settled for a whole block at once
    (:func:`_sat_lanes`) — those whose bounding spheres nearly always overlap.

    Returns:
        ``(next row, number of items)``.
    """
    N, nq = Q.shape
    nj = parent.shape[0]
    L = lj.shape[0]
    B = BLOCK
    RB = np.zeros((nj, 12, B))
    for n in range(B):
        RB[0, 0, n] = RB[0, 4, n] = RB[0, 8, n] = 1.0
    T = np.empty((9, B))
    cs = np.empty((2, B))
    Qb = np.empty((nq, B))
    BC = np.empty((L, 3, B))  # link bounding-sphere centres, per lane
    P = pa.shape[0]
    OV = np.empty((P, B), dtype=np.bool_)  # pair bounding spheres overlap, per lane
    VS = np.empty((max(1, vpairs.shape[0]), B), dtype=np.bool_)  # their boxes overlap
    vslot = np.full(P, -1, dtype=np.int64)
    for v in range(vpairs.shape[0]):
        vslot[vpairs[v]] = v
    R = np.zeros((nj, 3, 3))
    p = np.zeros((nj, 3))
    R1 = np.zeros((nj, 3, 3))
    p1 = np.zeros((nj, 3))
    R0 = np.empty((3, 3))
    M = np.empty((3, 3))
    X = np.empty((sc.shape[0], 3))
    stamp = np.full(L, -1, dtype=np.int64)
    jstamp = np.full(nj, -1, dtype=np.int64)
    Rw = np.empty((3, 3))
    cw = np.empty(3)
    n_items = 0
    for b0 in range(row0, N, B):
        nb = min(B, N - b0)
        for n in range(nb):  # the block transposed: lanes contiguous
            for k in range(nq):
                Qb[k, n] = Q[b0 + n, k]
        fk_block(Qb, 0, nb, joints_all if b0 == row0 else joints_moving, parent, kind, axis,
                 aligned, iq, MR, Mp, ident, RB, T, cs, R0, M, R1, p1)
        for li in range(L):
            j = lj[li]
            c0, c1, c2 = lbc[li, 0], lbc[li, 1], lbc[li, 2]
            for r in range(3):
                for n in range(nb):
                    BC[li, r, n] = (RB[j, 3 * r, n] * c0 + RB[j, 3 * r + 1, n] * c1
                                    + RB[j, 3 * r + 2, n] * c2 + RB[j, 9 + r, n])
        for k in range(P):  # bounding spheres of every pair, every lane
            a, b, lim = pa[k], pb[k], pr2[k]
            for n in range(nb):
                OV[k, n] = ((BC[a, 0, n] - BC[b, 0, n]) ** 2 + (BC[a, 1, n] - BC[b, 1, n]) ** 2
                            + (BC[a, 2, n] - BC[b, 2, n]) ** 2) < lim
        for v in range(vpairs.shape[0]):  # the box pairs whose bounding spheres always meet
            k = vpairs[v]
            ga, gb_ = lg0[pa[k]], lg0[pb[k]]
            _sat_lanes(RB, lj[pa[k]], gp[ga], gh[ga], lj[pb[k]], gp[gb_], gh[gb_], nb, VS[v])
        row, n_items = _test_block(b0, nb, order, L, RB, BC, OV, VS, vslot, R, p, X, stamp, jstamp, lj, lbr, ls0,
                                   ls1, lg0, lg1, sc, sr, gbox, gs0, gs1, gR, gp, gh, gid, gbc, gbr, pa, pb,
                                   pr2, origin, cell, shape, flat, outside, slack, defer_world,
                                   defer_pairs, status, flag, items_i, items_f, n_items,
                                   row_items, Rw, cw, every, hits)
        if row < b0 + nb:
            return row, n_items
    return N, n_items


@nb.njit(cache=True)
def _test_block(b0: int, nb: int, order: np.ndarray, L: int, RB: np.ndarray, BC: np.ndarray,
                OV: np.ndarray, VS: np.ndarray, vslot: np.ndarray, R: np.ndarray, p: np.ndarray, X: np.ndarray, stamp: np.ndarray,
                jstamp: np.ndarray, lj: np.ndarray, lbr: np.ndarray, ls0: np.ndarray,
                ls1: np.ndarray, lg0: np.ndarray, lg1: np.ndarray, sc: np.ndarray, sr: np.ndarray,
                gbox: np.ndarray, gs0: np.ndarray, gs1: np.ndarray, gR: np.ndarray,
                gp: np.ndarray, gh: np.ndarray, gid: np.ndarray, gbc: np.ndarray, gbr: np.ndarray,
               pa: np.ndarray, pb: np.ndarray,
                pr2: np.ndarray, origin: np.ndarray, cell: float, shape: np.ndarray, flat: np.ndarray,
                outside: float, slack: float, defer_world: bool, defer_pairs: bool,
                status: np.ndarray,
                flag: np.ndarray, items_i: np.ndarray, items_f: np.ndarray, n_items: int,
                row_items: int, Rw: np.ndarray, cw: np.ndarray, every: bool,
                hits: np.ndarray) -> tuple[int, int]:
    """The tests of one block's configurations (lanes ``0 … nb − 1``), each in ``order`` until
    its first flag; ``(next row, items)``. One call a block (a call passes ~50 arrays)."""
    cap = items_i.shape[0]
    GB = np.empty((2, 3))
    for n in range(nb):
        row = b0 + n
        if n_items + row_items > cap:
            return row, n_items
        st = 0
        fl = -1
        start = n_items
        for t in order:
            if t < L:
                if _field_clear(BC[t, 0, n], BC[t, 1, n], BC[t, 2, n], lbr[t], origin, cell,
                                shape, flat, outside, slack):
                    continue
                j = lj[t]
                _load(j, row, n, RB, R, p, jstamp)
                if stamp[t] != row:
                    for s in range(ls0[t], ls1[t]):
                        _place(R, p, j, sc[s], X, s)
                    stamp[t] = row
                near = False
                for s in range(ls0[t], ls1[t]):
                    if not _field_clear(X[s, 0], X[s, 1], X[s, 2], sr[s], origin, cell, shape,
                                        flat, outside, slack):
                        near = True
                        break
                if not near:
                    continue
                if defer_world:
                    items_i[n_items, 0], items_i[n_items, 1] = row, t
                    items_i[n_items, 2], items_i[n_items, 3] = -1, -1
                    for r in range(3):
                        for k in range(3):
                            items_f[n_items, 3 * r + k] = R[j, r, k]
                        items_f[n_items, 9 + r] = p[j, r]
                    n_items += 1
                    st = 3
                    continue
                st, fl = 1, t
                if every:
                    hits[row, t] = True
                    continue
                break
            k = t - L
            a, b = pa[k], pb[k]
            if not OV[k, n]:
                continue
            v = vslot[k]
            if v >= 0:  # settled for the whole block
                if not VS[v, n]:
                    continue
                st, fl = 2, t
                if every:
                    hits[row, t] = True
                    continue
                break
            ja, jb = lj[a], lj[b]
            _load(ja, row, n, RB, R, p, jstamp)
            _load(jb, row, n, RB, R, p, jstamp)
            own = 0  # 1 covering spheres overlap, 2 shapes overlap
            for ga in range(lg0[a], lg1[a]):
                for gb_ in range(lg0[b], lg1[b]):
                    ov = False
                    if gbox[ga] and gbox[gb_]:
                        if boxes_overlap(R, p, ja, gR[ga], gp[ga], gh[ga], gid[ga], jb, gR[gb_],
                                         gp[gb_], gh[gb_], gid[gb_]):
                            own = 2
                            break
                        continue
                    # the two geometries' bounding spheres (around their covering spheres)
                    _place(R, p, ja, gbc[ga], GB, 0)
                    _place(R, p, jb, gbc[gb_], GB, 1)
                    lim = gbr[ga] + gbr[gb_]
                    if ((GB[0, 0] - GB[1, 0]) ** 2 + (GB[0, 1] - GB[1, 1]) ** 2
                            + (GB[0, 2] - GB[1, 2]) ** 2) >= lim * lim:
                        continue
                    if gbox[ga] or gbox[gb_]:
                        gx, gs, jx, js, ls = (ga, gb_, ja, jb, b) if gbox[ga] else (gb_, ga, jb, ja, a)
                        _box_world(R, p, jx, gR[gx], gp[gx], Rw, cw)
                        if stamp[ls] != row:
                            for s in range(ls0[ls], ls1[ls]):
                                _place(R, p, js, sc[s], X, s)
                            stamp[ls] = row
                        h = gh[gx]
                        for s in range(gs0[gs], gs1[gs]):
                            e2 = 0.0
                            for r in range(3):
                                loc = (Rw[0, r] * (X[s, 0] - cw[0]) + Rw[1, r] * (X[s, 1] - cw[1])
                                       + Rw[2, r] * (X[s, 2] - cw[2]))
                                ex = abs(loc) - h[r]
                                if ex > 0:
                                    e2 += ex * ex
                            if e2 <= sr[s] * sr[s]:
                                ov = True
                                break
                    else:
                        for ls, js in ((a, ja), (b, jb)):
                            if stamp[ls] != row:
                                for s in range(ls0[ls], ls1[ls]):
                                    _place(R, p, js, sc[s], X, s)
                                stamp[ls] = row
                        rb = gbr[gb_]
                        for s in range(gs0[ga], gs1[ga]):
                            lim = sr[s] + rb  # sphere s against gb's bounding sphere first
                            if ((X[s, 0] - GB[1, 0]) ** 2 + (X[s, 1] - GB[1, 1]) ** 2
                                    + (X[s, 2] - GB[1, 2]) ** 2) >= lim * lim:
                                continue
                            for u in range(gs0[gb_], gs1[gb_]):
                                lim = sr[s] + sr[u]
                                if ((X[s, 0] - X[u, 0]) ** 2 + (X[s, 1] - X[u, 1]) ** 2
                                        + (X[s, 2] - X[u, 2]) ** 2) < lim * lim:
                                    ov = True
                                    break
                            if ov:
                                break
                    if not ov:
                        continue
                    if defer_pairs:
                        items_i[n_items, 0], items_i[n_items, 1] = row, t
                        items_i[n_items, 2], items_i[n_items, 3] = ga, gb_
                        for r in range(3):
                            for kk in range(3):
                                items_f[n_items, 3 * r + kk] = R[ja, r, kk]
                                items_f[n_items, 12 + 3 * r + kk] = R[jb, r, kk]
                            items_f[n_items, 9 + r] = p[ja, r]
                            items_f[n_items, 21 + r] = p[jb, r]
                        n_items += 1
                        st = 3
                        continue
                    own = 1
                    break
                if own:
                    break
            if own:
                st, fl = own, t
                if every:
                    hits[row, t] = True
                    continue
                break
        if st == 1 or st == 2:
            n_items = start
        status[row] = st
        flag[row] = fl
    return b0 + nb, n_items




@nb.njit(cache=True)
def scan_batch(Q: np.ndarray) -> tuple[bool, np.ndarray]:
    """``(all finite, (nq,) column differs from row 0 somewhere)`` of ``Q (N, nq)``, one pass."""
    N, nq = Q.shape
    varies = np.zeros(nq, dtype=np.bool_)
    finite = True
    for i in range(N):
        for k in range(nq):
            x = Q[i, k]
            if not np.isfinite(x):
                finite = False
            if x != Q[0, k]:
                varies[k] = True
    return finite, varies


@nb.njit(cache=True)
def sincos_py(x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """:func:`_sincos` of an array (for tests)."""
    s, c = np.empty_like(x), np.empty_like(x)
    for i in range(x.shape[0]):
        s[i], c[i] = _sincos(x[i])
    return s, c


@nb.njit(cache=True)
def sat_lanes_py(RB: np.ndarray, ja: int, gpa: np.ndarray, ha: np.ndarray, jb: int,
                 gpb: np.ndarray, hb: np.ndarray, out: np.ndarray) -> None:
    """:func:`_sat_lanes` over all lanes of ``RB`` (for tests)."""
    _sat_lanes(RB, ja, gpa, ha, jb, gpb, hb, RB.shape[2], out)


@nb.njit(cache=True, inline="always")
def pose_geometry(items_f: np.ndarray, k: int, o: int, g: int, gR: np.ndarray, gp: np.ndarray,
                   Rs: np.ndarray, ps: np.ndarray) -> None:
    """``Rs[g], ps[g]``: geometry ``g`` placed by the joint placement at ``items_f[k, o:]``."""
    for r in range(3):
        for c in range(3):
            Rs[g, r, c] = (items_f[k, o + 3 * r] * gR[g, 0, c]
                           + items_f[k, o + 3 * r + 1] * gR[g, 1, c]
                           + items_f[k, o + 3 * r + 2] * gR[g, 2, c])
        ps[g, r] = (items_f[k, o + 9 + r] + items_f[k, o + 3 * r] * gp[g, 0]
                    + items_f[k, o + 3 * r + 1] * gp[g, 1]
                    + items_f[k, o + 3 * r + 2] * gp[g, 2])


@nb.njit(cache=True, inline="always")
def _climb(V: np.ndarray, aoff: np.ndarray, adj: np.ndarray, R: np.ndarray, g: int, k: int,
           d0: float, d1: float, d2: float) -> int:
    """The vertex of polytope ``g`` farthest along the world direction ``d``, by hill climbing
    from vertex ``k`` over the hull's edges (``adj[aoff[g, v, 0]:aoff[g, v, 1]]``: the
    neighbours of vertex ``v``): on a convex polytope a vertex no neighbour of which lies
    farther is the farthest — a few steps instead of a scan of every vertex."""
    l0 = R[g, 0, 0] * d0 + R[g, 1, 0] * d1 + R[g, 2, 0] * d2
    l1 = R[g, 0, 1] * d0 + R[g, 1, 1] * d1 + R[g, 2, 1] * d2
    l2 = R[g, 0, 2] * d0 + R[g, 1, 2] * d1 + R[g, 2, 2] * d2
    best = V[g, k, 0] * l0 + V[g, k, 1] * l1 + V[g, k, 2] * l2
    while True:
        nxt = k
        for e in range(aoff[g, k, 0], aoff[g, k, 1]):
            u = adj[e]
            s = V[g, u, 0] * l0 + V[g, u, 1] * l1 + V[g, u, 2] * l2
            if s > best:
                best, nxt = s, u
        if nxt == k:
            return k
        k = nxt


@nb.njit(cache=True)
def gjk_apart(V: np.ndarray, aoff: np.ndarray, adj: np.ndarray, R: np.ndarray,
              p: np.ndarray, i: int, j: int, tol: float, IA: np.ndarray, IB: np.ndarray,
              ns: int, W: np.ndarray) -> tuple[bool, int]:
    """Polytopes ``i`` and ``j`` (posed by ``R, p``) proved more than ``tol`` apart:
    ``(apart, simplex size)``. GJK (Gilbert, Johnson & Keerthi 1988) towards the origin of
    ``A − B`` with :func:`passo.collision._gjk._reduce` for the closest point of the simplex
    and :func:`_climb` for the support points; it proves only *apart* — a slab wider than
    ``tol``, ``v̂·w > tol`` for the support point ``w`` along ``−v`` — and gives up (False)
    when the simplex holds the origin, converges or stalls. Warm-started from the ``ns``
    vertex-index pairs ``IA, IB`` (the last simplex of the pair), which it leaves behind."""
    if ns == 0:  # any point of A − B starts it: the first vertex of each
        IA[0], IB[0], ns = 0, 0, 1
    for k in range(ns):
        W[k, 0], W[k, 1], W[k, 2] = _diff(V, R, p, i, j, IA[k], IB[k])
    ns, _, v0, v1, v2 = _reduce(W, IA, IB, ns)
    for _ in range(64):
        if ns == 4:
            return False, ns  # the origin inside: they overlap
        vv = v0 * v0 + v1 * v1 + v2 * v2
        if not vv > 1e-28:
            return False, ns
        ia = _climb(V, aoff, adj, R, i, IA[0], -v0, -v1, -v2)
        ib = _climb(V, aoff, adj, R, j, IB[0], v0, v1, v2)
        w0, w1, w2 = _diff(V, R, p, i, j, ia, ib)
        vw = v0 * w0 + v1 * w1 + v2 * w2
        if vw > tol * np.sqrt(vv):
            return True, ns
        if vv - vw <= 1e-12 * vv:
            return False, ns  # converged within tol
        for k in range(ns):
            if IA[k] == ia and IB[k] == ib:
                return False, ns  # no progress
        W[ns, 0], W[ns, 1], W[ns, 2] = w0, w1, w2
        IA[ns], IB[ns] = ia, ib
        ns, _, v0, v1, v2 = _reduce(W, IA, IB, ns + 1)
    return False, ns


@nb.njit(cache=True)
def _world_apart(items_f: np.ndarray, k: int, g: int, V: np.ndarray, nV: np.ndarray,
                 gR: np.ndarray, gp: np.ndarray, tol: float, Rs: np.ndarray, ps: np.ndarray,
                 hc: np.ndarray, hr: np.ndarray, cgrid: np.ndarray, corigin: np.ndarray,
                 cedge: float, clo: np.ndarray, chi: np.ndarray, W: np.ndarray,
                 aoff: np.ndarray, adj: np.ndarray, IA: np.ndarray, IB: np.ndarray) -> bool:
    """Geometry ``g`` (placed by item ``k``) is proved more than ``tol`` from every world
    chunk (the boxes ``clo, chi`` around the occupied voxels of a chunk, looked up in the
    grid ``cgrid`` of edge ``cedge`` from ``corigin``): GJK against each chunk box its
    bounding sphere ``(hc[g], hr[g])`` comes within ``tol`` of. The world slot is row ``G − 1``
    of ``V`` (a box's 8 corners about its centre)."""
    pose_geometry(items_f, k, 0, g, gR, gp, Rs, ps)
    w = V.shape[0] - 1
    c = np.empty(3)
    for r in range(3):
        c[r] = Rs[g, r, 0] * hc[g, 0] + Rs[g, r, 1] * hc[g, 1] + Rs[g, r, 2] * hc[g, 2] + ps[g, r]
    reach = hr[g] + tol
    i0 = np.empty(3, dtype=np.int64)
    i1 = np.empty(3, dtype=np.int64)
    for r in range(3):  # one cell more each way: a chunk's box pokes out of its cell
        i0[r] = max(0, int(np.floor((c[r] - reach - corigin[r]) / cedge)) - 1)
        i1[r] = min(cgrid.shape[r] - 1, int(np.floor((c[r] + reach - corigin[r]) / cedge)) + 1)
        if i1[r] < i0[r]:
            return True  # no chunk near: the whole world is farther
    # the polytope's box in the world frame (one pass over its vertices): a chunk box more
    # than tol from it along an axis is more than tol from the polytope
    lo = np.full(3, np.inf)
    hi = np.full(3, -np.inf)
    for v in range(nV[g]):
        for r in range(3):
            x = Rs[g, r, 0] * V[g, v, 0] + Rs[g, r, 1] * V[g, v, 1] + Rs[g, r, 2] * V[g, v, 2]
            lo[r] = min(lo[r], x)
            hi[r] = max(hi[r], x)
    for r in range(3):
        lo[r] += ps[g, r] - tol
        hi[r] += ps[g, r] + tol
    for ix in range(i0[0], i1[0] + 1):
        for iy in range(i0[1], i1[1] + 1):
            for iz in range(i0[2], i1[2] + 1):
                q = cgrid[ix, iy, iz]
                if q < 0:
                    continue
                e2 = 0.0
                for r in range(3):
                    d = max(clo[q, r] - c[r], 0.0, c[r] - chi[q, r])
                    e2 += d * d
                if e2 > reach * reach:
                    continue
                if (clo[q, 0] > hi[0] or chi[q, 0] < lo[0] or clo[q, 1] > hi[1]
                        or chi[q, 1] < lo[1] or clo[q, 2] > hi[2] or chi[q, 2] < lo[2]):
                    continue
                for r in range(3):
                    ps[w, r] = 0.5 * (clo[q, r] + chi[q, r])
                    h = 0.5 * (chi[q, r] - clo[q, r])
                    for v in range(8):
                        V[w, v, r] = h if (v >> r) & 1 else -h
                apart, _ = gjk_apart(V, aoff, adj, Rs, ps, g, w, tol, IA, IB, 0, W)
                if not apart:
                    return False
    return True


@nb.njit(cache=True)
def hulls_apart(items_i: np.ndarray, items_f: np.ndarray, n: int, V: np.ndarray,
                nV: np.ndarray, gR: np.ndarray, gp: np.ndarray, tol: float, Rs: np.ndarray,
                ps: np.ndarray, keep: np.ndarray, lg0: np.ndarray, lg1: np.ndarray,
                hc: np.ndarray, hr: np.ndarray, cgrid: np.ndarray, corigin: np.ndarray,
                cedge: float, clo: np.ndarray, chi: np.ndarray, warm: np.ndarray,
                warm_n: np.ndarray, VC: np.ndarray, nVC: np.ndarray, occ: np.ndarray,
                oorigin: np.ndarray, ocell: float, status: np.ndarray,
                flag: np.ndarray, aoff: np.ndarray, adj: np.ndarray, near: float,
                convex: np.ndarray, nPV: np.ndarray, TR: np.ndarray, TC: np.ndarray,
                TRad: np.ndarray, nT: np.ndarray) -> int:
    """Drop the deferred items whose geometries are proved apart by more than ``tol`` [m]:
    GJK (:func:`gjk_apart`, supports climbing the hull's edges ``aoff, adj``) on vertex sets
    ``V (G + 1, m, 3)`` (``nV[g]``
    vertices of geometry ``g`` in its own frame, 0 when it has none: a shape that is not a
    polytope) that contain the geometries (a mesh's convex hull, a box's corners), and for a
    world item on the boxes around the world's chunks of occupied voxels
    (:func:`_world_apart`; an empty ``cgrid`` keeps every world item). A geometry lies inside
    its polytope, so a slab wider than ``tol`` between the polytopes keeps the geometries more
    than ``tol`` apart: coal with that security margin would find them free. ``keep[k]`` is
    0 for the items proved apart; ``Rs, ps (G + 1, 3, 3), (G + 1, 3)`` are scratch poses
    (``Rs[G]`` the identity); ``warm, warm_n``: the pairs' last simplices
    (:func:`pair_apart`). A world item not proved apart is proved colliding when a surface
    point lies in an occupied voxel or less than ``near`` from one (:func:`_in_voxel`;
    ``near`` just under coal's security margin), and a self-pair item when both geometries
    are ``convex`` (a box, or a mesh whose triangles tile its hull) and GJK finds them
    overlapping with neither inside the other (their surfaces then cross, which coal's
    triangle tests find), or a vertex of one mesh nearer than ``near`` to a triangle of the
    other (:func:`vertex_near_triangle`; ``nPV, TR, TC, TRad, nT``: :func:`~passo.collision.
    compiled_sphere_check.mesh_triangles`): the row's ``status`` is then 2 (its
    ``flag`` the item's test) and its other items are not for coal; the ``status`` of the other
    rows with items is 0 until coal finds one. Returns the number of items for coal
    (``keep[k]`` 1; 0 for the others)."""
    W = np.empty((4, 3))
    IA = np.zeros(4, dtype=np.int64)
    IB = np.zeros(4, dtype=np.int64)
    kept = 0
    dead = -1  # a row found colliding: its other items are not asked
    last = -1
    for k in range(n):
        ga, gb = items_i[k, 2], items_i[k, 3]
        keep[k] = 1
        if items_i[k, 0] != last:
            last = items_i[k, 0]
            status[last] = 0
        if items_i[k, 0] == dead:
            keep[k] = 0
            continue
        if ga < 0:
            if cgrid.size == 0:
                kept += 1
                continue
            t = items_i[k, 1]
            apart = True
            for g in range(lg0[t], lg1[t]):
                if nV[g] == 0 or not _world_apart(items_f, k, g, V, nV, gR, gp, tol, Rs, ps,
                                                  hc, hr, cgrid, corigin, cedge, clo, chi,
                                                  W, aoff, adj, IA, IB):
                    apart = False
                    break
            if apart:
                keep[k] = 0
            elif _in_voxel(items_f, k, lg0[t], lg1[t], gR, gp, Rs, ps, VC, nVC, occ, oorigin,
                           ocell, near):
                keep[k] = 0
                dead = items_i[k, 0]
                status[dead] = 2
                flag[dead] = items_i[k, 1]
            else:
                kept += 1
            continue
        if nV[ga] == 0 or nV[gb] == 0:
            kept += 1
            continue
        pose_geometry(items_f, k, 0, ga, gR, gp, Rs, ps)
        pose_geometry(items_f, k, 12, gb, gR, gp, Rs, ps)
        st = pair_apart(V, aoff, adj, Rs, ps, ga, gb, tol, hc, hr, warm, warm_n, IA, IB, W)
        if st == PROVED_APART:
            keep[k] = 0
        elif ((st == PROVED_OVERLAP and convex[ga] and convex[gb]
               and _sticks_out(V, nV, Rs, ps, ga, gb, hc, hr)
               and _sticks_out(V, nV, Rs, ps, gb, ga, hc, hr))
              or vertex_near_triangle(ga, gb, Rs, ps, V, nPV, TR, TC, TRad, nT, hc, hr, near)
              or vertex_near_triangle(gb, ga, Rs, ps, V, nPV, TR, TC, TRad, nT, hc, hr, near)):
            # two convex solids that overlap, neither inside the other: their surfaces cross
            keep[k] = 0
            dead = items_i[k, 0]
            status[dead] = 2
            flag[dead] = items_i[k, 1]
        else:
            kept += 1
    return kept


@nb.njit(cache=True)
def _in_voxel(items_f: np.ndarray, k: int, g0: int, g1: int, gR: np.ndarray, gp: np.ndarray,
              Rs: np.ndarray, ps: np.ndarray, VC: np.ndarray, nVC: np.ndarray, occ: np.ndarray,
              oorigin: np.ndarray, ocell: float, near: float) -> bool:
    """A point of the surface of one of geometries ``g0 … g1 − 1`` (``VC[g, :nVC[g]]``: mesh
    vertices that belong to a triangle, a box's corners) lies in an occupied voxel (the grid
    ``occ`` of cells ``ocell`` from ``oorigin``) or less than ``near`` from one (the voxel
    cell's neighbours on its near side, by the exact point–box distance): then a triangle or
    face of the geometry comes within ``near`` of that voxel's box, which coal's test of the
    geometry against the octree with a security margin above ``near`` finds."""
    if occ.size == 0:
        return False
    idx = np.empty(3, dtype=np.int64)
    side = np.empty(3, dtype=np.int64)
    gap = np.empty(3)
    n2 = near * near
    for g in range(g0, g1):
        if nVC[g] == 0:
            continue
        pose_geometry(items_f, k, 0, g, gR, gp, Rs, ps)
        for v in range(nVC[g]):
            inside = True
            for r in range(3):
                x = (Rs[g, r, 0] * VC[g, v, 0] + Rs[g, r, 1] * VC[g, v, 1]
                     + Rs[g, r, 2] * VC[g, v, 2] + ps[g, r])
                u = (x - oorigin[r]) / ocell
                f = np.floor(u)
                if f < 0 or f >= occ.shape[r]:
                    inside = False
                    break
                idx[r] = int(f)
                w = u - f  # where in the cell, 0 … 1
                side[r] = -1 if w < 0.5 else 1
                gap[r] = (w if w < 0.5 else 1.0 - w) * ocell
            if not inside:
                continue
            if occ[idx[0], idx[1], idx[2]]:
                return True
            for m in range(1, 8):  # the near-side neighbours: faces, edges, the corner
                d2 = 0.0
                ok = True
                for r in range(3):
                    if (m >> r) & 1:
                        d2 += gap[r] * gap[r]
                        j = idx[r] + side[r]
                        if j < 0 or j >= occ.shape[r]:
                            ok = False
                if not ok or d2 >= n2:
                    continue
                a = idx[0] + (side[0] if m & 1 else 0)
                b = idx[1] + (side[1] if m & 2 else 0)
                c = idx[2] + (side[2] if m & 4 else 0)
                if occ[a, b, c]:
                    return True
    return False


@nb.njit(cache=True)
def pair_apart(V: np.ndarray, aoff: np.ndarray, adj: np.ndarray, Rs: np.ndarray,
               ps: np.ndarray, ga: int, gb: int, tol: float, hc: np.ndarray, hr: np.ndarray,
               warm: np.ndarray, warm_n: np.ndarray, IA: np.ndarray, IB: np.ndarray,
               W: np.ndarray) -> int:
    """Placed geometries ``ga, gb`` proved more than ``tol`` apart: their bounding spheres
    ``(hc, hr)`` first, then :func:`gjk_apart` warm-started from the pair's last simplex
    (``warm (G, G, 8)`` vertex indices, ``warm_n (G, G)`` their count; from scratch when that
    proves nothing). Returns :data:`PROVED_APART`, :data:`PROVED_OVERLAP` (a tetrahedron of
    support points holds the origin: the polytopes overlap) or 0 (neither proved)."""
    e2 = 0.0
    for r in range(3):
        ca = Rs[ga, r, 0] * hc[ga, 0] + Rs[ga, r, 1] * hc[ga, 1] + Rs[ga, r, 2] * hc[ga, 2] + ps[ga, r]
        cb = Rs[gb, r, 0] * hc[gb, 0] + Rs[gb, r, 1] * hc[gb, 1] + Rs[gb, r, 2] * hc[gb, 2] + ps[gb, r]
        e2 += (ca - cb) ** 2
    reach = hr[ga] + hr[gb] + tol
    if e2 > reach * reach:
        return PROVED_APART
    ns = warm_n[ga, gb]
    for t in range(ns):
        IA[t], IB[t] = warm[ga, gb, t], warm[ga, gb, 4 + t]
    apart, ns1 = gjk_apart(V, aoff, adj, Rs, ps, ga, gb, tol, IA, IB, ns, W)
    if not apart and ns > 0:  # the warm start may have led astray: once more from scratch
        apart, ns1 = gjk_apart(V, aoff, adj, Rs, ps, ga, gb, tol, IA, IB, 0, W)
    warm_n[ga, gb] = ns1
    for t in range(ns1):
        warm[ga, gb, t], warm[ga, gb, 4 + t] = IA[t], IB[t]
    return PROVED_APART if apart else (PROVED_OVERLAP if ns1 == 4 else 0)


@nb.njit(cache=True)
def _sticks_out(V: np.ndarray, nV: np.ndarray, Rs: np.ndarray, ps: np.ndarray, a: int,
                b: int, hc: np.ndarray, hr: np.ndarray) -> bool:
    """A vertex of placed polytope ``a`` lies outside the bounding sphere of ``b``: ``a`` is
    not inside ``b``."""
    c = np.empty(3)
    for r in range(3):
        c[r] = Rs[b, r, 0] * hc[b, 0] + Rs[b, r, 1] * hc[b, 1] + Rs[b, r, 2] * hc[b, 2] + ps[b, r]
    r2 = hr[b] * hr[b]
    for v in range(nV[a]):
        e2 = 0.0
        for r in range(3):
            x = (Rs[a, r, 0] * V[a, v, 0] + Rs[a, r, 1] * V[a, v, 1] + Rs[a, r, 2] * V[a, v, 2]
                 + ps[a, r])
            e2 += (x - c[r]) ** 2
        if e2 > r2:
            return True
    return False


@nb.njit(cache=True, inline="always")
def _off_segment_d2(x: float, y: float, z: float, dx: float, dy: float, dz: float,
                    s: float) -> float:
    """``|(x, y, z) − s·(dx, dy, dz)|²``: a point's squared distance to a point of an edge."""
    qx, qy, qz = x - s * dx, y - s * dy, z - s * dz
    return qx * qx + qy * qy + qz * qz


@nb.njit(cache=True, inline="always")
def _along(ux: float, uy: float, uz: float, vx: float, vy: float, vz: float, x: float,
           y: float, z: float) -> tuple[float, float]:
    """``(u·x, v·x)``."""
    return ux * x + uy * y + uz * z, vx * x + vy * y + vz * z


@nb.njit(cache=True, inline="always")
def _point_triangle_d2(px: float, py: float, pz: float, T: np.ndarray, g: int, t: int) -> float:
    """Squared distance from a point to triangle ``T[g, t]`` (Ericson, *Real-Time Collision
    Detection*, §5.1.5: the Voronoi region of the closest feature)."""
    ax, ay, az = T[g, t, 0, 0], T[g, t, 0, 1], T[g, t, 0, 2]
    abx, aby, abz = T[g, t, 1, 0] - ax, T[g, t, 1, 1] - ay, T[g, t, 1, 2] - az
    acx, acy, acz = T[g, t, 2, 0] - ax, T[g, t, 2, 1] - ay, T[g, t, 2, 2] - az
    apx, apy, apz = px - ax, py - ay, pz - az
    bpx, bpy, bpz = apx - abx, apy - aby, apz - abz
    cpx, cpy, cpz = apx - acx, apy - acy, apz - acz
    # the point's offsets from a, b and c along ab and ac
    d1, d2 = _along(abx, aby, abz, acx, acy, acz, apx, apy, apz)
    d3, d4 = _along(abx, aby, abz, acx, acy, acz, bpx, bpy, bpz)
    d5, d6 = _along(abx, aby, abz, acx, acy, acz, cpx, cpy, cpz)
    if d1 <= 0.0 and d2 <= 0.0:  # vertex a
        return apx * apx + apy * apy + apz * apz
    if d3 >= 0.0 and d4 <= d3:  # vertex b
        return bpx * bpx + bpy * bpy + bpz * bpz
    vc = d1 * d4 - d3 * d2
    if vc <= 0.0 and d1 >= 0.0 and d3 <= 0.0:  # edge ab
        return _off_segment_d2(apx, apy, apz, abx, aby, abz, d1 / (d1 - d3))
    if d6 >= 0.0 and d5 <= d6:  # vertex c
        return cpx * cpx + cpy * cpy + cpz * cpz
    vb = d5 * d2 - d1 * d6
    if vb <= 0.0 and d2 >= 0.0 and d6 <= 0.0:  # edge ac
        return _off_segment_d2(apx, apy, apz, acx, acy, acz, d2 / (d2 - d6))
    va = d3 * d6 - d5 * d4
    if va <= 0.0 and (d4 - d3) >= 0.0 and (d5 - d6) >= 0.0:  # edge bc
        return _off_segment_d2(bpx, bpy, bpz, acx - abx, acy - aby, acz - abz,
                               (d4 - d3) / ((d4 - d3) + (d5 - d6)))
    den = 1.0 / (va + vb + vc)
    v, w = vb * den, vc * den
    qx, qy, qz = apx - abx * v - acx * w, apy - aby * v - acy * w, apz - abz * v - acz * w
    return qx * qx + qy * qy + qz * qz


@nb.njit(cache=True)
def vertex_near_triangle(a: int, b: int, Rs: np.ndarray, ps: np.ndarray, PV: np.ndarray,
                          nPV: np.ndarray, TR: np.ndarray, TC: np.ndarray, TRad: np.ndarray,
                          nT: np.ndarray, bc: np.ndarray, br: np.ndarray, near: float) -> bool:
    """A vertex of mesh ``a`` (``PV[a, :nPV[a]]``, each on one of its triangles) is less than
    ``near`` from a triangle of mesh ``b`` (``TR[b, :nT[b]]``, with bounding spheres ``TC,
    TRad``; ``bc, br``: the whole mesh's): two triangles of the soups coal tests are then that
    close. Vertices are taken into ``b``'s frame."""
    n2 = near * near
    for v in range(nPV[a]):
        w = np.empty(3)
        for r in range(3):
            w[r] = (Rs[a, r, 0] * PV[a, v, 0] + Rs[a, r, 1] * PV[a, v, 1]
                    + Rs[a, r, 2] * PV[a, v, 2] + ps[a, r] - ps[b, r])
        x0 = Rs[b, 0, 0] * w[0] + Rs[b, 1, 0] * w[1] + Rs[b, 2, 0] * w[2]
        x1 = Rs[b, 0, 1] * w[0] + Rs[b, 1, 1] * w[1] + Rs[b, 2, 1] * w[2]
        x2 = Rs[b, 0, 2] * w[0] + Rs[b, 1, 2] * w[1] + Rs[b, 2, 2] * w[2]
        lim = br[b] + near
        if (x0 - bc[b, 0]) ** 2 + (x1 - bc[b, 1]) ** 2 + (x2 - bc[b, 2]) ** 2 > lim * lim:
            continue
        for t in range(nT[b]):
            lim = TRad[b, t] + near
            if (x0 - TC[b, t, 0]) ** 2 + (x1 - TC[b, t, 1]) ** 2 + (x2 - TC[b, t, 2]) ** 2 > lim * lim:
                continue
            if _point_triangle_d2(x0, x1, x2, TR, b, t) < n2:
                return True
    return False
