"""Second stage: correct the CoM so the full model's ZMP follows the plan (Kajita et al. 2003).

The pattern generators plan with a point mass; the real robot's swinging legs add angular
momentum, so its multibody ZMP ``p_mb`` (recomputed from the joint trajectory) drifts from the
planned ``p`` by ``e = p_mb − p`` — a few millimetres. Kajita's remedy is a second preview
controller: the cart-table model is linear, so a CoM correction ``Δc`` whose cart-table ZMP is
``−e`` (:func:`~passo.walking.preview_generator.preview_track` with the reference ``−e``)
moves the multibody ZMP back by about ``e``. The whole body is solved again with
``c + Δc``; the correction is kept only if it lowers the RMS distance between the multibody
and the planned ZMP without taking the smallest margin below the required one (it is a
linearization, so it is checked, not trusted).
"""

from __future__ import annotations

from dataclasses import replace
from typing import Any

import numpy as np

from passo.errors import WalkingError
from passo.walking.centroidal_plan import CentroidalPlan
from passo.walking.checks import ZmpCheck, check_zmp
from passo.walking.preview_generator import preview_track
from passo.walking.whole_body import WholeBodyIK, WholeBodyResult


def correct_multibody_zmp(robot: Any, wb: WholeBodyIK, plan: CentroidalPlan, body: WholeBodyResult, *,
                          required: float = 0.005, iterations: int = 1
                          ) -> tuple[CentroidalPlan, WholeBodyResult, ZmpCheck]:
    """The plan with a corrected CoM, its joint trajectory and multibody ZMP check.

    Returns the input unchanged (with its check) when the correction does not help. The returned plan keeps the planned ZMP (what the multibody ZMP now
    tracks) and carries ``meta["zmp_correction_max_m"]``.
    """
    zc = check_zmp(robot, plan, body.q, required=required)
    best = (plan, body, zc)
    for _ in range(max(1, iterations)):
        p_plan, _b_plan, z_plan = best
        err = z_plan.zmp - plan.zmp
        err = np.where(np.isfinite(err) & (np.abs(err) < 1.0), err, 0.0)
        dc, dv, da, _ = preview_track(-err, plan.dt, plan.com_height, x0=np.zeros((3, 2)))
        com = p_plan.com.copy()
        vel = p_plan.com_vel.copy()
        acc = p_plan.com_acc.copy()
        com[:, :2] += dc
        vel[:, :2] += dv
        acc[:, :2] += da
        meta = dict(p_plan.meta, zmp_correction_max_m=float(np.abs(com[:, :2] - plan.com[:, :2]).max()))
        candidate = replace(p_plan, com=com, com_vel=vel, com_acc=acc, meta=meta)
        try:
            new_body = wb.solve(candidate)
        except WalkingError:  # a corrected CoM the legs cannot follow: keep the uncorrected walk
            break
        new_zc = check_zmp(robot, candidate, new_body.q, required=required)
        rms_old = float(np.sqrt(np.mean(np.sum(err**2, axis=1))))
        new_err = new_zc.zmp - plan.zmp
        rms_new = float(np.sqrt(np.mean(np.sum(np.where(np.isfinite(new_err), new_err, 1.0) ** 2, axis=1))))
        if rms_new >= rms_old or new_zc.min_margin < min(z_plan.min_margin, required):
            break
        best = (candidate, new_body, new_zc)
    return best
