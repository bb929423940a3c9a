"""World fixtures: built-in worlds and Willow Garage loaded once per session."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from passo.progress import set_quiet
from passo.world import World, load_world

set_quiet(True)


@pytest.fixture(scope="session")
def room() -> World:
    return load_world("room", resolution=0.05)


@pytest.fixture(scope="session")
def room_fine() -> World:
    return load_world("room", resolution=0.02)


@pytest.fixture(scope="session")
def willow(willow_collision_mesh: Path) -> World:
    return load_world(willow_collision_mesh, resolution=0.2)


def clip_polygon_to_box(poly: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
    """Sutherland–Hodgman: the part of a convex polygon ``(n, 3)`` inside the closed box."""
    pts = [np.asarray(p, dtype=float) for p in poly]
    for axis in range(3):
        for bound, keep_le in ((lo[axis], False), (hi[axis], True)):
            if not pts:
                return np.zeros((0, 3))
            out = []
            for i, cur in enumerate(pts):
                prev = pts[i - 1]
                inside_c = cur[axis] <= bound if keep_le else cur[axis] >= bound
                inside_p = prev[axis] <= bound if keep_le else prev[axis] >= bound
                if inside_c != inside_p:
                    t = (bound - prev[axis]) / (cur[axis] - prev[axis])
                    out.append(prev + t * (cur - prev))
                if inside_c:
                    out.append(cur)
            pts = out
    return np.array(pts).reshape(-1, 3)
