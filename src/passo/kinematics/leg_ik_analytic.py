"""Closed-form leg IK, batched over N targets (Kajita's eq. 7.5–7.16, generalized).

Kajita et al. (2014), §2.5.2: for a leg whose three hip axes meet in the hip centre ``H`` and
whose two ankle axes meet in the ankle centre ``A``, the target foot pose fixes

1. the ankle centre ``p_A = T M⁻¹ A₀`` and the distance ``C = |p_A − H|``, which sets the knee
   (law of cosines, Kajita's eq. 7.7; here Paden–Kahan SP3 on the knee axis);
2. the hip centre as seen from the foot, ``r = T⁻¹ H``, which sets the ankle pitch and roll
   (Kajita's eq. 7.8–7.10; here SP2 on the two ankle axes through ``A``);
3. the remaining hip rotation ``R_hip = R_T R_ankle⁻¹ R_knee⁻¹``, split into hip yaw, roll and
   pitch (Kajita's eq. 7.11–7.16; here SP2 + SP1 on the hip axes through ``H``).

Written with the product-of-exponentials axes from :mod:`passo.kinematics.leg_structure`, the
same steps hold for any axis directions, link offsets and zero positions. For the 5-DoF leg
(no hip yaw, Robovie-X) the ankle centre fixes knee, hip roll and hip pitch, and the sole
normal fixes the two ankle angles; the foot's yaw then follows the pelvis. For the 5-DoF leg
without ankle roll (:func:`_solve5y`) the target's yaw and pitch and the ankle point are held
and the foot's roll follows the leg (:func:`foot_roll` says how much is left).

Each step has two roots; the one inside the joint limits and nearest the reference posture is
kept. Targets whose greedy pick fails are retried over all 2³ root combinations. Every answer
is checked by forward kinematics: ``ok`` is False when the target is out of reach or only
reachable outside the joint limits — nothing is clamped.

Angles travel as ``(θ, cos θ, sin θ)``: each subproblem's ``atan2`` arguments give the cosine
and sine for free, so the batch evaluates few transcendental functions (the hot path).
"""

from __future__ import annotations

import itertools

import numpy as np

from passo.kinematics.leg_structure import LegGeometry
from passo.kinematics.paden_kahan import dot, rotate, sp1, sp2, sp3_const

TWO_PI = 2.0 * np.pi
LIMIT_WEIGHT = 1e3


def _matvec(R: np.ndarray, v: np.ndarray) -> np.ndarray:
    return np.stack([R[i, 0] * v[0] + R[i, 1] * v[1] + R[i, 2] * v[2] for i in range(3)])


Angle = tuple  # (θ, cos θ, sin θ), arrays of one shape


def _neg(a: Angle) -> tuple[np.ndarray, np.ndarray]:
    """``(cos, sin)`` of ``−θ``."""
    return a[1], -a[2]


def _negated(a: Angle) -> Angle:
    """``−θ`` as ``(−θ, cos θ, −sin θ)``."""
    return (-a[0], a[1], -a[2])


def _wrap(theta: np.ndarray, lo: float, hi: float, shift: bool) -> tuple[np.ndarray, np.ndarray]:
    """Shift by 2π into ``[lo, hi]`` when possible; returns (angle, violation ≥ 0).

    ``shift=False`` says ``theta`` comes from ``atan2`` (in (−π, π]): limits inside [−π, π]
    then need no shift.
    """
    if not np.isfinite(lo):
        return np.mod(theta + np.pi, TWO_PI) - np.pi, np.zeros_like(theta)
    if lo >= -np.pi and hi <= np.pi:
        t = theta
        if shift:  # θ₀ ± φ lies in (−2π, 2π): one shift into (−π, π]
            t = theta + TWO_PI * ((theta <= -np.pi).astype(float) - (theta > np.pi))
        return t, np.maximum(t - hi, 0.0) + np.maximum(lo - t, 0.0)
    t = lo + np.mod(theta - lo, TWO_PI)
    over = t - hi
    under = lo - (t - TWO_PI)
    use_low = (over > 0.0) & (under < over)
    t = np.where(use_low, t - TWO_PI, t)
    return t, np.where(use_low, under, np.maximum(over, 0.0))


def _score(geom, ref, ks, angles, shift):
    """Wrapped angles and a score: limit violation (weighted) + distance to the reference."""
    out, score = [], 0.0
    for k, a in zip(ks, angles):
        t, viol = _wrap(a[0], geom.lower[k], geom.upper[k], shift)
        out.append((t, a[1], a[2]))
        score = score + LIMIT_WEIGHT * viol + np.abs(t - ref[k])
    return out, score


def _pick(geom, ref, ks, plus, minus, force, shift=False) -> list[Angle]:
    """Choose per target between the ``+`` and ``−`` roots (or the forced one)."""
    if force is not None:
        return _score(geom, ref, ks, plus if force > 0 else minus, shift)[0]
    a, sa = _score(geom, ref, ks, plus, shift)
    b, sb = _score(geom, ref, ks, minus, shift)
    take_a = sa <= sb
    return [tuple(np.where(take_a, x, y) for x, y in zip(pa, pb)) for pa, pb in zip(a, b)]


def _roots(a: Angle, b: Angle) -> tuple[list[Angle], list[Angle]]:
    """The ``+`` and ``−`` rows of two ``(2, N)`` angles, as two candidate lists."""
    return [tuple(x[0] for x in a), tuple(x[0] for x in b)], [
        tuple(x[1] for x in a),
        tuple(x[1] for x in b),
    ]


def fk_batch(
    geom: LegGeometry, q: np.ndarray, cs: list[tuple[np.ndarray, np.ndarray]] | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """``T_root_foot`` for ``q`` ``(n, N)``: rotation ``(3, 3, N)`` and translation ``(3, N)``.

    Product of exponentials applied right to left to the foot origin and two axes of ``M``;
    ``cs`` may give each joint's ``(cos, sin)`` already known.
    """
    N = q.shape[1]
    M = geom.M
    V = np.repeat(M[:3, [3, 0, 1], None], N, axis=2)
    for k in range(len(geom.joints) - 1, -1, -1):
        r = geom.point[k][:, None]
        c, s = (np.cos(q[k]), np.sin(q[k])) if cs is None else cs[k]
        V[:, 0] -= r
        V = rotate(geom.omega[k], c, s, V)
        V[:, 0] += r
    p, x, y = V[:, 0], V[:, 1], V[:, 2]
    z = np.stack((x[1] * y[2] - x[2] * y[1], x[2] * y[0] - x[0] * y[2], x[0] * y[1] - x[1] * y[0]))
    return np.stack((x, y, z), axis=1), p


def _knee(geom, GR, Gt, ref, k, force):
    """Knee angle from the hip–ankle distance (Kajita eq. 7.7 as SP3): ``(p_A − H, q_k, valid)``."""
    H, A0 = geom.H, geom.A
    d = _matvec(GR, A0) + Gt - H[:, None]
    plus, minus, cphi = sp3_const(geom.omega[k], geom.point[k], A0, H, np.sqrt(dot(d, d)))
    (qk,) = _pick(geom, ref, (k,), [plus], [minus], force, shift=True)
    return d, qk, np.abs(cphi) <= 1.0 + 1e-12


def _solve6(geom, GR, Gt, ref, force=(None, None, None)):
    H, A0, w, r = geom.H, geom.A, geom.omega, geom.point
    _, q4, valid = _knee(geom, GR, Gt, ref, 3, force[0])
    c4, s4 = _neg(q4)
    # ankle (Kajita eq. 7.8–7.10): the hip centre seen from the foot
    y = _matvec(np.swapaxes(GR, 0, 1), H[:, None] - Gt)
    x = r[3][:, None] + rotate(w[3], c4, s4, H - r[3])
    u, v = x - A0[:, None], y - A0[:, None]
    a6, a5, g2 = sp2(w[5], w[4], u, v)  # Rot₆(−q₆) Rot₅(−q₅) u = v
    valid &= g2 >= -1e-12 * np.maximum(1.0, dot(u, u))
    plus, minus = _roots(_negated(a5), _negated(a6))
    q5, q6 = _pick(geom, ref, (4, 5), plus, minus, force[1])
    # hip (Kajita eq. 7.11–7.16): what is left of the rotation, applied to ω₃ and e ⟂ ω₃
    e = np.cross(w[2], [1.0, 0.0, 0.0])
    if np.linalg.norm(e) < 0.5:
        e = np.cross(w[2], [0.0, 1.0, 0.0])
    e = e / np.linalg.norm(e)
    Z = rotate(w[3], c4, s4, np.repeat(np.stack((w[2], e), axis=1)[:, :, None], u.shape[1], axis=2))
    Z = rotate(w[5], *_neg(q6), rotate(w[4], *_neg(q5), Z))
    Z = _matvec(GR, Z)
    a1, a2, _ = sp2(w[0], w[1], w[2], Z[:, 0])
    back = rotate(w[1], a2[1], -a2[2], rotate(w[0], a1[1], -a1[2], Z[:, 1][:, None]))
    a3 = sp1(w[2], e, back)
    plus = [tuple(x[0] for x in a) for a in (a1, a2, a3)]
    minus = [tuple(x[1] for x in a) for a in (a1, a2, a3)]
    q1, q2, q3 = _pick(geom, ref, (0, 1, 2), plus, minus, force[2])
    angles = [q1, q2, q3, q4, q5, q6]
    return np.stack([a[0] for a in angles]), valid, [(a[1], a[2]) for a in angles]


def _solve5(geom, GR, Gt, ref, force=(None, None, None)):
    H, A0, w, r = geom.H, geom.A, geom.omega, geom.point
    d, q3, valid = _knee(geom, GR, Gt, ref, 2, force[0])
    x = r[2][:, None] + rotate(w[2], q3[1], q3[2], A0 - r[2])
    u = x - H[:, None]
    a1, a2, g2 = sp2(w[0], w[1], u, d)
    valid &= g2 >= -1e-12 * np.maximum(1.0, dot(u, u))
    plus, minus = _roots(a1, a2)
    q1, q2 = _pick(geom, ref, (0, 1), plus, minus, force[2])
    # ankle: the sole normal; the foot's yaw follows the pelvis
    n0 = geom.M[:3, :3] @ geom.sole_normal
    nt = _matvec(GR, n0)
    wv = rotate(w[2], *_neg(q3), rotate(w[1], *_neg(q2), rotate(w[0], *_neg(q1), nt)))
    a4, a5, _ = sp2(w[3], w[4], n0, wv)
    plus, minus = _roots(a4, a5)
    q4, q5 = _pick(geom, ref, (3, 4), plus, minus, force[1])
    angles = [q1, q2, q3, q4, q5]
    return np.stack([a[0] for a in angles]), valid, [(a[1], a[2]) for a in angles]


def _solve5y(geom, GR, Gt, ref, force=(None, None, None)):
    """Hip yaw, roll, pitch through ``H``, knee, ankle pitch (axes 3–5 parallel): the target's
    yaw and pitch and the ankle point are held, the roll follows the leg.

    The rotation of the leg is ``Rot(ω₁, θ₁) Rot(ω₂, θ₂) Rot(ω₃, θ₃ + θ₄ + θ₅)``: the target's
    own split ``Rot(ω₁, a) Rot(ω₂, b) Rot(ω₃, c)`` (SP2 on ``ω₃``, SP1 for ``c``) gives the hip
    yaw ``θ₁ = a`` and the pitch sum ``c`` (axes 4 and 5 may point against axis 3: their
    angles count with that sign); the ankle point, turned back by ``θ₁``, gives the
    knee (SP3: its distance to ``H``) and the hip roll and pitch (SP2), and ``θ₅ = c − θ₃ − θ₄``.
    """
    H, A0, w, r = geom.H, geom.A, geom.omega, geom.point
    a, b, _ = sp2(w[0], w[1], w[2], _matvec(GR, w[2]))
    plus, minus = _roots(a, b)
    qa, qb = _pick(geom, ref, (0, 1), plus, minus, force[2])
    e = np.cross(w[2], [1.0, 0.0, 0.0])
    if np.linalg.norm(e) < 0.5:
        e = np.cross(w[2], [0.0, 1.0, 0.0])
    e = e / np.linalg.norm(e)
    back = rotate(w[1], *_neg(qb), rotate(w[0], *_neg(qa), _matvec(GR, e)))
    c = sp1(w[2], e, back)
    d, q4, valid = _knee(geom, GR, Gt, ref, 3, force[0])
    x = r[3][:, None] + rotate(w[3], q4[1], q4[2], A0 - r[3])
    u, v = x - H[:, None], rotate(w[0], *_neg(qa), d)
    a2, a3, g2 = sp2(w[1], w[2], u, v)
    valid &= g2 >= -1e-12 * np.maximum(1.0, dot(u, u))
    plus, minus = _roots(a2, a3)
    q2, q3 = _pick(geom, ref, (1, 2), plus, minus, force[1])
    s4, s5 = float(np.sign(w[3] @ w[2])), float(np.sign(w[4] @ w[2]))  # parallel or mirrored axes
    t5 = s5 * (c[0] - q3[0] - s4 * q4[0])
    (q5,) = _score(geom, ref, (4,), [(t5, np.cos(t5), np.sin(t5))], True)[0]
    angles = [(qa[0], np.cos(qa[0]), np.sin(qa[0])), q2, q3, q4, q5]
    return np.stack([x[0] for x in angles]), valid, [(x[1], x[2]) for x in angles]


def _rotation_vector(D: np.ndarray) -> np.ndarray:
    """``log₃`` of rotations ``(3, 3, N)`` as ``(3, N)`` rotation vectors (angles below π)."""
    v = 0.5 * np.stack((D[2, 1] - D[1, 2], D[0, 2] - D[2, 0], D[1, 0] - D[0, 1]))
    s = np.sqrt(dot(v, v))
    ang = np.arctan2(s, 0.5 * (D[0, 0] + D[1, 1] + D[2, 2] - 1.0))
    return v * np.where(s > 1e-12, ang / np.maximum(s, 1e-300), 1.0)


def foot_roll(geom: LegGeometry, q: np.ndarray, TR: np.ndarray, R: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """For ``analytic5_yaw``: the roll still to turn (target ∘ reached⁻¹ about the hip roll axis
    after the yaw) [rad] and the rest of the rotation error (what should be held) [rad].

    ``q (n, N)``; ``TR``, ``R``: target and reached rotations ``(3, 3, N)``.
    """
    D = np.einsum("ikn,jkn->ijn", TR, R, optimize=False)
    rv = _rotation_vector(D)
    axis = rotate(geom.omega[0], np.cos(q[0]), np.sin(q[0]), np.repeat(geom.omega[1][:, None], q.shape[1], axis=1))
    roll = dot(rv, axis)
    rest = rv - axis * roll
    return roll, np.sqrt(dot(rest, rest))


def _errors(geom, q, TR, Tt, cs=None):
    """Residuals of a candidate: position [m], orientation (sole normal for 5-DoF) and full
    orientation error (Frobenius norm of the first two columns; the third follows)."""
    R, p = fk_batch(geom, q, cs)
    dR = R[:, :2] - TR[:, :2]
    full = np.sqrt(np.sum(dR * dR, axis=(0, 1)))
    if geom.kind == "analytic6":
        dp = p - Tt
        return np.sqrt(dot(dp, dp)), full, full
    a_f = np.linalg.solve(geom.M, np.append(geom.A, 1.0))[:3]
    if geom.kind == "analytic5_yaw":  # the ankle point, yaw and pitch held; the roll as it comes
        dp = _matvec(R, a_f) + p - (_matvec(TR, a_f) + Tt)
        roll, rest = foot_roll(geom, q, TR, R)
        return np.sqrt(dot(dp, dp)), rest, rest + np.abs(roll)
    n_f = geom.sole_normal
    dp = _matvec(R, a_f) + p - (_matvec(TR, a_f) + Tt)
    dn = _matvec(R, n_f) - _matvec(TR, n_f)
    return np.sqrt(dot(dp, dp)), np.sqrt(dot(dn, dn)), full


def solve_analytic(
    geom: LegGeometry, T: np.ndarray, ref: np.ndarray, tol: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Solve ``T_root_foot`` targets ``T`` ``(N, 4, 4)``.

    Targets that the greedy root choice does not solve (and, for 5-DoF legs, whose full
    orientation it does not match although another root might) are retried over all roots.

    Returns:
        ``q (N, n)``, ``ok (N,)``, position error ``(N,)`` [m], rotation error ``(N,)``.
    """
    solver = {"analytic6": _solve6, "analytic5": _solve5, "analytic5_yaw": _solve5y}[geom.kind]
    Minv = np.linalg.inv(geom.M)
    TR = np.ascontiguousarray(np.transpose(T[:, :3, :3], (1, 2, 0)))
    Tt = np.ascontiguousarray(T[:, :3, 3].T)
    GR = np.einsum("ijn,jk->ikn", TR, Minv[:3, :3], optimize=False)
    Gt = _matvec(TR, Minv[:3, 3]) + Tt
    finite = np.isfinite(geom.lower)[:, None]

    def accept(q, valid, ep, er):
        inside = (q >= geom.lower[:, None] - 1e-12) & (q <= geom.upper[:, None] + 1e-12)
        return valid & np.all(inside | ~finite, axis=0) & (ep < tol) & (er < tol)

    q, valid, cs = solver(geom, GR, Gt, ref)
    ep, er, full = _errors(geom, q, TR, Tt, cs)
    ok = accept(q, valid, ep, er)
    retry = np.flatnonzero(~ok | (full >= tol))
    for force in itertools.product((1, -1), repeat=3):
        if retry.size == 0:
            break
        qb, vb, csb = solver(geom, GR[..., retry], Gt[:, retry], ref, force)
        eb, rb, fb = _errors(geom, qb, TR[..., retry], Tt[:, retry], csb)
        better = accept(qb, vb, eb, rb) & (~ok[retry] | (fb < full[retry]))
        idx = retry[better]
        q[:, idx], ep[idx], er[idx], full[idx], ok[idx] = (
            qb[:, better],
            eb[better],
            rb[better],
            fb[better],
            True,
        )
        retry = retry[~better | (fb >= tol)]
    return q.T, ok, ep, er
