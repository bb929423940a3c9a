"""A push: a horizontal impulse on the whole robot at one instant of the walk (a disturbance test).

An impulse ``J`` [N s] changes the robot's momentum by ``J``: its centre of mass speeds up by
``Δv = J / M``. Adding ``Δv`` to the linear velocity of the free joint (world-frame translation
rates in MuJoCo) moves every body by the same ``Δv``, so the momentum changes by exactly
``M Δv = J`` and nothing else does — an instantaneous shove at the centre of mass.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import mujoco


@dataclass
class Push:
    """Push the robot once the plan's clock reaches ``time_s`` [s].

    Attributes:
        time_s: when, in trajectory time [s]. impulse: ``|J|`` [N s].
        angle: direction of ``J`` in the floor plane, from +x counter-clockwise [rad].
        applied_at: the plan time it was applied at (``None`` until then).
    """

    time_s: float
    impulse: float
    angle: float
    applied_at: float | None = None

    def __call__(self, sim: object, d: mujoco.MjData, tau: float) -> None:
        if self.applied_at is not None or tau < self.time_s:
            return
        m = sim.model  # type: ignore[attr-defined]
        dof = int(m.body_dofadr[sim.root_body])  # type: ignore[attr-defined]
        dv = self.impulse / float(sim.mass)  # type: ignore[attr-defined]
        d.qvel[dof] += dv * math.cos(self.angle)
        d.qvel[dof + 1] += dv * math.sin(self.angle)
        self.applied_at = float(tau)
