"""Numerical leg IK for legs without a closed form, compiled (numba), batched over targets.

Legs whose hip axes do not meet in one point (Unitree G1, PAL's Alexander) have no closed form
(:mod:`passo.kinematics.leg_structure`), so every target is solved by Newton–Raphson with
Levenberg–Marquardt damping (Kajita et al., *Introduction to Humanoid Robotics*, §2.5,
eq. 2.76–2.78; Sugihara 2011 for the damping ``λ = ‖e‖² + w``):

.. math:: Δθ = (JᵀJ + λ I)⁻¹ Jᵀ e,\\qquad θ ← \\mathrm{clip}(θ + Δθ, θ_{lo}, θ_{hi}),

on the leg's product of exponentials ``T(θ) = e^{ξ̂₁θ₁} ⋯ e^{ξ̂ₙθₙ} M`` (the same screw axes the
analytic solvers use), with the space Jacobian ``Jₖ = (ω'ₖ × (p − r'ₖ), ω'ₖ)`` where
``ω'ₖ, r'ₖ`` are axis ``k`` moved by the joints before it, and Kajita's orientation error
(the rotation vector of ``R_target Rᵀ``, eq. 2.72).

Why compiled: a walk asks for one leg solution per control tick (200 Hz × tens of seconds × a
few fixed-point iterations ≈ 10⁴–10⁵ targets); through pinocchio's per-call Python API a solve
costs 0.1–0.2 ms, which made the walking fit take minutes on these robots. Here a solve is a
few 6 × 6 systems in machine code, and consecutive targets (ticks of one trajectory) warm-start
from the previous answer, so most converge in 2–3 iterations. Joint limits are kept by
projection: a target reachable only outside them stays unsolved (``ok = False``, best attempt
inside the limits), as with the analytic solvers.
"""

from __future__ import annotations

import numba
import numpy as np

from passo.kinematics.rotation_kernels import rodrigues


@numba.njit(cache=True)
def _fk_jac(omega: np.ndarray, point: np.ndarray, M: np.ndarray, th: np.ndarray,
            R: np.ndarray, p: np.ndarray, J: np.ndarray, work: np.ndarray) -> None:
    """``T(θ)`` (``R``, ``p``) and the space Jacobian of the foot origin ``J (6, n)``.

    ``work (n + 3, 3, 3)`` is scratch space (no allocation in the loop).
    """
    n = th.shape[0]
    Rc = work[0]  # rotation of the product so far
    Rk = work[1]
    tmp = work[2]
    axes = work[3:3 + n, 0]  # moved axes ω'ₖ
    pts = work[3:3 + n, 1]  # moved points r'ₖ
    for i in range(3):
        for j in range(3):
            Rc[i, j] = 1.0 if i == j else 0.0
    t0, t1, t2 = 0.0, 0.0, 0.0
    for k in range(n):
        for i in range(3):  # axis k moved by the joints before it
            axes[k, i] = Rc[i, 0] * omega[k, 0] + Rc[i, 1] * omega[k, 1] + Rc[i, 2] * omega[k, 2]
        pts[k, 0] = Rc[0, 0] * point[k, 0] + Rc[0, 1] * point[k, 1] + Rc[0, 2] * point[k, 2] + t0
        pts[k, 1] = Rc[1, 0] * point[k, 0] + Rc[1, 1] * point[k, 1] + Rc[1, 2] * point[k, 2] + t1
        pts[k, 2] = Rc[2, 0] * point[k, 0] + Rc[2, 1] * point[k, 1] + Rc[2, 2] * point[k, 2] + t2
        # e^{ξ θ} about the moved axis, x ↦ Rot (x − r) + r, composed on the left of the product
        rodrigues(axes[k, 0], axes[k, 1], axes[k, 2], np.cos(th[k]), np.sin(th[k]), Rk)
        for i in range(3):
            for j in range(3):
                tmp[i, j] = Rk[i, 0] * Rc[0, j] + Rk[i, 1] * Rc[1, j] + Rk[i, 2] * Rc[2, j]
        for i in range(3):
            for j in range(3):
                Rc[i, j] = tmp[i, j]
        d0, d1, d2 = t0 - pts[k, 0], t1 - pts[k, 1], t2 - pts[k, 2]
        t0 = Rk[0, 0] * d0 + Rk[0, 1] * d1 + Rk[0, 2] * d2 + pts[k, 0]
        t1 = Rk[1, 0] * d0 + Rk[1, 1] * d1 + Rk[1, 2] * d2 + pts[k, 1]
        t2 = Rk[2, 0] * d0 + Rk[2, 1] * d1 + Rk[2, 2] * d2 + pts[k, 2]
    for i in range(3):  # the product applied to M
        for j in range(3):
            R[i, j] = Rc[i, 0] * M[0, j] + Rc[i, 1] * M[1, j] + Rc[i, 2] * M[2, j]
    p[0] = Rc[0, 0] * M[0, 3] + Rc[0, 1] * M[1, 3] + Rc[0, 2] * M[2, 3] + t0
    p[1] = Rc[1, 0] * M[0, 3] + Rc[1, 1] * M[1, 3] + Rc[1, 2] * M[2, 3] + t1
    p[2] = Rc[2, 0] * M[0, 3] + Rc[2, 1] * M[1, 3] + Rc[2, 2] * M[2, 3] + t2
    for k in range(n):
        w0, w1, w2 = axes[k, 0], axes[k, 1], axes[k, 2]
        d0, d1, d2 = p[0] - pts[k, 0], p[1] - pts[k, 1], p[2] - pts[k, 2]
        J[0, k] = w1 * d2 - w2 * d1
        J[1, k] = w2 * d0 - w0 * d2
        J[2, k] = w0 * d1 - w1 * d0
        J[3, k] = w0
        J[4, k] = w1
        J[5, k] = w2


@numba.njit(cache=True)
def _cholesky_solve(A: np.ndarray, b: np.ndarray, out: np.ndarray) -> None:
    """``A x = b`` for a symmetric positive definite ``A`` (overwritten by its Cholesky factor)."""
    n = b.shape[0]
    for j in range(n):
        s = A[j, j]
        for k in range(j):
            s -= A[j, k] * A[j, k]
        d = np.sqrt(s)
        A[j, j] = d
        for i in range(j + 1, n):
            s = A[i, j]
            for k in range(j):
                s -= A[i, k] * A[j, k]
            A[i, j] = s / d
    for i in range(n):
        s = b[i]
        for k in range(i):
            s -= A[i, k] * out[k]
        out[i] = s / A[i, i]
    for i in range(n - 1, -1, -1):
        s = out[i]
        for k in range(i + 1, n):
            s -= A[k, i] * out[k]
        out[i] = s / A[i, i]


@numba.njit(cache=True)
def _rot_error(Rt: np.ndarray, R: np.ndarray, out: np.ndarray) -> None:
    """Rotation vector of ``Rt Rᵀ`` (Kajita eq. 2.72, with the angle near π handled)."""
    E = np.empty((3, 3))
    for i in range(3):
        for j in range(3):
            E[i, j] = Rt[i, 0] * R[j, 0] + Rt[i, 1] * R[j, 1] + Rt[i, 2] * R[j, 2]
    tr = E[0, 0] + E[1, 1] + E[2, 2]
    lx, ly, lz = E[2, 1] - E[1, 2], E[0, 2] - E[2, 0], E[1, 0] - E[0, 1]
    s = np.sqrt(lx * lx + ly * ly + lz * lz)
    if s < 1e-12:
        if tr > 0.0:
            out[0] = out[1] = out[2] = 0.0
        else:  # θ = π: the axis from the diagonal
            out[0] = np.pi * np.sqrt(max(0.0, (E[0, 0] + 1.0) / 2.0))
            out[1] = np.pi * np.sqrt(max(0.0, (E[1, 1] + 1.0) / 2.0))
            out[2] = np.pi * np.sqrt(max(0.0, (E[2, 2] + 1.0) / 2.0))
        return
    ang = np.arctan2(s, tr - 1.0)
    out[0], out[1], out[2] = ang * lx / s, ang * ly / s, ang * lz / s


@numba.njit(cache=True)
def _residual(omega, point, M, th, R, p, J, work, Rt, pt, e, w):
    """FK and Jacobian at ``th``, the error ``e = (p_t − p, rotvec(R_t Rᵀ))`` and its weighted ``‖e‖²``."""
    _fk_jac(omega, point, M, th, R, p, J, work)
    for i in range(3):
        e[i] = pt[i] - p[i]
    _rot_error(Rt, R, e[3:])
    err2 = 0.0
    for i in range(6):
        err2 += w[i] * e[i] * e[i]
    return err2


@numba.njit(cache=True)
def _newton(omega, point, M, lo, hi, Rt, pt, th, tol, max_iter, R, p, J, e, w, lam0, work, A, b, d):
    """Damped Newton from ``th`` (updated in place) to the target; the final weighted ``‖e‖²``.

    ``w (6,)`` weighs the error's rows; ``λ = ‖e‖² + 10⁻⁹`` when ``lam0 < 0``, else ``lam0``.
    Stops early when the error has not shrunk by 1 % in 4 iterations (out of reach).
    """
    n = th.shape[0]
    err2 = 0.0
    stall_ref, stall = np.inf, 0
    for _it in range(max_iter + 1):
        err2 = _residual(omega, point, M, th, R, p, J, work, Rt, pt, e, w)
        if err2 < tol * tol or _it == max_iter:
            break
        if err2 < 0.99 * stall_ref:
            stall_ref, stall = err2, 0
        else:
            stall += 1
            if stall >= 4:
                break
        lam = err2 + 1e-9 if lam0 < 0.0 else lam0
        for i in range(n):
            s = 0.0
            for r in range(6):
                s += w[r] * J[r, i] * e[r]
            b[i] = s
            for j in range(n):
                s = 0.0
                for r in range(6):
                    s += w[r] * J[r, i] * J[r, j]
                A[i, j] = s
            A[i, i] += lam
        _cholesky_solve(A, b, d)
        moved = 0.0
        for i in range(n):
            v = th[i] + d[i]
            if v < lo[i]:
                v = lo[i]
            elif v > hi[i]:
                v = hi[i]
            moved += abs(v - th[i])
            th[i] = v
        if moved < 1e-14:  # stuck against the limits
            err2 = _residual(omega, point, M, th, R, p, J, work, Rt, pt, e, w)
            break
    return err2


@numba.njit(cache=True)
def solve_numerical_batch(omega: np.ndarray, point: np.ndarray, M: np.ndarray, lo: np.ndarray, hi: np.ndarray,
                          q_ref: np.ndarray, T: np.ndarray, tol: float, max_iter: int
                          ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Solve targets ``T (N, 4, 4)`` in order, each warm-started from the previous solution.

    Returns ``q (N, n)``, ``ok (N,)``, position error [m] and the Frobenius norm of the
    rotation error. A warm start that fails is retried from ``q_ref``.
    """
    N, n = T.shape[0], omega.shape[0]
    q = np.empty((N, n))
    ok = np.zeros(N, dtype=np.bool_)
    ep = np.empty(N)
    er = np.empty(N)
    R = np.empty((3, 3))
    p = np.empty(3)
    J = np.empty((6, n))
    e = np.empty(6)
    th = np.empty(n)
    best = np.empty(n)
    w = np.ones(6)
    work, A, b, d = np.empty((n + 3, 3, 3)), np.empty((n, n)), np.empty(n), np.empty(n)
    ref = np.minimum(np.maximum(q_ref, lo), hi)
    prev = ref.copy()
    prev_ok = False
    tol_e = 0.3 * tol  # ‖R − R_t‖_F = 2√2 sin(θ/2) ≈ √2 θ: stop below what `ok` asks of both errors
    for k in range(N):
        Rt = np.ascontiguousarray(T[k, :3, :3])
        pt = np.ascontiguousarray(T[k, :3, 3])
        th[:] = prev
        err2 = _newton(omega, point, M, lo, hi, Rt, pt, th, tol_e, max_iter, R, p, J, e, w, -1.0, work, A, b, d)
        if err2 >= tol_e * tol_e and prev_ok:
            best[:] = th
            th[:] = ref
            err2b = _newton(omega, point, M, lo, hi, Rt, pt, th, tol_e, max_iter, R, p, J, e, w, -1.0, work, A, b, d)
            if err2b >= err2:
                th[:] = best
        _fk_jac(omega, point, M, th, R, p, J, work)
        pe = 0.0
        for i in range(3):
            pe += (p[i] - pt[i]) ** 2
        re = 0.0
        for i in range(3):
            for j in range(3):
                re += (R[i, j] - Rt[i, j]) ** 2
        q[k] = th
        ep[k] = np.sqrt(pe)
        er[k] = np.sqrt(re)
        ok[k] = ep[k] < tol and er[k] < tol
        prev_ok = ok[k]
        prev[:] = th if ok[k] else ref
    return q, ok, ep, er


@numba.njit(cache=True)
def refine_weighted_batch(omega: np.ndarray, point: np.ndarray, M: np.ndarray, lo: np.ndarray, hi: np.ndarray,
                          q0: np.ndarray, T: np.ndarray, w: np.ndarray, lam: float, iterations: int) -> np.ndarray:
    """Projected Levenberg–Marquardt from ``q0 (N, n)`` toward ``T (N, 4, 4)``, rows weighted by ``w``.

    ``Δθ = (JᵀWJ + λI)⁻¹ JᵀW e`` then clipped into the limits, ``iterations`` times (fewer when
    the joints stop moving): where the limits leave no exact solution, the heavily weighted
    rows (the foot's position) win over the light ones (its orientation).
    """
    N, n = T.shape[0], omega.shape[0]
    out = np.empty((N, n))
    R = np.empty((3, 3))
    p = np.empty(3)
    J = np.empty((6, n))
    e = np.empty(6)
    th = np.empty(n)
    work, A, b, d = np.empty((n + 3, 3, 3)), np.empty((n, n)), np.empty(n), np.empty(n)
    for k in range(N):
        th[:] = q0[k]
        Rt = np.ascontiguousarray(T[k, :3, :3])
        pt = np.ascontiguousarray(T[k, :3, 3])
        _newton(omega, point, M, lo, hi, Rt, pt, th, 0.0, iterations, R, p, J, e, w, lam, work, A, b, d)
        out[k] = th
    return out


def warm_up() -> None:
    """Compile the kernels once (a 6-joint chain), so the first walk does not pay for it."""
    omega = np.tile(np.array([0.0, 0.0, 1.0]), (6, 1))
    point = np.zeros((6, 3))
    M = np.eye(4)
    lim = np.full(6, 3.0)
    solve_numerical_batch(omega, point, M, -lim, lim, np.zeros(6), np.eye(4)[None], 1e-8, 2)
    refine_weighted_batch(omega, point, M, -lim, lim, np.zeros((1, 6)), np.eye(4)[None], np.ones(6), 1e-4, 2)
