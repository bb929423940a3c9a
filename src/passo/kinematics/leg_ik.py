"""Leg inverse kinematics for a humanoid: analytic when the geometry allows, numerical otherwise.

:meth:`LegIK.for_leg` reads a leg from a robot's :class:`~passo.robot.HumanoidSpec`, recognizes
its structure from the URDF's geometry (:mod:`passo.kinematics.leg_structure`) and picks

* ``"analytic6"`` — Kajita's closed form for 6-DoF legs with intersecting hip axes,
* ``"analytic5"`` — the reduced closed form for 5-DoF legs without hip yaw (the foot's yaw
  follows the pelvis: position of the ankle centre and the sole normal are matched),
* ``"analytic5_yaw"`` — the closed form for 5-DoF legs with hip yaw and no ankle roll (the
  ankle point, the foot's yaw and pitch are matched; the foot's roll follows the leg and
  :attr:`LegIKSolution.roll` says how far it is from the target's),
* ``"numerical"`` — Kajita's damped Newton–Raphson on the leg's screw axes, compiled and
  warm-started along the batch (:mod:`passo.kinematics.leg_ik_numba`), when the structure does
  not match; :attr:`LegIK.reason` says why.

Targets are ``T_pelvis_foot`` (the foot frame in the pelvis frame), one or a batch.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import pinocchio as pin

from passo.errors import InvalidArgument, UnknownName
from passo.kinematics._model import model_of
from passo.kinematics.leg_ik_analytic import fk_batch, foot_roll, solve_analytic
from passo.kinematics.leg_ik_numba import refine_weighted_batch, solve_numerical_batch
from passo.kinematics.leg_structure import HOLDS, LegGeometry, leg_geometry


@dataclass(frozen=True)
class LegIKSolution:
    """Detailed outcome of :meth:`LegIK.solve_detailed`.

    Attributes:
        q: ``(N, n_leg)`` joint angles in ``LegIK.joints`` order [rad].
        ok: ``(N,)`` reached within ``tol`` and inside the joint limits.
        position_error: ``(N,)`` [m] (the ankle centre for ``analytic5``, the foot frame else).
        rotation_error: ``(N,)`` Frobenius norm of the rotation error (sole normal error for
            ``analytic5``).
        kind: the solver used.
        roll: ``(N,)`` for ``analytic5_yaw``: the foot's roll still to turn to reach the target
            [rad] (about the hip roll axis after the hip yaw), which that leg cannot hold;
            ``None`` for the other solvers.
    """

    q: np.ndarray
    ok: np.ndarray
    position_error: np.ndarray
    rotation_error: np.ndarray
    kind: str
    roll: np.ndarray | None = None


def as_transforms(T: Any) -> np.ndarray:
    """``(N, 4, 4)`` homogeneous matrices from a ``pin.SE3``, a list of them, ``(4,4)`` or ``(N,4,4)``."""
    if isinstance(T, pin.SE3):
        return T.homogeneous[None]
    if isinstance(T, (list, tuple)) and T and isinstance(T[0], pin.SE3):
        return np.stack([t.homogeneous for t in T])
    arr = np.asarray(T, dtype=float)
    if arr.shape == (4, 4):
        arr = arr[None]
    if arr.ndim != 3 or arr.shape[1:] != (4, 4):
        raise InvalidArgument(
            f"foot targets must be SE3, (4, 4) or (N, 4, 4); got shape {arr.shape}"
        )
    if not np.all(np.isfinite(arr)):
        raise InvalidArgument("foot targets contain NaN or infinite values")
    return arr


class LegIK:
    """Inverse kinematics of one leg: ``T_pelvis_foot`` → leg joint angles, batched.

    Build with :meth:`for_leg` (a passo ``Robot``) or :meth:`from_chain` (any pinocchio model).
    """

    def __init__(
        self,
        model: pin.Model,
        geometry: LegGeometry,
        root_frame: str,
        foot_frame: str,
        *,
        q_reference: np.ndarray | None = None,
        tol: float = 1e-8,
    ) -> None:
        self.model = model
        self.geometry = geometry
        self.root_frame = root_frame
        self.foot_frame = foot_frame
        self.tol = float(tol)
        self.max_iterations = 60  # numerical legs: Newton steps per target (2–4 when warm)
        n = len(geometry.joints)
        if q_reference is None:  # the middle of the joint limits (0 where there are none)
            finite = np.isfinite(geometry.lower) & np.isfinite(geometry.upper)
            mid = 0.5 * (geometry.lower + geometry.upper)
            q_reference = np.where(finite, mid, 0.0)
        self.q_reference = np.asarray(q_reference, float).reshape(n)

    @classmethod
    def for_leg(cls, robot: Any, side: str, *, tol: float = 1e-8) -> LegIK:
        """The IK of ``robot.humanoid.legs[side]``, targets in the pelvis frame.

        Raises:
            UnknownName: ``side`` is not a leg of the robot.
        """
        humanoid = getattr(robot, "humanoid", None)
        if humanoid is None:
            raise InvalidArgument(
                "LegIK.for_leg needs a passo Robot (with .humanoid); "
                "use LegIK.from_chain for a bare pinocchio model"
            )
        if side not in humanoid.legs:
            raise UnknownName("leg", side, humanoid.legs.keys())
        leg = humanoid.legs[side]
        model = model_of(robot)
        normal = None
        T_fs = getattr(leg, "T_foot_sole", None)
        if isinstance(T_fs, pin.SE3):
            normal = T_fs.rotation[:, 2]
        ref = None
        standing = getattr(humanoid, "standing", None)
        if standing:
            ref = np.array([float(standing.get(j, 0.0)) for j in leg.joints])
        return cls.from_chain(
            model,
            leg.joints,
            humanoid.pelvis,
            leg.foot_frame,
            sole_normal=normal,
            q_reference=ref,
            tol=tol,
        )

    @classmethod
    def from_chain(
        cls,
        model: pin.Model,
        joints: Sequence[str],
        root_frame: str,
        foot_frame: str,
        *,
        sole_normal: np.ndarray | None = None,
        q_reference: np.ndarray | None = None,
        tol: float = 1e-8,
    ) -> LegIK:
        """The IK of the chain ``joints`` from ``root_frame`` to ``foot_frame`` of any model."""
        model = model_of(model)
        geom = leg_geometry(model, joints, root_frame, foot_frame, sole_normal=sole_normal)
        return cls(model, geom, root_frame, foot_frame, q_reference=q_reference, tol=tol)

    @property
    def kind(self) -> str:
        """``"analytic6"``, ``"analytic5"``, ``"analytic5_yaw"`` or ``"numerical"``."""
        return self.geometry.kind

    @property
    def holds(self) -> str:
        """What the solver matches of a target (:data:`passo.kinematics.leg_structure.HOLDS`)."""
        return HOLDS[self.kind]

    @property
    def reason(self) -> str:
        """Why the numerical solver is used (empty for the analytic ones)."""
        return self.geometry.reason

    @property
    def joints(self) -> tuple[str, ...]:
        return self.geometry.joints

    def fk(self, q_leg: Any) -> np.ndarray:
        """``T_pelvis_foot`` ``(N, 4, 4)`` for leg angles ``(N, n_leg)`` (batched, numpy)."""
        q = np.atleast_2d(np.asarray(q_leg, dtype=float))
        R, p = fk_batch(self.geometry, np.ascontiguousarray(q.T))
        T = np.zeros((q.shape[0], 4, 4))
        T[:, :3, :3] = np.transpose(R, (2, 0, 1))
        T[:, :3, 3] = p.T
        T[:, 3, 3] = 1.0
        return T

    def solve(self, T_pelvis_foot: Any) -> tuple[np.ndarray, np.ndarray]:
        """Leg angles for targets ``T_pelvis_foot`` (SE3, ``(4,4)`` or ``(N,4,4)``).

        Returns:
            ``(q_leg (N, n_leg), ok (N,))``; ``ok`` is False for targets out of reach or only
            reachable outside the joint limits (their ``q_leg`` is the best attempt).
        """
        sol = self.solve_detailed(T_pelvis_foot)
        return sol.q, sol.ok

    def solve_detailed(self, T_pelvis_foot: Any, *, chunk: int = 8192) -> LegIKSolution:
        """Like :meth:`solve`, with residuals and the solver used."""
        T = as_transforms(T_pelvis_foot)
        if self.kind == "numerical":
            return self._solve_numerical(T)
        n, N = len(self.joints), T.shape[0]
        q, ok = np.empty((N, n)), np.empty(N, dtype=bool)
        ep, er = np.empty(N), np.empty(N)
        for s in range(0, N, chunk):
            sl = slice(s, min(N, s + chunk))
            q[sl], ok[sl], ep[sl], er[sl] = solve_analytic(
                self.geometry, T[sl], self.q_reference, self.tol
            )
        roll = None
        if self.kind == "analytic5_yaw":
            R = np.transpose(self.fk(q)[:, :3, :3], (1, 2, 0))
            roll = foot_roll(self.geometry, q.T, np.transpose(T[:, :3, :3], (1, 2, 0)), R)[0]
        return LegIKSolution(q, ok, ep, er, self.kind, roll)

    def _solve_numerical(self, T: np.ndarray) -> LegIKSolution:
        """Compiled damped Newton on the leg's screw axes (:mod:`passo.kinematics.leg_ik_numba`),
        the targets in order, each warm-started from the previous one."""
        g = self.geometry
        q, ok, ep, er = solve_numerical_batch(
            np.ascontiguousarray(g.omega, dtype=float), np.ascontiguousarray(g.point, dtype=float),
            np.ascontiguousarray(g.M, dtype=float), np.asarray(g.lower, dtype=float),
            np.asarray(g.upper, dtype=float), self.q_reference, np.ascontiguousarray(T, dtype=float),
            self.tol, self.max_iterations)
        return LegIKSolution(q, ok, ep, er, "numerical")

    def refine(self, q_leg: Any, T_pelvis_foot: Any, *, rotation_weight: float = 1.0, damping: float = 1e-4,
               iterations: int = 100) -> np.ndarray:
        """Leg angles inside the limits that come closest to the targets, from ``q_leg (N, n)``.

        Projected Levenberg–Marquardt (compiled, :func:`~passo.kinematics.leg_ik_numba.refine_weighted_batch`)
        on the foot's position and, weighted by ``rotation_weight``, its orientation: for
        targets only reachable outside the limits, e.g. a swinging foot whose sole may tilt.
        """
        g = self.geometry
        q0 = np.ascontiguousarray(np.atleast_2d(np.asarray(q_leg, dtype=float)))
        w = np.r_[np.ones(3), np.full(3, float(rotation_weight))]
        return refine_weighted_batch(
            np.ascontiguousarray(g.omega, dtype=float), np.ascontiguousarray(g.point, dtype=float),
            np.ascontiguousarray(g.M, dtype=float), np.asarray(g.lower, dtype=float),
            np.asarray(g.upper, dtype=float), q0, np.ascontiguousarray(as_transforms(T_pelvis_foot)),
            w, float(damping), int(iterations))

    def __repr__(self) -> str:
        return f"LegIK(kind={self.kind!r}, joints={list(self.joints)}, foot={self.foot_frame!r})"
