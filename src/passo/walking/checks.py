"""Checks on a whole-body walk: multibody ZMP in the support polygon, collisions, joint limits.

The ZMP is recomputed from the joint trajectory alone (not taken from the plan): velocities
and accelerations by central finite differences on the configuration manifold
(``pin.difference``), then the multibody ZMP of the rate of change of the centroidal
momentum (:func:`passo.balance.zmp_multibody_trajectory`, thesis eq. 8.22–8.23), and its
signed distance to the support polygon of the feet the plan has in contact at that tick.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
import pinocchio as pin

from passo.balance import zmp_multibody_trajectory
from passo.walking.centroidal_plan import CentroidalPlan


@dataclass(frozen=True)
class ZmpCheck:
    """The multibody ZMP of a joint trajectory against the plan's support polygons.

    Attributes:
        zmp: ``(N, 2)`` multibody ZMP [m]. margin: ``(N,)`` signed distance to the support
        polygon [m] (> 0 inside). required: the margin asked for [m].
    """

    zmp: np.ndarray
    margin: np.ndarray
    required: float

    @property
    def min_margin(self) -> float:
        return float(np.min(self.margin))

    @property
    def fraction_outside(self) -> float:
        """Fraction of ticks with the ZMP outside the support polygon (margin < 0)."""
        return float(np.mean(self.margin < 0.0))

    @property
    def fraction_below_required(self) -> float:
        return float(np.mean(self.margin < self.required))

    @property
    def ok(self) -> bool:
        return bool(self.min_margin >= self.required)

    def to_json(self) -> dict[str, Any]:
        return {"zmp_margin_min_m": round(self.min_margin, 6), "zmp_margin_required_m": self.required,
                "zmp_fraction_outside": self.fraction_outside,
                "zmp_fraction_below_required": self.fraction_below_required, "zmp_ok": self.ok}


@dataclass(frozen=True)
class CollisionCheck:
    """Exact collision checks along the trajectory (every ``stride``-th tick and the last).

    Attributes:
        free: no checked tick collides. ticks_checked: how many. first_tick / first_time: the
        first colliding tick (-1 / NaN when free). pairs: colliding link pairs over all ticks.
    """

    free: bool
    ticks_checked: int
    first_tick: int
    first_time: float
    pairs: tuple[tuple[str, str], ...] = ()
    colliding_ticks: int = 0
    world: bool = False

    def to_json(self) -> dict[str, Any]:
        return {"collision_free": self.free, "collision_ticks_checked": self.ticks_checked,
                "collision_ticks": self.colliding_ticks, "collision_world_checked": self.world,
                "collision_first_time_s": None if self.free else round(self.first_time, 6),
                "collision_pairs": [list(p) for p in self.pairs]}


@dataclass(frozen=True)
class LimitCheck:
    """Joint position and velocity limits along the trajectory.

    Attributes:
        position_ok: every joint inside ``[lower, upper]``. velocity_ratio: the largest
        ``|Δq| / (v_max Δt)`` over joints and ticks (≤ 1 respects the velocity limits).
        worst_joint: the joint of that ratio.
    """

    position_ok: bool
    velocity_ratio: float
    worst_joint: str
    extra: dict[str, Any] = field(default_factory=dict)

    @property
    def ok(self) -> bool:
        return self.position_ok and self.velocity_ratio <= 1.0 + 1e-9

    def to_json(self) -> dict[str, Any]:
        return {"joint_position_ok": self.position_ok, "joint_velocity_ratio_max": round(self.velocity_ratio, 4),
                "joint_velocity_worst": self.worst_joint, "joint_limits_ok": self.ok}


def finite_differences(model: pin.Model, Q: np.ndarray, dt: float) -> tuple[np.ndarray, np.ndarray]:
    """``(V, A)`` ``(N, nv)`` by central differences of configurations ``Q (N, nq)`` on the manifold.

    ``v_i = (q_{i+1} ⊖ q_{i−1}) / 2Δt`` and ``a_i = ((q_{i+1} ⊖ q_i) − (q_i ⊖ q_{i−1})) / Δt²``
    (``⊖`` is ``pin.difference``); at the ends the missing neighbour is the end itself (the walk
    starts and ends at rest).
    """
    n = len(Q)
    steps = np.array([pin.difference(model, Q[i], Q[i + 1]) for i in range(n - 1)]) if n > 1 else np.zeros((0, model.nv))
    fwd = np.vstack([steps, np.zeros((1, model.nv))])
    bwd = np.vstack([np.zeros((1, model.nv)), steps])
    V = (fwd + bwd) / (2.0 * dt)
    A = (fwd - bwd) / dt**2
    return V, A


def check_zmp(robot: Any, plan: CentroidalPlan, Q: np.ndarray, required: float = 0.005) -> ZmpCheck:
    """Multibody ZMP of ``Q`` (one row per plan tick) and its margins in the plan's support polygons."""
    V, A = finite_differences(robot.model, Q, plan.dt)
    z_floor = float(np.mean(plan.footsteps[:2, 2]))
    zmp = zmp_multibody_trajectory(robot, Q, V, A, z_floor=z_floor)
    zmp = np.where(np.isfinite(zmp), zmp, 1e9)
    return ZmpCheck(zmp, plan.zmp_margins(zmp), float(required))


def check_collisions(checker: Any, Q: np.ndarray, time: np.ndarray, *, stride: int = 1,
                     world: bool = False) -> CollisionCheck:
    """Exact checks (``checker.is_free``, then ``check`` for the pairs) every ``stride`` ticks."""
    idx = np.unique(np.r_[np.arange(0, len(Q), max(1, int(stride))), len(Q) - 1])
    bad = [int(i) for i in idx if not checker.is_free(Q[i])]
    pairs: set[tuple[str, str]] = set()
    for i in bad[:20]:  # the pairs of the first colliding ticks are enough to say what collides
        pairs.update(checker.check(Q[i]).pairs)
    first = bad[0] if bad else -1
    return CollisionCheck(not bad, len(idx), first, float(time[first]) if bad else float("nan"),
                          tuple(sorted(pairs)), len(bad), world)


def check_limits(robot: Any, positions: np.ndarray, joint_names: list[str], dt: float) -> LimitCheck:
    """Position limits and the velocity-limit ratio of a joint trajectory."""
    lo = np.asarray(robot.lower, dtype=float)
    hi = np.asarray(robot.upper, dtype=float)
    vmax = np.asarray(robot.velocity_limit, dtype=float)
    order = [list(robot.joint_names).index(j) for j in joint_names]
    lo, hi, vmax = lo[order], hi[order], vmax[order]
    pos_ok = bool(np.all(positions >= lo - 1e-9) and np.all(positions <= hi + 1e-9))
    if len(positions) < 2:
        return LimitCheck(pos_ok, 0.0, joint_names[0] if joint_names else "")
    rate = np.abs(np.diff(positions, axis=0)).max(axis=0) / dt
    ratio = np.where(np.isfinite(vmax) & (vmax > 0), rate / np.where(vmax > 0, vmax, 1.0), 0.0)
    k = int(np.argmax(ratio))
    return LimitCheck(pos_ok, float(ratio[k]), joint_names[k])


def step_velocity_ratios(robot: Any, plan: CentroidalPlan, positions: np.ndarray,
                         joint_names: list[str]) -> dict[int, float]:
    """Per step (footstep index): the largest ``|Δq| / (v_max Δt)`` during its single support."""
    vmax = np.asarray(robot.velocity_limit, dtype=float)[[list(robot.joint_names).index(j) for j in joint_names]]
    vmax = np.where(np.isfinite(vmax) & (vmax > 0), vmax, np.inf)
    rate = np.abs(np.diff(positions, axis=0)) / plan.dt / vmax
    out: dict[int, float] = {}
    for ph in plan.phase_list:
        if ph.kind != "single":
            continue
        i0, i1 = np.searchsorted(plan.time, [ph.t0 - 1e-9, ph.t1 + 1e-9])
        i0, i1 = max(0, int(i0) - 1), min(len(rate), int(i1))
        if i1 > i0:
            out[ph.step] = float(rate[i0:i1].max())
    return out
