"""Problem (a): a second-order car — a rigid body in SE(2) with velocities — among boxes.

State ``[x, y, yaw, v, w]`` (position [m], heading [rad], forward speed [m/s], turn rate
[rad/s]), controls ``[a, alpha]`` (forward [m/s²] and angular [rad/s²] accelerations):

    x' = v cos(yaw),  y' = v sin(yaw),  yaw' = w,  v' = a,  w' = alpha,

integrated by RK4 (:class:`~passo.planning.control.ode_propagator.ODEPropagator`). The car is a
disc of radius ``radius`` [m]; it is valid when the disc clears every box (the batched
analytic check: the distance from the centre to each box, all states at once).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from passo.planning.control.control_space import RealVectorControlSpace
from passo.planning.control.goal import GoalRegion
from passo.planning.control.ode_propagator import ODEPropagator
from passo.planning.control.phase_space import PhaseSpace
from passo.planning.control.problem import ControlProblem
from passo.planning.spaces.compound import SE2Space

#: the default arena: a wall and a corner box ``[x_min, y_min, x_max, y_max]`` [m] in a 4 m × 4 m room
CAR_BOXES = ((1.8, 0.0, 2.2, 2.6), (0.0, 3.4, 0.8, 4.0))


def car_dynamics(x: np.ndarray, u: np.ndarray) -> np.ndarray:
    """``x'`` of the second-order car, batched ``(N, 5)``, ``(N, 2)``."""
    yaw, v = x[:, 2], x[:, 3]
    return np.stack([v * np.cos(yaw), v * np.sin(yaw), x[:, 4], u[:, 0], u[:, 1]], axis=1)


def boxes_clearance(p: np.ndarray, boxes: np.ndarray) -> np.ndarray:
    """``(N,)`` distance from points ``p (N, 2)`` to the nearest box (0 inside)."""
    lo, hi = boxes[:, :2], boxes[:, 2:]
    d = np.maximum(np.maximum(lo[None] - p[:, None], p[:, None] - hi[None]), 0.0)
    return np.sqrt(np.einsum("nbk,nbk->nb", d, d)).min(axis=1)


@dataclass
class CarSetup:
    """The car among boxes (build apart from solve).

    Attributes:
        boxes: ``(B, 4)`` boxes; radius: the car's [m]; size: the room's side [m].
        space, control_space, propagator.
    """

    boxes: np.ndarray
    radius: float
    space: PhaseSpace
    control_space: RealVectorControlSpace
    propagator: ODEPropagator

    def is_valid(self, x: np.ndarray) -> np.ndarray:
        """The disc clears every box."""
        return boxes_clearance(np.atleast_2d(x)[:, :2], self.boxes) > self.radius

    def problem(self, start: Sequence[float], goal_xy_yaw: Sequence[float], tolerance: float = 0.4,
                **kw: object) -> ControlProblem:
        """A :class:`ControlProblem` to a goal pose (any speed) within ``tolerance`` (SE(2)
        metric: metres plus radians)."""
        goal = GoalRegion(self.space, goal_xy_yaw, tolerance)
        p = ControlProblem(self.propagator, self.is_valid, start, goal, name="car", **kw)  # type: ignore[arg-type]
        p.check()
        return p


def car_setup(*, boxes: Sequence[Sequence[float]] = CAR_BOXES, size: float = 4.0,
              radius: float = 0.1, max_speed: float = 1.0, max_turn_rate: float = 1.5,
              max_acceleration: float = 1.0, max_angular_acceleration: float = 3.0,
              dt: float = 0.1) -> CarSetup:
    """The car in a ``size`` × ``size`` room among ``boxes``."""
    space = PhaseSpace(SE2Space([0.0, 0.0], [size, size]), [max_speed, max_turn_rate],
                       velocity_names=["v", "w"])
    space.position_names = ["x", "y", "yaw"]
    controls = RealVectorControlSpace([-max_acceleration, -max_angular_acceleration],
                                      [max_acceleration, max_angular_acceleration],
                                      kind="acceleration", names=["a", "alpha"])
    prop = ODEPropagator(space, controls, car_dynamics, dt)
    return CarSetup(np.asarray(boxes, float), float(radius), space, controls, prop)


def car_problem(**kw: object) -> ControlProblem:
    """Problem (a): from rest in the lower left of the room, around the wall, to the lower
    right heading down (within 0.5 of the pose, at any speed)."""
    return car_setup().problem([0.6, 0.6, np.pi / 2, 0.0, 0.0], [3.4, 0.8, -np.pi / 2],
                               tolerance=0.5, **kw)  # type: ignore[arg-type]
