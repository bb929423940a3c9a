"""The per-tick bookkeeping of a simulated run, done once up front or in preallocated arrays.

:func:`simulate` steps MuJoCo ``k`` physics steps per control tick; what it does in Python
between those calls is what a run costs beyond bare MuJoCo. Two things here make that small:

* :class:`TickSchedule` — each tick's plan time, reference index and interpolation fraction,
  and its servo set-points (the reference interpolated mid-hold), computed for all ticks at
  once with the same arithmetic :meth:`Reference.index` does one tick at a time;
* :class:`Recorder` — the measurements of each sample written into preallocated arrays (no
  per-sample list of small arrays), the planned values at the samples filled in after the run.

With the contact sums and the stabilizer in plain floats too, robovie-x's demo walk with the
DCM stabilizer runs at 68 % of bare MuJoCo's speed, up from 22 %
(``benchmarks/bench_simulation_vs_mujoco.py``, docs/simulation.md).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import mujoco
import numpy as np

from passo.simulation.model import SimModel
from passo.simulation.reference import Reference


def reference_index(ref: Reference, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """:meth:`Reference.index` for many times at once: ticks ``i`` and fractions ``a``."""
    time = ref.time
    n = len(time)
    t = np.asarray(t, dtype=float)
    if n == 1:
        return np.zeros(len(t), dtype=np.int64), np.zeros(len(t))
    i = np.searchsorted(time, t, side="right") - 1
    inner = (t > time[0]) & (t < time[-1])
    ii = np.clip(i, 0, n - 2)
    a = np.where(inner, (t - time[ii]) / (time[ii + 1] - time[ii]), 0.0)
    i = np.where(t <= time[0], 0, np.where(t >= time[-1], n - 1, ii))
    return i.astype(np.int64), a


@dataclass
class TickSchedule:
    """What every control tick ``s = step / k`` needs, computed before the run.

    Attributes:
        tau: ``(T,)`` plan time at the tick [s]. i, a, j: reference tick, fraction, next tick.
        ctrl: ``(T, nu)`` servo set-points held over the tick (the reference mid-hold).
    """

    tau: np.ndarray
    i: np.ndarray
    a: np.ndarray
    j: np.ndarray
    ctrl: np.ndarray

    @classmethod
    def build(cls, ref: Reference, *, dt: float, k: int, n_steps: int, settle_time: float) -> TickSchedule:
        t0, t_end = float(ref.time[0]), float(ref.time[-1])
        steps = np.arange(0, n_steps + k, k, dtype=np.int64)

        def plan_time(step: np.ndarray) -> np.ndarray:
            return np.minimum(np.maximum(step * dt - settle_time, 0.0), t_end - t0) + t0

        tau = plan_time(steps)
        i, a = reference_index(ref, tau)
        j = np.minimum(i + 1, len(ref.time) - 1)
        ci, ca = reference_index(ref, plan_time(steps + 0.5 * k))
        cj = np.minimum(ci + 1, len(ref.time) - 1)
        ctrl = ref.ctrl[ci] + ca[:, None] * (ref.ctrl[cj] - ref.ctrl[ci])
        return cls(tau, i, a, j, ctrl)


class Recorder:
    """Samples of a run in preallocated arrays (the keys of :attr:`SimResult.samples`)."""

    def __init__(self, sim: SimModel, capacity: int) -> None:
        self.sim = sim
        self.n = 0
        nj = len(sim.qpos_adr)
        self.tick = np.zeros(capacity, dtype=np.int64)
        self.t_sim = np.zeros(capacity)
        self.base = np.zeros((capacity, 7))
        self.joints = np.zeros((capacity, nj))
        self.tilt = np.zeros(capacity)
        self.cop = np.zeros((capacity, 2))
        self.sole = np.zeros((capacity, 2, 3))
        self.foot_fz = np.zeros((capacity, 2))
        self.com = np.zeros((capacity, 3))
        self.h_ratio = np.zeros(capacity)
        self._sites = [sim.sole_sites[s] for s in ("left", "right")]
        self._qadr = np.asarray(sim.qpos_adr)
        self._rb = int(sim.root_body)

    def record(self, d: mujoco.MjData, tick: int, t_sim: float, tilt: float, h_ratio: float,
               cop: np.ndarray, foot_fz: np.ndarray) -> None:
        """One sample of ``d`` at control tick ``tick``."""
        s, rb = self.n, self._rb
        self.tick[s] = tick
        self.t_sim[s] = t_sim
        self.base[s, :3] = d.xpos[rb]
        self.base[s, 3:] = d.xquat[rb]
        np.take(d.qpos, self._qadr, out=self.joints[s])
        self.tilt[s] = tilt
        self.cop[s] = cop
        site_xpos = d.site_xpos
        self.sole[s, 0] = site_xpos[self._sites[0]]
        self.sole[s, 1] = site_xpos[self._sites[1]]
        self.foot_fz[s] = foot_fz
        self.com[s] = d.subtree_com[rb]
        self.h_ratio[s] = h_ratio
        self.n = s + 1

    def samples(self, sched: TickSchedule, ref: Reference, zmp_ref: np.ndarray) -> dict[str, np.ndarray]:
        """The recorded series, with the planned values at the samples' ticks."""
        n = self.n
        tick = self.tick[:n]
        i, a, j = sched.i[tick], sched.a[tick], sched.j[tick]
        return {"t_sim": self.t_sim[:n].copy(), "time": sched.tau[tick].astype(float),
                "base": self.base[:n].copy(), "joints": self.joints[:n].copy(), "tilt": self.tilt[:n].copy(),
                "cop": self.cop[:n].copy(), "zmp_ref": zmp_ref[i] + a[:, None] * (zmp_ref[j] - zmp_ref[i]),
                "sole": self.sole[:n].copy(), "foot_fz": self.foot_fz[:n].copy(), "com": self.com[:n].copy(),
                "base_ref": ref.qpos[i, :3].astype(float), "h_ratio": self.h_ratio[:n].copy()}


def planned_up(ref: Reference) -> np.ndarray:
    """``(N, 3)``: the base's planned up axis in its own frame, ``R_plan^T e_z`` per reference tick."""
    out = np.zeros((len(ref.time), 3))
    R = np.zeros(9)
    for n, q in enumerate(ref.qpos[:, 3:7]):
        mujoco.mju_quat2Mat(R, np.asarray(q, dtype=float))
        out[n] = R[6:9]
    return out


def tilt_of(xmat_row: np.ndarray, up_local: np.ndarray) -> float:
    """Tilt [rad] of the base whose rotation's last row is ``xmat_row`` against its planned up axis
    (:func:`passo.simulation.sensing.tilt_angle` with only the row it needs)."""
    z = float(xmat_row[0] * up_local[0] + xmat_row[1] * up_local[1] + xmat_row[2] * up_local[2])
    return math.acos(min(max(z, -1.0), 1.0))
