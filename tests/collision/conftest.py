"""Fixtures of the collision tests: the toy biped, the built-in robots, worlds of boxes."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest
from tests.collision.worlds import BoxWorld, box, builtin_box_world, load_toy_robot


@pytest.fixture(scope="session")
def toy_robot() -> SimpleNamespace:
    return load_toy_robot()


@pytest.fixture(scope="session")
def box_world() -> BoxWorld:
    """A floor (top at z = 0), a wall at x ∈ [0.30, 0.40], a table-like block near the robot."""
    return BoxWorld(np.array([
        box([-1.0, -1.0, -0.04], [1.0, 1.0, 0.0]),
        box([0.30, -0.60, 0.0], [0.40, 0.60, 0.80]),
        box([-0.10, 0.20, 0.30], [0.10, 0.40, 0.40]),
    ]))


@pytest.fixture(scope="session")
def room_world() -> BoxWorld:
    return builtin_box_world("room")


@pytest.fixture(scope="session")
def real_room():
    """The built-in room through passo.world.load_world (octree, 0.05 m)."""
    from passo.world import load_world

    return load_world("room")
