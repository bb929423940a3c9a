"""Phase spaces and goal regions: what the planners rely on."""

from __future__ import annotations

import numpy as np

from passo.planning.control import GoalRegion, PhaseSpace
from passo.planning.control.car import car_setup
from passo.planning.spaces import JointGroupSpace, RealVectorSpace


def test_wrap_wraps_angles_and_nothing_else() -> None:
    sp = car_setup().space  # x, y, yaw, v, w
    x = np.array([[5.0, -1.0, 4.0, 3.0, -7.0]])
    w = sp.wrap(x.copy())
    assert np.allclose(w[0, [0, 1, 3, 4]], x[0, [0, 1, 3, 4]])
    assert -np.pi <= w[0, 2] < np.pi and np.isclose(np.cos(w[0, 2]), np.cos(4.0))
    assert not sp.satisfies_bounds(w)[0]  # position and speeds stay out of bounds


def test_continuous_joints_wrap_in_a_joint_group() -> None:
    g = JointGroupSpace(["a", "b"], [-1.0, -np.pi], [1.0, np.pi], [False, True])
    sp = PhaseSpace(g, [2.0, 2.0])
    w = sp.wrap(np.array([[0.5, 3.5, 1.0, 1.0]]))
    assert w[0, 0] == 0.5 and np.isclose(w[0, 1], 3.5 - 2 * np.pi)


def test_goal_region_tolerances() -> None:
    sp = PhaseSpace(RealVectorSpace([-1.0, -1.0], [1.0, 1.0]), 2.0)
    g = GoalRegion(sp, [0.5, 0.5], 0.1, velocity=[0.0, 0.0], velocity_tolerance=0.2)
    x = np.array([[0.55, 0.5, 0.1, 0.0],    # in: position 0.05, speed 0.1
                  [0.55, 0.5, 0.3, 0.0],    # too fast
                  [0.7, 0.5, 0.0, 0.0]])    # too far
    assert g.satisfied(x).tolist() == [True, False, False]
    assert np.all(g.distance(x[:1]) <= 2 * g.position_tolerance)
    assert np.all(g.distance(x) > 0) and g.distance(g.state()[None])[0] == 0.0
    free = GoalRegion(sp, [0.5, 0.5], 0.1)
    s = free.sample(np.random.default_rng(0), 50)
    assert np.all(free.satisfied(s)) and np.all(sp.satisfies_bounds(s))
    assert np.ptp(s[:, 2]) > 0  # any velocity: the samples spread over the limits
