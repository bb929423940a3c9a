"""Numerical inverse kinematics: Kajita's Newton–Raphson and damped least squares (thesis §7.3).

Kajita et al., *Introduction to Humanoid Robotics* (2014), §2.5.4–2.5.5. For targets
``T_ref`` of frames (and/or a reference CoM ``c_ref``) the error vector stacks, per frame,

    e = [ p_ref − p ;  R · log(Rᵀ R_ref) ]         (position [m], rotation vector [rad], world axes)

and ``c_ref − c`` for the CoM; Kajita's error measure is ``‖e‖`` and the iteration stops when
``‖e‖ < tol`` (1e-6 in the book). Each step moves the selected coordinates by

    Newton–Raphson:        Δq = λ J⁺ e                 (λ: Kajita's step factor, J⁺ = J⁻¹ if square)
    damped least squares:  Δq = λ (JᵀJ + μ I)⁻¹ Jᵀ e,  μ = μ₀ + ‖e‖²  (Levenberg–Marquardt,
                                                            Sugihara 2011, robust at singular poses)

with ``J`` the world-aligned Jacobians of the targets (``J_com`` for the CoM) restricted to the
chosen joints (and the floating base when ``free_base``). Newton falls back to the damped step
when ``J`` is (near) singular. Joint limits are respected by projecting ``q`` back into
``[lower, upper]`` after each step. The library offers the pieces (FK, Jacobians); the loop is
the book's, written here because it is a dozen lines and keeps the book's error measure.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import pinocchio as pin

from passo.errors import InvalidArgument
from passo.kinematics._model import (
    check_q,
    data_of,
    frame_id,
    has_free_flyer,
    joint_table,
    model_of,
)
from passo.kinematics.forward import WORLD_ALIGNED
from passo.kinematics.velocity import joint_velocity_indices


@dataclass(frozen=True)
class FrameTarget:
    """A world pose (or position) a frame should reach.

    Attributes:
        frame: frame name.
        pose: ``pin.SE3`` target ``T_world_frame``, or a ``(3,)`` position (position only).
        weight: scales this target's rows of ``e`` and ``J`` (≥ 0).
    """

    frame: str
    pose: Any
    weight: float = 1.0

    def __post_init__(self) -> None:
        if not self.weight >= 0:
            raise InvalidArgument(f"FrameTarget weight must be ≥ 0, got {self.weight}")
        if not isinstance(self.pose, pin.SE3):
            p = np.asarray(self.pose, dtype=float).reshape(-1)
            if p.shape != (3,) or not np.all(np.isfinite(p)):
                raise InvalidArgument(
                    "FrameTarget pose must be a pin.SE3 or a finite (3,) position"
                )
            object.__setattr__(self, "pose", p)

    @property
    def position_only(self) -> bool:
        return not isinstance(self.pose, pin.SE3)


@dataclass(frozen=True)
class ComTarget:
    """A world position ``p_world_com`` the centre of mass should reach.

    Attributes:
        position: ``(3,)`` [m]; give ``axes=(0, 1)`` to constrain only its horizontal part.
        weight: scales the CoM rows (≥ 0).
        axes: which components of the CoM are constrained.
    """

    position: Any
    weight: float = 1.0
    axes: tuple[int, ...] = (0, 1, 2)

    def __post_init__(self) -> None:
        p = np.asarray(self.position, dtype=float).reshape(-1)
        if p.shape != (3,) or not np.all(np.isfinite(p)):
            raise InvalidArgument("ComTarget position must be a finite (3,) vector")
        if not self.weight >= 0:
            raise InvalidArgument(f"ComTarget weight must be ≥ 0, got {self.weight}")
        if not self.axes or any(a not in (0, 1, 2) for a in self.axes):
            raise InvalidArgument(f"ComTarget axes must be a subset of (0, 1, 2), got {self.axes}")
        object.__setattr__(self, "position", p)


@dataclass(frozen=True)
class IKOptions:
    """Options of :func:`solve_ik` (defaults from Kajita's book where it gives them).

    Attributes:
        method: ``"newton"`` (Kajita's Newton–Raphson) or ``"dls"`` (damped least squares).
        step: step factor λ in (0, 1] (Kajita's listing uses 0.5; 1.0 converges quadratically).
        damping: μ₀ of the damped step [same units as ``‖e‖²``].
        tol: stop when Kajita's error measure ``‖e‖`` is below this.
        max_iterations: give up after this many steps.
        respect_limits: project onto the joint limits after every step.
    """

    method: str = "newton"
    step: float = 1.0
    damping: float = 1e-8
    tol: float = 1e-6
    max_iterations: int = 100
    respect_limits: bool = True

    def __post_init__(self) -> None:
        if self.method not in ("newton", "dls"):
            raise InvalidArgument(f"IK method must be 'newton' or 'dls', got {self.method!r}")
        if not 0.0 < self.step <= 1.0:
            raise InvalidArgument(f"IK step λ must be in (0, 1], got {self.step}")
        if not self.damping >= 0.0:
            raise InvalidArgument(f"IK damping must be ≥ 0, got {self.damping}")
        if not self.tol > 0.0:
            raise InvalidArgument(f"IK tol must be > 0, got {self.tol}")
        if self.max_iterations < 1:
            raise InvalidArgument(f"IK max_iterations must be ≥ 1, got {self.max_iterations}")


@dataclass(frozen=True)
class IKResult:
    """Outcome of :func:`solve_ik`.

    Attributes:
        success: ``residual < tol``.
        q: ``(nq,)`` final configuration (the best one found when not successful).
        iterations: steps taken.
        residual: Kajita's error measure ``‖e‖`` at ``q``.
        message: what happened, in words.
    """

    success: bool
    q: np.ndarray
    iterations: int
    residual: float
    message: str = field(default="")


def _columns(model: pin.Model, joints: Sequence[str] | None, free_base: bool) -> np.ndarray:
    if joints is None:
        start = 6 if has_free_flyer(model) else 0
        cols = np.arange(start, model.nv)
    else:
        cols = joint_velocity_indices(model, joints)
    if free_base:
        if not has_free_flyer(model):
            raise InvalidArgument("free_base=True needs a model with a free-flyer root joint")
        cols = np.concatenate([np.arange(6), cols[cols >= 6]])
    if cols.size == 0:
        raise InvalidArgument("no coordinates to move: give joints or free_base=True")
    return cols


def _limits(model: pin.Model, cols: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """q-indices, lower and upper bounds of the 1-nq joints among ``cols``."""
    table = joint_table(model)
    one = (table.nq == 1) & (table.nv == 1) & np.isin(table.idx_v, cols)
    one[0] = False
    qi = table.idx_q[one]
    lo, hi = model.lowerPositionLimit[qi], model.upperPositionLimit[qi]
    keep = np.isfinite(lo) & np.isfinite(hi) & (lo < hi)
    return qi[keep], lo[keep], hi[keep]


def _error_and_jacobian(
    model: pin.Model, d: pin.Data, q: np.ndarray, targets: Sequence[Any], fids: list[int]
) -> tuple[np.ndarray, np.ndarray]:
    if len(targets) == 1 and fids[0] >= 0:  # one frame: FK and Jacobian of its chain only
        J = pin.computeFrameJacobian(model, d, q, fids[0], WORLD_ALIGNED)
        return _frame_rows(targets[0], d.oMf[fids[0]], J)
    pin.computeJointJacobians(model, d, q)
    errs, jacs = [], []
    for t, fid in zip(targets, fids):
        if isinstance(t, ComTarget):
            J = pin.jacobianCenterOfMass(model, d, q, False)
            ax = list(t.axes)
            errs.append(t.weight * (t.position - d.com[0])[ax])
            jacs.append(t.weight * J[ax])
            continue
        oMf = pin.updateFramePlacement(model, d, fid)
        e, J = _frame_rows(t, oMf, pin.getFrameJacobian(model, d, fid, WORLD_ALIGNED))
        errs.append(e)
        jacs.append(J)
    return np.concatenate(errs), np.vstack(jacs)


def _frame_rows(t: FrameTarget, oMf: pin.SE3, J: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Kajita's error ``[p_ref − p; R log(Rᵀ R_ref)]`` and Jacobian rows of one frame target."""
    if t.position_only:
        return t.weight * (t.pose - oMf.translation), t.weight * J[:3]
    R = oMf.rotation
    e = np.empty(6)
    e[:3] = t.pose.translation - oMf.translation
    e[3:] = R @ pin.log3(R.T @ t.pose.rotation)
    if t.weight != 1.0:
        return t.weight * e, t.weight * J
    return e, J


_PREPARED: dict[tuple, tuple] = {}


def _prepare(model: pin.Model, joints: Sequence[str] | None, free_base: bool) -> tuple:
    """Columns and joint limits of a (model, joints, free_base) problem, cached."""
    key = (id(model), None if joints is None else tuple(joints), free_base)
    hit = _PREPARED.get(key)
    if hit is not None and hit[0] is model:
        return hit[1:]
    cols = _columns(model, joints, free_base)
    lim = _limits(model, cols)
    if len(_PREPARED) > 256:
        _PREPARED.clear()
    _PREPARED[key] = (model, cols, *lim)
    return (cols, *lim)


def solve_ik(
    robot: Any,
    q0: Any,
    targets: FrameTarget | ComTarget | Sequence[FrameTarget | ComTarget],
    *,
    joints: Sequence[str] | None = None,
    free_base: bool = False,
    options: IKOptions | None = None,
    data: pin.Data | None = None,
) -> IKResult:
    """Solve for ``q`` so that every target is reached (Kajita's numerical IK, several targets).

    Args:
        robot: a passo ``Robot`` or a ``pin.Model``.
        q0: ``(nq,)`` initial guess (also fixes every coordinate that is not moved).
        targets: one or more :class:`FrameTarget` / :class:`ComTarget` (e.g. both feet and the
            CoM for whole-body use).
        joints: names of the joints the solver may move; ``None`` = every actuated joint.
        free_base: also move the floating base (needed when feet and CoM are all targets).
        options: :class:`IKOptions`.
        data: optional ``pin.Data`` to work in.

    Returns:
        :class:`IKResult`; ``success`` is False (with the reason in ``message``) when the
        residual stays above ``tol`` — an unreachable target is reported, not clamped silently.
    """
    opts = options or IKOptions()
    model = model_of(robot)
    d = data_of(model, data)
    q = check_q(model, q0).copy()
    tlist = [targets] if isinstance(targets, (FrameTarget, ComTarget)) else list(targets)
    if not tlist:
        raise InvalidArgument("solve_ik needs at least one target")
    for t in tlist:
        if not isinstance(t, (FrameTarget, ComTarget)):
            raise InvalidArgument(
                f"IK targets must be FrameTarget or ComTarget, got {type(t).__name__}"
            )
    fids = [-1 if isinstance(t, ComTarget) else frame_id(model, t.frame) for t in tlist]
    cols, lim_q, lim_lo, lim_hi = _prepare(model, joints, free_base)
    clamp = opts.respect_limits and lim_q.size > 0
    if clamp:
        q[lim_q] = np.minimum(np.maximum(q[lim_q], lim_lo), lim_hi)
    dv = np.zeros(model.nv)
    best_q, best_err = q.copy(), np.inf
    stall = 0
    for it in range(opts.max_iterations + 1):
        e, J = _error_and_jacobian(model, d, q, tlist, fids)
        err = float(np.sqrt(e @ e))
        stall = 0 if err < 0.999 * best_err else stall + 1
        if err < best_err:
            best_q, best_err = q.copy(), err
        if err < opts.tol:
            return IKResult(True, q, it, err, f"converged in {it} iterations")
        if it == opts.max_iterations or stall >= 20:
            break
        Jc = J[:, cols]
        step = None
        if opts.method == "newton":
            try:
                if Jc.shape[0] == Jc.shape[1]:
                    step = np.linalg.solve(Jc, e)
                else:
                    step = np.linalg.lstsq(Jc, e, rcond=1e-10)[0]
                if not step @ step < 1e6:  # also catches NaN: (near) singular J
                    step = None
            except np.linalg.LinAlgError:
                step = None
        if step is None:
            mu = opts.damping + err * err
            step = np.linalg.solve(Jc.T @ Jc + mu * np.eye(cols.size), Jc.T @ e)
        dv[:] = 0.0
        dv[cols] = opts.step * step
        q = pin.integrate(model, q, dv)
        if clamp:
            q[lim_q] = np.minimum(np.maximum(q[lim_q], lim_lo), lim_hi)
    at_limit = ""
    if opts.respect_limits and lim_q.size:
        near = np.isclose(best_q[lim_q], lim_lo) | np.isclose(best_q[lim_q], lim_hi)
        if near.any():
            at_limit = f"; {int(near.sum())} joint(s) at their limits"
    return IKResult(
        False,
        best_q,
        it,
        best_err,
        f"did not converge: residual {best_err:.3g} ≥ tol {opts.tol:g} after {it} iterations"
        f"{at_limit}; the target may be out of reach",
    )
