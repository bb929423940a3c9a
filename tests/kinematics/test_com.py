"""Centre of mass and total mass against the links' own inertias (thesis eq. 8.32–8.33)."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
from tests.kinematics.bipeds import random_q

from passo.kinematics import com, com_jacobian, total_mass


def test_com_is_the_mass_weighted_mean_of_the_links(any_robot):
    model = any_robot.model
    q = random_q(model, np.random.default_rng(11))
    data = model.createData()
    pin.forwardKinematics(model, data, q)
    masses = np.array([model.inertias[j].mass for j in range(model.njoints)])
    centres = np.array([data.oMi[j].act(model.inertias[j].lever) for j in range(model.njoints)])
    assert np.isclose(total_mass(any_robot), masses.sum())
    np.testing.assert_allclose(com(any_robot, q), masses @ centres / masses.sum(), atol=1e-12)


def test_com_jacobian_matches_finite_differences(any_robot):
    model = any_robot.model
    q = random_q(model, np.random.default_rng(12))
    J = com_jacobian(any_robot, q)
    eps = 1e-6
    for i in range(model.nv):
        dv = np.zeros(model.nv)
        dv[i] = eps
        fd = (
            com(model, pin.integrate(model, q, dv)) - com(model, pin.integrate(model, q, -dv))
        ) / (2 * eps)
        np.testing.assert_allclose(J[:, i], fd, atol=1e-7)
