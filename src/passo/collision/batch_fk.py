"""Forward kinematics of many configurations at once, vectorized over the batch.

pinocchio's ``forwardKinematics`` is one configuration per call; through Python that is a loop
of a few microseconds per configuration, which is most of the cost of a batched collision
check. Here the kinematic tree is walked once, joint by joint in pinocchio's order (parents
first), and each joint's placement is computed for the whole batch with numpy::

    oMᵢ(q) = oM_parent(i) · jointPlacementᵢ · Mᵢ(qᵢ)

with ``Mᵢ`` the joint's motion: a rotation about its axis (Rodrigues,
``R = cI + sK + (1 − c)aaᵀ``), a translation along it, the free-flyer's ``(p, quaternion xyzw)``,
the planar joint's ``(x, y, cos, sin)``, the spherical joint's quaternion. Models with joint
kinds not listed (mimic, composite, helical…) fall back to pinocchio per configuration, so the
answer is always pinocchio's (tests compare them).
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pinocchio as pin

_ROT_AXES = {"X": (1.0, 0.0, 0.0), "Y": (0.0, 1.0, 0.0), "Z": (0.0, 0.0, 1.0)}


def _quat_to_R(qx: np.ndarray, qy: np.ndarray, qz: np.ndarray, qw: np.ndarray) -> np.ndarray:
    """``(3, 3, N)`` rotation matrices of quaternions ``(x, y, z, w)`` (normalized here)."""
    n = np.sqrt(qx * qx + qy * qy + qz * qz + qw * qw)
    x, y, z, w = qx / n, qy / n, qz / n, qw / n
    return np.stack([
        np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)]),
        np.stack([2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)]),
        np.stack([2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]),
    ])


def _rodrigues_terms(axis: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(aaᵀ, I − aaᵀ, K)``: ``R(θ) = aaᵀ + cos θ (I − aaᵀ) + sin θ K`` about unit ``axis``."""
    a = np.asarray(axis, dtype=float)
    a = a / np.linalg.norm(a)
    K = np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
    aa = np.outer(a, a)
    return aa, np.eye(3) - aa, K


def _mul_soa(A: np.ndarray, B: np.ndarray) -> np.ndarray:
    """``A @ B`` for stacks stored as ``(3, 3, N)`` (structure of arrays: fast for 3×3)."""
    C = A[:, 0, None, :] * B[None, 0, :, :]
    C += A[:, 1, None, :] * B[None, 1, :, :]
    C += A[:, 2, None, :] * B[None, 2, :, :]
    return C


def mul_const(A: np.ndarray, M: np.ndarray) -> np.ndarray:
    """``A @ M`` for a ``(3, 3, N)`` stack ``A`` and a constant ``(3, 3)`` matrix ``M`` (BLAS)."""
    return np.matmul(M.T[None].astype(A.dtype), A)


def apply_const(A: np.ndarray, v: np.ndarray) -> np.ndarray:
    """``A @ v`` for a ``(3, 3, N)`` stack and a constant ``(3,)`` vector → ``(3, N)``."""
    return np.einsum("ikn,k->in", A, v.astype(A.dtype))


def _apply_soa(A: np.ndarray, v: np.ndarray) -> np.ndarray:
    """``A @ v`` for a ``(3, 3, N)`` stack and ``(3, N)`` vectors → ``(3, N)``."""
    return A[:, 0] * v[0] + A[:, 1] * v[1] + A[:, 2] * v[2]


class BatchKinematics:
    """Joint placements of a batch of configurations.

    Args:
        model: a pinocchio model.
        dtype: float type of the results (``np.float32`` halves memory traffic).

    Attributes:
        vectorized: False when some joint kind is not handled and pinocchio is looped over.
    """

    def __init__(self, model: pin.Model, dtype: Any = np.float64) -> None:
        self.model = model
        self.dtype = np.dtype(dtype)
        self._data = model.createData()
        self._plan: list[tuple[int, int, str, np.ndarray, int, np.ndarray, np.ndarray]] = []
        self.vectorized = True
        self._identity = [True] * model.njoints  # joint placement without rotation
        self._aligned = [-1] * model.njoints  # index of the coordinate axis a joint turns about
        for i in range(1, model.njoints):
            j = model.joints[i]
            kind, axis = self._kind(j)
            if kind == "unsupported":
                self.vectorized = False
            M = model.jointPlacements[i]
            self._identity[i] = bool(np.allclose(M.rotation, np.eye(3)))
            hits = np.flatnonzero(np.abs(axis) > 1 - 1e-12)
            self._aligned[i] = int(hits[0]) if len(hits) == 1 else -1
            self._plan.append(
                (i, int(model.parents[i]), kind, axis, int(j.idx_q), M.rotation.astype(self.dtype),
                 M.translation.astype(self.dtype))
            )

    @staticmethod
    def _kind(j: Any) -> tuple[str, np.ndarray]:
        name = j.shortname()
        tail = name[len("JointModel"):]
        if tail == "FreeFlyer":
            return "free", np.zeros(3)
        if tail in ("RX", "RY", "RZ"):
            return "revolute", np.array(_ROT_AXES[tail[1]])
        if tail in ("RUBX", "RUBY", "RUBZ"):
            return "continuous", np.array(_ROT_AXES[tail[3]])
        if tail == "RevoluteUnaligned":
            return "revolute", np.asarray(j.extract().axis, dtype=float)
        if tail == "RevoluteUnboundedUnaligned":
            return "continuous", np.asarray(j.extract().axis, dtype=float)
        if tail in ("PX", "PY", "PZ"):
            return "prismatic", np.array(_ROT_AXES[tail[1]])
        if tail == "PrismaticUnaligned":
            return "prismatic", np.asarray(j.extract().axis, dtype=float)
        if tail == "Planar":
            return "planar", np.zeros(3)
        if tail == "Spherical":
            return "spherical", np.zeros(3)
        if tail == "Translation":
            return "translation", np.zeros(3)
        return "unsupported", np.zeros(3)

    def joint_placements(self, Q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """World placements of every joint for each row of ``Q`` (``(N, nq)``).

        Returns:
            ``R (njoints, 3, 3, N)`` and ``p (njoints, 3, N)`` — batch last (structure of
            arrays, so each 3×3 product is nine vector operations); joint 0 is the universe.
        """
        Q = np.asarray(Q)
        N = Q.shape[0]
        nj = self.model.njoints
        dt = self.dtype
        R = np.empty((nj, 3, 3, N), dtype=dt)
        p = np.empty((nj, 3, N), dtype=dt)
        R[0] = np.eye(3, dtype=dt)[:, :, None]
        p[0] = 0.0
        if not self.vectorized:
            for n in range(N):
                pin.forwardKinematics(self.model, self._data, np.asarray(Q[n], dtype=float))
                for i in range(1, nj):
                    R[i, :, :, n] = self._data.oMi[i].rotation
                    p[i, :, n] = self._data.oMi[i].translation
            return R, p
        Qt = np.ascontiguousarray(Q.T, dtype=dt)  # (nq, N)
        for i, parent, kind, axis, iq, Rj, pj in self._plan:
            Rp, pp = R[parent], p[parent]
            p0 = pp + apply_const(Rp, pj)
            if kind in ("revolute", "continuous"):
                if kind == "revolute":
                    c, s = np.cos(Qt[iq]), np.sin(Qt[iq])
                else:
                    n = np.sqrt(Qt[iq] ** 2 + Qt[iq + 1] ** 2)
                    c, s = Qt[iq] / n, Qt[iq + 1] / n
                R0 = Rp if self._identity[i] else mul_const(Rp, Rj)
                k = self._aligned[i]
                if k >= 0:  # axis-aligned: R0·Rq(θ) mixes two columns of R0
                    u, v = (k + 1) % 3, (k + 2) % 3
                    sg = np.sign(axis[k])
                    R[i, :, k] = R0[:, k]
                    R[i, :, u] = R0[:, u] * c + R0[:, v] * (sg * s)
                    R[i, :, v] = R0[:, v] * c - R0[:, u] * (sg * s)
                else:
                    A, B, K = _rodrigues_terms(axis)
                    R[i] = mul_const(R0, A)
                    R[i] += mul_const(R0, B) * c
                    R[i] += mul_const(R0, K) * s
                p[i] = p0
                continue
            R0 = mul_const(Rp, Rj)
            if kind == "prismatic":
                R[i] = R0
                p[i] = p0 + apply_const(R0, axis) * Qt[iq]
            elif kind in ("free", "translation"):
                R[i] = _mul_soa(R0, _quat_to_R(*Qt[iq + 3:iq + 7])) if kind == "free" else R0
                p[i] = p0 + _apply_soa(R0, Qt[iq:iq + 3])
            elif kind == "spherical":
                R[i] = _mul_soa(R0, _quat_to_R(*Qt[iq:iq + 4]))
                p[i] = p0
            else:  # planar: x, y, cos θ, sin θ about z
                n = np.sqrt(Qt[iq + 2] ** 2 + Qt[iq + 3] ** 2)
                c, s = Qt[iq + 2] / n, Qt[iq + 3] / n
                A, B, K = _rodrigues_terms(np.array([0.0, 0.0, 1.0]))
                R[i] = mul_const(R0, A) + mul_const(R0, B) * c + mul_const(R0, K) * s
                p[i] = p0 + R0[:, 0] * Qt[iq] + R0[:, 1] * Qt[iq + 1]
        return R, p

    @staticmethod
    def transform(R: np.ndarray, p: np.ndarray, points: np.ndarray) -> np.ndarray:
        """Points ``(S, 3)`` in one joint's frame → world ``(3, S, N)`` for that joint's ``R (3,3,N)``, ``p (3,N)``."""
        return np.matmul(points.astype(R.dtype)[None], R) + p[:, None, :]

    def points(self, Q: np.ndarray, joint: np.ndarray, p_joint: np.ndarray) -> np.ndarray:
        """World positions ``(N, S, 3)`` of points ``p_joint (S, 3)`` fixed to joints ``joint (S,)``."""
        R, p = self.joint_placements(Q)
        out = np.empty((3, len(joint), Q.shape[0]), dtype=self.dtype)
        for j in np.unique(joint):
            sel = np.flatnonzero(joint == j)
            out[:, sel] = self.transform(R[j], p[j], p_joint[sel])
        return out.transpose(2, 1, 0)
