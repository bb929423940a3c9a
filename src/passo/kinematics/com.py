"""Centre of mass and total mass (thesis eq. 8.32–8.33; Kajita §3.2).

    M = Σ m_j,     c = Σ m_j c_j / M,      ċ = J_com(q) v,

with ``c_j`` the world position of link ``j``'s centre of mass. Pinocchio's
``centerOfMass`` / ``jacobianCenterOfMass`` do the sums over the link tree.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pinocchio as pin

from passo.kinematics._model import check_q, data_of, model_of


def total_mass(robot: Any) -> float:
    """Total mass ``M`` [kg] of the robot (sum of every link's mass)."""
    return float(pin.computeTotalMass(model_of(robot)))


def com(robot: Any, q: Any, *, data: pin.Data | None = None) -> np.ndarray:
    """World position ``p_world_com`` ``(3,)`` [m] of the centre of mass at ``q``."""
    model = model_of(robot)
    d = data_of(model, data)
    return np.array(pin.centerOfMass(model, d, check_q(model, q), False))


def com_jacobian(robot: Any, q: Any, *, data: pin.Data | None = None) -> np.ndarray:
    """``(3, nv)`` Jacobian of the centre of mass in world axes: ``ċ = J_com v``."""
    model = model_of(robot)
    d = data_of(model, data)
    return np.array(pin.jacobianCenterOfMass(model, d, check_q(model, q), False))
