"""Kajita's second stage: a CoM correction makes the multibody ZMP follow the planned one."""

from __future__ import annotations

import numpy as np

from passo.walking import WalkingParams, WholeBodyIK, check_zmp, correct_multibody_zmp


def test_correction_brings_the_multibody_zmp_onto_the_plan(walks) -> None:
    robot, plan, body = walks[("passo-mini", "lipm")]
    before = check_zmp(robot, plan, body.q)
    wb = WholeBodyIK(robot, WalkingParams())
    plan2, body2, after = correct_multibody_zmp(robot, wb, plan, body)
    rms = lambda z: float(np.sqrt(np.mean(np.sum((z - plan.zmp) ** 2, axis=1))))  # noqa: E731
    assert rms(after.zmp) < 0.5 * rms(before.zmp)
    assert after.min_margin >= 0.005 and after.fraction_outside == 0.0
    # an independent recomputation agrees, and the feet did not move
    assert np.allclose(check_zmp(robot, plan2, body2.q).zmp, after.zmp)
    for side in ("left", "right"):
        assert np.array_equal(plan2.feet[side], plan.feet[side])
    assert 0.0 < plan2.meta["zmp_correction_max_m"] < 0.02
