"""The sole checks against an exact rectangle-vs-cells test."""

from __future__ import annotations

import numpy as np
import pytest

from passo.errors import UnknownName
from passo.footsteps import SoleChecker


@pytest.fixture(scope="module")
def clutter(map_factory):
    rng = np.random.default_rng(3)
    boxes = []
    for _ in range(14):
        x, y = rng.uniform(0.1, 1.9, 2)
        w, h = rng.uniform(0.02, 0.15, 2)
        boxes.append((x, y, x + w, y + h))
    return map_factory(2.0, 2.0, 0.02, tuple(boxes))


@pytest.fixture(scope="module")
def soles():
    rng = np.random.default_rng(7)
    n = 1500
    return rng.uniform(0.0, 2.0, n), rng.uniform(0.0, 2.0, n), rng.uniform(-np.pi, np.pi, n)


@pytest.mark.parametrize("mode", ["recursive", "circumcircle"])
def test_free_soles_are_exactly_free(mode, clutter, soles, nao, exact_sole_free):
    ck = SoleChecker(clutter, nao, mode=mode)
    x, y, t = soles
    free = ck.free(x, y, t)
    assert free.any() and (~free).any()
    for k in np.flatnonzero(free):
        assert exact_sole_free(clutter, x[k], y[k], t[k], nao.sole_length, nao.sole_width), (mode, k)


def test_recursive_is_tighter_than_circumcircle(clutter, soles, nao, exact_sole_free):
    x, y, t = soles
    rec = SoleChecker(clutter, nao, mode="recursive").free(x, y, t)
    circ = SoleChecker(clutter, nao, mode="circumcircle").free(x, y, t)
    assert not (circ & ~rec).any()  # circumcircle-free implies recursive-free
    assert (rec & ~circ).sum() > 20
    # Recursive mode rejects few soles that are exactly free (its margin is sub-cell).
    exact = np.array([exact_sole_free(clutter, *p, nao.sole_length, nao.sole_width) for p in zip(x, y, t)])
    assert (exact & ~rec).sum() <= 0.25 * exact.sum()


def test_incircle_mode_is_permissive(clutter, soles, nao):
    x, y, t = soles
    inc = SoleChecker(clutter, nao, mode="incircle").free(x, y, t)
    rec = SoleChecker(clutter, nao, mode="recursive").free(x, y, t)
    assert inc.sum() >= rec.sum()


def test_partial_overlap_of_one_cell(map_factory, nao, exact_sole_free):
    fm = map_factory(1.0, 1.0, 0.02, ((0.50, 0.50, 0.52, 0.52),))
    ck = SoleChecker(fm, nao)
    # Sole corner just over the cell (partial overlap), and just clear of it.
    a, b = nao.half_size
    over = ck.free([0.50 - a + 0.005], [0.50 - b + 0.005], [0.0])[0]
    clear = ck.free([0.50 - a - 0.03], [0.50 - b - 0.03], [0.0])[0]
    assert not over and exact_sole_free(fm, 0.50 - a - 0.03, 0.50 - b - 0.03, 0.0, nao.sole_length, nao.sole_width)
    assert clear


def test_off_map_soles_are_blocked(map_factory, nao):
    fm = map_factory(1.0, 1.0)
    ck = SoleChecker(fm, nao)
    assert not ck.free([0.02, 5.0, 0.5], [0.5, 0.5, 0.99], [0.0, 0.0, 0.0]).any()
    assert ck.free([0.5], [0.5], [0.3])[0]


def test_unknown_mode(map_factory, nao):
    with pytest.raises(UnknownName, match="collision check mode"):
        SoleChecker(map_factory(1.0, 1.0), nao, mode="bogus")


def test_sole_height_flatness(nao):
    from passo.world.floor_map import FloorMap

    h = np.zeros((50, 50))
    h[:, 25:] = 0.05
    fm = FloorMap.from_occupancy(np.zeros((50, 50), bool), 0.02, (0, 0), height=h)
    ck = SoleChecker(fm, nao)
    z, flat = ck.sole_height([0.2, 0.8, 0.5], [0.5, 0.5, 0.5], [0.0, 0.0, 0.0])
    assert flat[0] and flat[1] and not flat[2]
    assert z[0] == pytest.approx(0.0) and z[1] == pytest.approx(0.05)
