"""The lattice encoding and the step tables: discretized steps stay inside the limits."""

from __future__ import annotations

import numpy as np
import pytest

from passo.errors import InvalidArgument
from passo.footsteps import Lattice, StepTable, footstep_set_from_limits, relative_step


@pytest.fixture(scope="module")
def lattice(map_factory):
    return Lattice.over_map(map_factory(2.0, 1.0), 0.01, 64)


def test_encode_decode_roundtrip(lattice):
    rng = np.random.default_rng(0)
    for _ in range(200):
        ix, iy = int(rng.integers(lattice.nx)), int(rng.integers(lattice.ny))
        b, side = int(rng.integers(lattice.bins)), int(rng.integers(2))
        s = lattice.encode(ix, iy, b, side)
        assert lattice.decode(s) == (ix, iy, b, side)
        assert tuple(int(v[0]) for v in lattice.decode_array(np.array([s]))) == (ix, iy, b, side)


@pytest.mark.parametrize("which", ["nao", "limits"])
def test_every_discretized_step_is_inside_the_limits(which, lattice, nao, nao_set):
    fset = nao_set if which == "nao" else footstep_set_from_limits(nao)
    table = StepTable(lattice, nao, fset, step_cost_m=0.05, turn_cost=0.1)
    cs = lattice.cell_size
    ix0, iy0 = 50, 40
    for b in range(lattice.bins):
        for swing in (0, 1):
            dix, diy, nb, cost, _ = table.forward[b * 2 + swing]
            assert len(dix) >= len(fset) - 2  # rounding may merge at most a couple
            p0 = lattice.pose(ix0, iy0, b)
            p1 = lattice.pose(ix0 + dix, iy0 + diy, nb)
            dx, dy, dt = relative_step(p0, p1, swing)
            assert nao.within_limits(dx, dy, dt).all()
            assert np.allclose(cost, np.hypot(dix, diy) * cs + 0.05 + 0.1 * np.abs(dt))


def test_backward_table_inverts_forward(lattice, nao, nao_set):
    table = StepTable(lattice, nao, nao_set, step_cost_m=0.05, turn_cost=0.0)
    fwd = set()
    for b in range(lattice.bins):
        for swing in (0, 1):
            dix, diy, nb, cost, _ = table.forward[b * 2 + swing]
            fwd |= {(b, swing, int(a), int(c), int(n), round(float(k), 9)) for a, c, n, k in zip(dix, diy, nb, cost)}
    bwd = set()
    for b in range(lattice.bins):
        for side in (0, 1):
            dix, diy, pb, cost, _ = table.backward[b * 2 + side]
            bwd |= {(int(p), side, -int(a), -int(c), b, round(float(k), 9)) for a, c, p, k in zip(dix, diy, pb, cost)}
    assert fwd == bwd


def test_left_and_right_are_mirror_images(lattice, nao, nao_set):
    table = StepTable(lattice, nao, nao_set, step_cost_m=0.05, turn_cost=0.0)
    dix_l, diy_l, nb_l, _, _ = table.forward[0 * 2 + 0]
    dix_r, diy_r, nb_r, _, _ = table.forward[0 * 2 + 1]
    left = {(int(a), int(b), int(c)) for a, b, c in zip(dix_l, diy_l, nb_l)}
    right = {(int(a), -int(b), (-int(c)) % lattice.bins) for a, b, c in zip(dix_r, diy_r, nb_r)}
    assert left == right


def test_bad_lattice(map_factory):
    with pytest.raises(InvalidArgument, match="angle bins"):
        Lattice.over_map(map_factory(1.0, 1.0), 0.01, 7)
    with pytest.raises(InvalidArgument, match="cell size"):
        Lattice.over_map(map_factory(1.0, 1.0), -0.01, 64)
