"""OMPL.app-style rigid bodies: a box through the built-in room's doorway (SE(2)) and a rod
through a hole (SE(3)), mesh against octree, checked exactly."""

from __future__ import annotations

import numpy as np
import pytest
import trimesh

from passo.collision import WorldGeometry
from passo.errors import StartInCollision
from passo.planning import MotionValidator, PlannerStatus, make_planner
from passo.planning.rigid_body import RigidBodySetup


@pytest.fixture(scope="module")
def wall() -> WorldGeometry:
    # a wall at x in [0.95, 1.05] from y = 0 to 2 with a 0.5 m gap at y in [0.75, 1.25]
    boxes = np.array([[1.0, 0.375, 0.25, 0.1, 0.75, 0.5], [1.0, 1.625, 0.25, 0.1, 0.75, 0.5]])
    return WorldGeometry.from_boxes(boxes, 0.05)


@pytest.mark.parametrize("name", ["RRTConnect", "KPIECE1", "PRM"])
def test_se2_box_through_a_gap(name: str, wall: WorldGeometry) -> None:
    body = trimesh.creation.box(extents=[0.6, 0.2, 0.2])  # must turn to pass the 0.5 m gap
    rb = RigidBodySetup(body, wall, [0, 0], [2, 2], z=0.25)
    p = rb.problem([0.4, 1.0, np.pi / 2], [1.6, 1.0, np.pi / 2])
    r = make_planner(name, rng=1).solve(p, 10.0)
    assert r.status is PlannerStatus.EXACT
    v = MotionValidator(rb.space, rb.is_valid_exact, resolution=0.002, first_chunk=None)
    assert v.path_valid(r.path)
    # the batched check agrees with the exact one and mostly avoids it
    x = rb.space.sample_uniform(np.random.default_rng(0), 300)
    rb.exact_checks = 0
    assert np.array_equal(rb.is_valid(x), rb.is_valid_exact(x))


def test_se3_rod_and_start_in_collision(wall: WorldGeometry) -> None:
    body = trimesh.creation.box(extents=[0.6, 0.1, 0.1])
    rb = RigidBodySetup(body, wall, [0, 0, 0.1], [2, 2, 0.6])
    q = np.array([0, 0, np.sin(np.pi / 4), np.cos(np.pi / 4)])
    r = make_planner("RRTConnect", rng=0).solve(
        rb.problem(np.r_[0.4, 1.0, 0.3, q], np.r_[1.6, 1.0, 0.3, q]), 10.0)
    assert r.status is PlannerStatus.EXACT
    assert MotionValidator(rb.space, rb.is_valid_exact, resolution=0.002).path_valid(r.path)
    with pytest.raises(StartInCollision):
        rb.problem(np.r_[1.0, 0.3, 0.3, q], np.r_[1.6, 1.0, 0.3, q])
