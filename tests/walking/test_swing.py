"""Swing feet: lift, clear what the floor map says is under the path, land flat and still."""

from __future__ import annotations

import numpy as np
import pytest

from passo.walking.swing import apex_height, smoothstep, swing_profile, swing_trajectory
from passo.world import FloorMap

SOLE = np.array([[0.05, 0.03], [-0.05, 0.03], [-0.05, -0.03], [0.05, -0.03]])


def test_profile_starts_and_ends_still() -> None:
    tau = np.linspace(0.0, 1.0, 2001)
    h, lift = swing_profile(tau)
    d = 1.0 / 2000
    for f in (h, lift):
        assert f[0] == 0.0
        v = np.gradient(f, d)
        assert abs(v[0]) < 1e-3 and abs(v[-1]) < 1e-3
    assert h[-1] == 1.0 and lift[-1] == 0.0 and lift.max() == pytest.approx(1.0)
    assert np.all(np.diff(h) >= -1e-15)
    assert smoothstep(np.array([0.5]))[0] == pytest.approx(0.5)


def test_swing_lands_flat_on_target() -> None:
    a = np.array([0.0, 0.1, 0.0, 0.0])
    b = np.array([0.12, 0.1, 0.02, 0.3])
    traj = swing_trajectory(a, b, np.linspace(0.0, 1.0, 101), apex=0.03)
    assert traj[0] == pytest.approx(a) and traj[-1] == pytest.approx(b)
    assert traj[:, 2].max() > 0.03


def test_apex_clears_an_obstacle_from_the_height_map() -> None:
    res = 0.01
    occ = np.zeros((40, 60), dtype=bool)
    height = np.zeros((40, 60))
    height[:, 28:32] = 0.05  # a 5 cm bar across the path at x ∈ [0.28, 0.32)
    fm = FloorMap.from_occupancy(occ, res, origin=(0.0, 0.0), height=height)
    a = np.array([0.18, 0.2, 0.0, 0.0])
    b = np.array([0.42, 0.2, 0.0, 0.0])
    apex = apex_height(a, b, 0.02, floor_map=fm, sole=SOLE, clearance=0.01)
    assert apex > 0.05
    tau = np.linspace(0.0, 1.0, 400)
    traj = swing_trajectory(a, b, tau, apex)
    # the sole (its x extent ±0.05 around the centre) is above the bar wherever it overlaps it
    over = (traj[:, 0] + 0.05 > 0.28) & (traj[:, 0] - 0.05 < 0.32)
    assert traj[over, 2].min() >= 0.05 + 0.01 - 1e-3
    assert apex_height(a, b, 0.02) == 0.02  # no map: the step height


def _table(need: float) -> object:
    """A clearance table asking ``need`` [m] of lateral distance everywhere, in the air."""
    from passo.robot.leg_clearance import LegClearanceTable

    grid = np.array([-0.1, 0.0, 0.1])
    flat = np.full((3, 3), need)
    return LegClearanceTable(grid, np.array([-0.5, 0.0, 0.5]), flat, flat, 0.01, 0.02, 0.02)


@pytest.mark.parametrize("side", ["left", "right"])
def test_swing_bends_outward_past_the_stance_leg(side: str) -> None:
    from passo.walking.swing import outward_bulge, outward_direction, swing_profile

    sign = 1.0 if side == "left" else -1.0
    stance = np.array([0.0, 0.0, 0.0, 0.3])
    c, s = np.cos(0.3), np.sin(0.3)

    def world(dx: float, dy: float) -> np.ndarray:  # a pose in the stance sole's frame
        return np.array([c * dx - s * sign * dy, s * dx + c * sign * dy, 0.0, 0.3])

    a, b = world(-0.08, 0.07), world(0.08, 0.07)
    legs = _table(0.09)
    e = outward_bulge(stance, side, a, b, legs)
    assert e > 0.02 - 1e-9  # at least the missing 2 cm where the foot is fully lifted
    n = outward_direction(stance, side)
    tau = np.linspace(0.0, 1.0, 801)
    traj = swing_trajectory(a, b, tau, 0.03, bulge=e, outward=n)
    assert traj[0] == pytest.approx(a) and traj[-1] == pytest.approx(b)  # lifts off and lands as planned
    rel = traj[:, :2] - stance[:2]
    dy = sign * (-s * rel[:, 0] + c * rel[:, 1])
    _, lift = swing_profile(tau)
    assert dy[lift >= 0.5].min() >= 0.09 - 5e-4  # the legs' need wherever the foot is half lifted
    assert dy.min() >= 0.07 - 1e-9  # never inside the footholds' own width
    # a path already wide enough is left straight
    assert outward_bulge(stance, side, world(-0.08, 0.1), world(0.08, 0.1), legs) == 0.0
    # no width helps (inf): not the path's business
    assert outward_bulge(stance, side, a, b, _table(np.inf)) == 0.0


def test_a_lowered_swing_keeps_the_highest_apex_that_clears() -> None:
    from passo.walking.swing import clear_apex

    # the thigh meets the pelvis above 1.2 cm of lift: the highest tried apex below it
    assert clear_apex(lambda a: 0.012 - a, 0.03, 0.0) == pytest.approx(0.35 * 0.03)
    assert clear_apex(lambda a: 1.0, 0.03, 0.0) == 0.03  # clear: unchanged
    # never below what the floor map asks; nothing clears: the apex stays
    assert clear_apex(lambda a: -1.0, 0.03, 0.02) == 0.03
    assert clear_apex(lambda a: 0.021 - a, 0.03, 0.02) == pytest.approx(0.02)
