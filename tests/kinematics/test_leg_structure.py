"""Leg structure recognition from geometry: the hip and ankle centres and the reasons."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from passo.errors import InvalidArgument
from passo.kinematics import leg_geometry


def _distance_to_axis(x, r, w):
    d = x - r
    return np.linalg.norm(d - w * (w @ d))


@pytest.mark.parametrize("side", ["left", "right"])
def test_hip_and_ankle_centres_lie_on_their_axes(any_robot, side):
    leg = any_robot.humanoid.legs[side]
    g = leg_geometry(any_robot.model, leg.joints, any_robot.humanoid.pelvis, leg.foot_frame)
    n = len(leg.joints)
    hip = range(3) if n == 6 else range(2)
    for k in hip:
        assert _distance_to_axis(g.H, g.point[k], g.omega[k]) < 1e-9
    for k in (n - 2, n - 1):
        assert _distance_to_axis(g.A, g.point[k], g.omega[k]) < 1e-9
    np.testing.assert_allclose(np.linalg.norm(g.omega, axis=1), 1.0)
    assert g.lower.shape == (n,) and np.all(g.lower < g.upper)


def test_reasons_for_the_numerical_fallback(biped_offset, mini):
    leg = biped_offset.humanoid.legs["left"]
    g = leg_geometry(biped_offset.model, leg.joints, "basin", leg.foot_frame)
    assert g.kind == "numerical" and "hip" in g.reason
    leg = mini.humanoid.legs["left"]
    g4 = leg_geometry(
        mini.model, leg.joints[1:], _body_after(mini.model, leg.joints[0]), leg.foot_frame
    )
    assert g4.kind == "analytic5"  # roll–pitch hip, pitch–roll ankle: the 5-DoF structure
    g3 = leg_geometry(
        mini.model, leg.joints[3:], _body_after(mini.model, leg.joints[2]), leg.foot_frame
    )
    assert g3.kind == "numerical" and "3 joints" in g3.reason


def _body_after(model, joint: str) -> str:
    jid = model.getJointId(joint)
    return next(
        f.name for f in model.frames if f.parentJoint == jid and f.type == pin.FrameType.BODY
    )


def test_chains_that_are_not_legs_are_rejected(mini):
    leg = mini.humanoid.legs["left"]
    with pytest.raises(InvalidArgument, match="chain"):
        leg_geometry(mini.model, leg.joints[::-1], mini.humanoid.pelvis, leg.foot_frame)
    with pytest.raises(InvalidArgument, match="list every leg joint"):
        leg_geometry(
            mini.model, [leg.joints[0], leg.joints[2]], mini.humanoid.pelvis, leg.foot_frame
        )
    with pytest.raises(InvalidArgument, match="between the root frame"):
        leg_geometry(mini.model, leg.joints[2:], mini.humanoid.pelvis, leg.foot_frame)
