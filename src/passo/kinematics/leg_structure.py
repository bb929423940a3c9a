"""Recognize a leg's kinematic structure from the URDF's geometry (axes and offsets), any naming.

The analytic solvers work on the product-of-exponentials form of the leg (Brockett 1984;
Murray, Li & Sastry 1994, ch. 3) in the pelvis (root) frame at the reference configuration
(all joints at zero):

    T_root_foot(θ) = e^{ξ̂₁θ₁} ⋯ e^{ξ̂ₙθₙ} M,     ξᵢ = (−ωᵢ × rᵢ, ωᵢ),

where ``ωᵢ`` is joint ``i``'s unit axis and ``rᵢ`` a point on it, both read from pinocchio's
joint placements and motion subspaces, never from joint names. The structure is:

* ``"analytic6"`` — 6 revolute joints, axes 1–3 meet in one point ``H`` (hip centre) and axes
  5–6 meet in one point ``A`` (ankle centre): Kajita's leg (thesis eq. 7.5–7.16) with any link
  offsets, axis directions or zero positions.
* ``"analytic5"`` — 5 revolute joints, axes 1–2 meet in ``H`` and axes 4–5 in ``A`` (Robovie-X:
  no hip yaw, the foot's yaw follows the pelvis).
* ``"analytic5_yaw"`` — 5 revolute joints, axes 1–3 meet in ``H`` and axes 3–5 are parallel
  (hip yaw, roll and pitch, knee, ankle pitch: no ankle roll, the foot's roll follows the leg);
  ``A`` is the point of the ankle axis nearest the foot frame's origin.
* ``"numerical"`` — anything else (e.g. a hip yaw axis that misses the hip roll/pitch axes, or a
  redundant 7-joint leg).

The patterns are tried in turn for the leg's joint count; what each solver holds is
:data:`HOLDS`.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from passo.errors import InvalidArgument
from passo.kinematics._model import frame_id, joint_id

GEOMETRY_TOL = 1e-7  # [m] and [rad]: how close axes must come to count as meeting

# joints per leg -> [(kind, hip axes that meet, knee, ankle axes that meet)]; an ankle of one
# axis needs that axis, the knee and the hip's last axis parallel
PATTERNS = {
    6: [("analytic6", [0, 1, 2], 3, [4, 5])],
    5: [("analytic5", [0, 1], 2, [3, 4]), ("analytic5_yaw", [0, 1, 2], 3, [4])],
}
HOLDS = {
    "analytic6": "the foot's position and orientation",
    "analytic5": "the ankle centre and the sole normal; the foot's yaw follows the pelvis",
    "analytic5_yaw": "the ankle point, the foot's yaw and pitch; the foot's roll follows the leg",
    "numerical": "the foot's position and orientation where the joints can reach it",
}
"""What each solver matches of a target ``T_pelvis_foot``."""


@dataclass(frozen=True)
class LegGeometry:
    """A leg's screw axes at the reference configuration, in the root (pelvis) frame.

    Attributes:
        kind: ``"analytic6"``, ``"analytic5"``, ``"analytic5_yaw"`` or ``"numerical"``.
        reason: why ``kind`` is numerical (empty otherwise).
        joints: the leg's joint names, hip to ankle.
        q_index: each joint's index in the model's ``q``.
        omega: ``(n, 3)`` unit axes ``ωᵢ``.
        point: ``(n, 3)`` a point ``rᵢ`` on each axis.
        M: ``(4, 4)`` ``T_root_foot`` at the reference configuration.
        H: ``(3,)`` hip centre (axes meet) or NaN.
        A: ``(3,)`` ankle centre (axes meet; a point of the ankle axis for ``analytic5_yaw``) or NaN.
        lower, upper: ``(n,)`` joint limits [rad] (±inf when the URDF gives none).
        sole_normal: ``(3,)`` the sole's normal in the foot frame (used by the 5-DoF solver).
    """

    kind: str
    reason: str
    joints: tuple[str, ...]
    q_index: np.ndarray
    omega: np.ndarray
    point: np.ndarray
    M: np.ndarray
    H: np.ndarray
    A: np.ndarray
    lower: np.ndarray
    upper: np.ndarray
    sole_normal: np.ndarray


def _closest(
    p1: np.ndarray, w1: np.ndarray, p2: np.ndarray, w2: np.ndarray
) -> tuple[float, np.ndarray]:
    """Distance between two lines and the midpoint of their closest points (nan if parallel)."""
    n = np.cross(w1, w2)
    nn = float(n @ n)
    if nn < GEOMETRY_TOL**2:
        return np.inf, np.full(3, np.nan)
    d = p2 - p1
    t1 = np.cross(d, w2) @ n / nn
    t2 = np.cross(d, w1) @ n / nn
    c1, c2 = p1 + t1 * w1, p2 + t2 * w2
    return float(np.linalg.norm(c1 - c2)), 0.5 * (c1 + c2)


def _meet(
    point: np.ndarray, omega: np.ndarray, idx: Sequence[int], scale: float
) -> np.ndarray | None:
    """Common point of the axes ``idx`` (pairwise non-parallel), or None."""
    pts = []
    for a in range(len(idx)):
        for b in range(a + 1, len(idx)):
            dist, mid = _closest(point[idx[a]], omega[idx[a]], point[idx[b]], omega[idx[b]])
            if dist > GEOMETRY_TOL * max(1.0, scale):
                return None
            pts.append(mid)
    c = np.mean(pts, axis=0)
    if max(np.linalg.norm(p - c) for p in pts) > GEOMETRY_TOL * max(1.0, scale):
        return None
    return c


def _on_axis(x: np.ndarray, r: np.ndarray, w: np.ndarray, scale: float) -> bool:
    d = x - r
    return float(np.linalg.norm(d - w * (w @ d))) < 1e3 * GEOMETRY_TOL * max(1.0, scale)


def _parallel(omega: np.ndarray, idx: Sequence[int]) -> bool:
    return all(float(np.linalg.norm(np.cross(omega[idx[0]], omega[k]))) < 1e3 * GEOMETRY_TOL for k in idx[1:])


def _match(point: np.ndarray, omega: np.ndarray, M: np.ndarray, hip: list[int], knee: int, ankle: list[int],
           scale: float) -> tuple[np.ndarray | None, np.ndarray | None, str]:
    """Hip and ankle centres of one pattern, or ``(None, None, why not)``."""
    h = _meet(point, omega, hip, scale)
    if h is None:
        return None, None, f"the {len(hip)} hip joint axes do not meet in one point"
    if len(ankle) == 1:
        k = ankle[0]
        if not _parallel(omega, [hip[-1], knee, k]):
            return None, None, "the hip's last axis, the knee and the ankle axis are not parallel"
        d = M[:3, 3] - point[k]
        a = point[k] + omega[k] * float(omega[k] @ d)  # the ankle axis' point nearest the foot
    else:
        a = _meet(point, omega, ankle, scale)
        if a is None:
            return None, None, "the two ankle joint axes do not meet in one point"
    if _on_axis(h, point[knee], omega[knee], scale) or _on_axis(a, point[knee], omega[knee], scale):
        return None, None, "the hip or ankle centre lies on the knee axis"
    return h, a, ""


def leg_geometry(
    model: pin.Model,
    joints: Sequence[str],
    root_frame: str,
    foot_frame: str,
    *,
    sole_normal: np.ndarray | None = None,
) -> LegGeometry:
    """Read a leg's screw axes from the model at the reference configuration and classify it.

    Args:
        model: pinocchio model (free flyer or fixed base).
        joints: the leg's joints, hip to ankle (``LegSpec.joints``).
        root_frame: the frame targets are given in (the pelvis).
        foot_frame: the foot frame (``LegSpec.foot_frame``).
        sole_normal: the sole's normal in the foot frame (default: the foot's z axis).

    Raises:
        FrameNotFound: a joint or frame is missing.
        InvalidArgument: the joints are not a chain from the root to the foot.
    """
    data = model.createData()
    q_ref = pin.neutral(model)
    pin.forwardKinematics(model, data, q_ref)
    pin.updateFramePlacements(model, data)
    fr, ff = frame_id(model, root_frame), frame_id(model, foot_frame)
    T_w_root = data.oMf[fr]
    jids = [joint_id(model, j) for j in joints]
    if not jids:
        raise InvalidArgument("a leg needs at least one joint")
    foot_parent = model.frames[ff].parentJoint
    support = list(model.supports[foot_parent])
    pos = [support.index(j) if j in support else -1 for j in jids]
    if min(pos) < 0 or pos != sorted(pos):
        raise InvalidArgument(
            f"leg joints {list(joints)} are not a chain from hip to the foot frame {foot_frame!r}; "
            "list them hip to ankle"
        )
    root_joint = model.frames[fr].parentJoint
    if jids[0] in model.supports[root_joint]:
        raise InvalidArgument(f"root frame {root_frame!r} must be above the leg's first joint")
    between = [
        j for j in model.supports[model.parents[jids[0]]] if j not in model.supports[root_joint]
    ]
    if between:
        raise InvalidArgument(
            f"joints {[model.names[j] for j in between]} lie between the root frame "
            f"{root_frame!r} and the leg; give the frame of the link the leg hangs from"
        )
    gaps = [
        model.names[j]
        for j in support[support.index(jids[0]) : support.index(jids[-1]) + 1]
        if j not in jids and model.joints[j].nv > 0
    ]
    if gaps:
        raise InvalidArgument(
            f"the leg chain also moves through joints {gaps}; list every leg joint"
        )
    pin.computeJointJacobians(model, data, q_ref)
    n = len(jids)
    omega, point = np.zeros((n, 3)), np.zeros((n, 3))
    lower, upper = np.full(n, -np.inf), np.full(n, np.inf)
    q_index = np.zeros(n, dtype=int)
    revolute = True
    for k, jid in enumerate(jids):
        jm = model.joints[jid]
        if jm.nv != 1 or jm.nq != 1:
            revolute = False
            continue
        q_index[k] = jm.idx_q
        lo, hi = model.lowerPositionLimit[jm.idx_q], model.upperPositionLimit[jm.idx_q]
        if np.isfinite(lo) and np.isfinite(hi) and lo < hi:
            lower[k], upper[k] = lo, hi
        S = pin.getJointJacobian(model, data, jid, pin.ReferenceFrame.LOCAL)[:, jm.idx_v]
        if np.linalg.norm(S[:3]) > 1e-12 or abs(np.linalg.norm(S[3:]) - 1.0) > 1e-9:
            revolute = False
            continue
        oMi = data.oMi[jid]
        w_world = oMi.rotation @ S[3:]
        omega[k] = T_w_root.rotation.T @ w_world
        point[k] = T_w_root.actInv(pin.SE3(np.eye(3), oMi.translation)).translation
    M = (T_w_root.actInv(data.oMf[ff])).homogeneous
    normal = np.array([0.0, 0.0, 1.0]) if sole_normal is None else np.asarray(sole_normal, float)
    normal = normal / np.linalg.norm(normal)
    scale = float(np.linalg.norm(M[:3, 3])) or 1.0
    H = A = np.full(3, np.nan)
    kind, reason = "numerical", ""
    if not revolute:
        reason = "not every leg joint is a 1-DoF revolute joint"
    elif n in PATTERNS:
        reasons = []
        for name, hip, knee, ankle in PATTERNS[n]:
            h, a, why = _match(point, omega, M, hip, knee, ankle, scale)
            if h is not None and a is not None:
                kind, H, A = name, h, a
                break
            reasons.append(f"{name}: {why}")
        if kind == "numerical":
            reason = "; ".join(reasons)
    else:
        reason = f"the leg has {n} joints; the analytic solvers need 5 or 6"
    return LegGeometry(
        kind, reason, tuple(joints), q_index, omega, point, M, H, A, lower, upper, normal
    )
