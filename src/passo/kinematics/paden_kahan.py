"""Paden–Kahan subproblems, batched with numpy (Murray, Li & Sastry 1994, §3.2.2).

The analytic leg solvers reduce Kajita's closed form (thesis eq. 7.5–7.16) to three classic
geometric subproblems, which hold for any axis directions and link offsets:

* SP1 — the angle θ about a unit axis ω that turns vector u into v:
  ``θ = atan2(ω·(u×v), u·v − (ω·u)(ω·v))``.
* SP2 — the angles (θa, θb) about two unit axes through a common point with
  ``Rot(ωa, θa) Rot(ωb, θb) u = w`` (two solutions, ±γ below).
* SP3 — the angle θ about an axis (ω through r) that puts point p at distance δ from q
  (two solutions, ``θ₀ ± φ``; the knee of the leg, Kajita's eq. 7.7).

Vectors are laid out **component first**, ``(3, …)``, so that each operation is a handful of
contiguous elementwise numpy ops over the whole batch. Axes are constant ``(3,)`` per joint.
No library offers these batched over N targets, hence written here.
"""

from __future__ import annotations

from typing import Any

import numpy as np


def dot(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Batched dot product of component-first vectors."""
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def _axis_index(w: np.ndarray) -> int:
    """``k`` when ``w`` is exactly ``±e_k`` (the common case: URDF axes along x, y or z), else -1."""
    nz = np.flatnonzero(w)
    return int(nz[0]) if nz.size == 1 else -1


def cross_const(w: np.ndarray, v: np.ndarray) -> np.ndarray:
    """``w × v`` for a constant ``w`` (3,) and batched ``v`` (3, …)."""
    return np.stack(
        (w[1] * v[2] - w[2] * v[1], w[2] * v[0] - w[0] * v[2], w[0] * v[1] - w[1] * v[0])
    )


def rotate(w: np.ndarray, c: np.ndarray, s: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Rodrigues: ``Rot(w, θ) v = v cos θ + (w × v) sin θ + w (w·v)(1 − cos θ)`` (batched).

    ``c = cos θ``, ``s = sin θ``. For ``w = ±e_k`` this is a planar rotation (fewer array ops).
    """
    k = _axis_index(w)
    if k >= 0:
        i, j = (k + 1) % 3, (k + 2) % 3
        sg = s if w[k] > 0 else -s
        out = np.empty((3, *np.broadcast_shapes(np.shape(v)[1:], np.shape(c))))
        out[k] = v[k]
        np.multiply(v[i], c, out=out[i])
        out[i] -= v[j] * sg
        np.multiply(v[j], c, out=out[j])
        out[j] += v[i] * sg
        return out
    wv = (w[0] * v[0] + w[1] * v[1] + w[2] * v[2]) * (1.0 - c)
    x = cross_const(w, v)
    return np.stack(
        (
            v[0] * c + x[0] * s + w[0] * wv,
            v[1] * c + x[1] * s + w[1] * wv,
            v[2] * c + x[2] * s + w[2] * wv,
        )
    )


def sp1(w: np.ndarray, u: np.ndarray, v: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Angle about ``w`` turning ``u`` into ``v`` (their components across ``w``).

    Returns:
        ``(θ, cos θ, sin θ)`` — the cosine and sine come from the same ``atan2`` arguments
        (normalized), which is cheaper than evaluating them again.
    """
    k = _axis_index(w)
    if k >= 0:
        i, j = (k + 1) % 3, (k + 2) % 3
        y = u[i] * v[j] - u[j] * v[i]
        x = u[i] * v[i] + u[j] * v[j]
        if w[k] < 0:
            y = -y
    else:
        wu, wv = dot_const(w, u), dot_const(w, v)
        y = dot_const(
            w,
            np.stack(
                (u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0])
            ),
        )
        x = dot(u, v) - wu * wv
    r = np.sqrt(x * x + y * y)
    zero = r == 0.0
    inv = 1.0 / (r + zero)
    return np.arctan2(y, x), x * inv + zero, y * inv


def dot_const(w: np.ndarray, v: np.ndarray) -> np.ndarray:
    """``w · v`` for a constant ``w`` (3,) and batched ``v`` (3, …)."""
    k = _axis_index(w)
    if k >= 0:
        return v[k] if w[k] > 0 else -v[k]
    return w[0] * v[0] + w[1] * v[1] + w[2] * v[2]


def sp2(
    wa: np.ndarray, wb: np.ndarray, u: np.ndarray, w: np.ndarray
) -> tuple[Any, Any, np.ndarray]:
    """Both solutions of ``Rot(wa, θa) Rot(wb, θb) u = w`` for axes through a common point.

    With ``c = wa·wb`` the intermediate vector ``z = Rot(wb, θb) u = Rot(wa, −θa) w`` is
    ``z = α wa + β wb ± γ (wa × wb)``, ``α = (c wb·u − wa·w)/(c² − 1)``,
    ``β = (c wa·w − wb·u)/(c² − 1)``, ``γ² = (|u|² − α² − β² − 2cαβ)/|wa × wb|²``.

    Args:
        wa, wb: constant unit axes (3,), not parallel.
        u, w: vectors from the common point, ``(3, N)`` or constant ``(3,)``.

    Returns:
        ``(θa, θb, γ² (N,))`` with ``θa`` and ``θb`` as ``(angle, cos, sin)`` of shape
        ``(2, N)`` each; row 0 is the ``+γ`` root; ``γ² < 0`` means no solution (the vectors
        cannot be matched).
    """
    c = float(wa @ wb)
    den = c * c - 1.0
    wbu, waw = dot_const(wb, u), dot_const(wa, w)
    alpha = (c * wbu - waw) / den
    beta = (c * waw - wbu) / den
    n = np.cross(wa, wb)
    gamma2 = (dot(u, u) - alpha * alpha - beta * beta - 2.0 * c * alpha * beta) / float(n @ n)
    g = np.sqrt(np.maximum(gamma2, 0.0))
    gamma = np.stack((g, -g))
    z = np.stack([alpha * wa[k] + beta * wb[k] + gamma * n[k] for k in range(3)])
    u2 = u[:, None] if np.ndim(u) > 1 else u
    w2 = w[:, None] if np.ndim(w) > 1 else w
    return sp1(wa, z, w2), sp1(wb, u2, z), gamma2


def sp3_const(
    w: np.ndarray, r: np.ndarray, p: np.ndarray, q: np.ndarray, delta: np.ndarray
) -> tuple[Any, Any, np.ndarray]:
    """Angle about the line (w through r) putting the constant point p at distance δ of q.

    Returns:
        ``(plus, minus, cos φ)``: the roots ``θ₀ ± φ`` as ``(angle, cos, sin)`` each;
        ``|cos φ| > 1`` means unreachable.
    """
    u, v = p - r, q - r
    up, vp = u - w * (w @ u), v - w * (w @ v)
    theta0 = float(np.arctan2(w @ np.cross(up, vp), up @ vp))
    nu, nv = float(np.linalg.norm(up)), float(np.linalg.norm(vp))
    dp2 = delta * delta - float(w @ (p - q)) ** 2
    cphi = (nu * nu + nv * nv - dp2) / (2.0 * nu * nv)
    cc = np.clip(cphi, -1.0, 1.0)
    phi, sphi = np.arccos(cc), np.sqrt(1.0 - cc * cc)
    c0, s0 = np.cos(theta0), np.sin(theta0)
    plus = (theta0 + phi, c0 * cc - s0 * sphi, s0 * cc + c0 * sphi)
    minus = (theta0 - phi, c0 * cc + s0 * sphi, s0 * cc - c0 * sphi)
    return plus, minus, cphi
