"""3D sole test: the samples see every height map cell under an axis-aligned sole."""

from __future__ import annotations

import math

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from passo.footsteps import FootSpec
from passo.footsteps.sole_check import SoleChecker
from passo.world.floor_map import FloorMap

SPEC = FootSpec(sole_length=0.2, sole_width=0.1, separation=0.2, max_forward=0.3, max_backward=0.1,
                max_inward=0.16, max_outward=0.3)
RES = 0.01  # a fine map: 21 × 11 cells under a sole


@settings(max_examples=60, deadline=None)
@given(st.integers(0, 2**32 - 1), st.floats(0.12, 0.28), st.floats(0.07, 0.33), st.sampled_from([0.0, math.pi]))
def test_flat_iff_every_cell_under_the_sole_is(seed: int, x: float, y: float, yaw: float) -> None:
    x, y = x + 0.0031416, y + 0.0027183  # off the cell faces (a sole edge on one is ambiguous)
    rng = np.random.default_rng(seed)
    h = np.zeros((40, 40))
    for _ in range(3):  # one-cell bumps and ledges
        iy, ix = rng.integers(0, 40, 2)
        h[iy:iy + rng.integers(1, 3), ix:ix + rng.integers(1, 3)] = rng.choice([0.005, 0.03])
    fm = FloorMap.from_occupancy(np.zeros(h.shape, bool), RES, height=h)
    z, flat = SoleChecker(fm, SPEC, flat_tolerance=0.01).sole_height(x, y, yaw)
    a, b = SPEC.half_size
    cells = h[math.floor((y - b) / RES):math.floor((y + b) / RES) + 1,
              math.floor((x - a) / RES):math.floor((x + a) / RES) + 1]
    assert bool(flat[0]) == (np.ptp(cells) <= 0.01)
    assert z[0] == cells.max()
