"""Exact checks: robot vs world (octree) and itself, colliding pairs, distances."""

from __future__ import annotations

import numpy as np
import pytest

from passo.collision import WORLD, RobotCollisionChecker
from passo.errors import InvalidArgument


@pytest.fixture(scope="module")
def toy_checker(toy_robot, box_world):
    return RobotCollisionChecker(toy_robot, box_world, floor_z=0.0)


def test_standing_is_free_once_the_floor_is_cut(toy_robot, box_world, toy_checker):
    q = toy_robot.q_standing
    assert not toy_checker.check(q).in_collision
    assert toy_checker.is_free(q)
    # with the floor kept the soles touch it — and only the soles
    rep = RobotCollisionChecker(toy_robot, box_world).check(q)
    assert set(rep.links) == {"l_foot", "r_foot"}
    assert set(rep.world_pairs) == {("l_foot", WORLD), ("r_foot", WORLD)}


def test_walking_into_the_wall_names_the_links(toy_robot, toy_checker):
    q = toy_robot.q_standing.copy()
    q[0] = 0.28  # the wall starts at x = 0.30; the feet reach 0.09 forward of the ankle
    rep = toy_checker.check(q)
    assert rep.in_collision and not toy_checker.is_free(q)
    assert "l_foot" in rep.links and "r_foot" in rep.links
    assert all(b == WORLD for _, b in rep.pairs)
    assert toy_checker.world_collision(q).links == rep.links
    assert not toy_checker.self_collision(q).in_collision


def test_self_collision_of_a_folded_arm(toy_robot, toy_checker):
    q = toy_robot.q_standing.copy()
    i = toy_robot.model.joints[toy_robot.model.getJointId("l_shoulder")].idx_q
    q[i] = -0.5  # swing the left arm into the torso's side (roll towards -y)
    j = toy_robot.model.joints[toy_robot.model.getJointId("l_elbow")].idx_q
    q[j] = -2.4
    rep = toy_checker.self_collision(q)
    d = toy_checker.distance(q)
    for a, b in rep.pairs:
        assert d.between(a, b).distance <= 1e-6
    free = toy_checker.self_collision(toy_robot.q_standing)
    assert not free.in_collision


def test_distances_and_closest_points_agree(toy_robot, toy_checker):
    q = toy_robot.q_standing.copy()
    q[0] = 0.15
    d = toy_checker.distance(q)
    assert d.min_distance > 0
    for p in d.pairs[:10]:
        assert np.linalg.norm(p.p_world_a - p.p_world_b) == pytest.approx(p.distance, abs=1e-6)
    # the closest obstacle is the wall: the feet's front is at 0.15 + 0.09 = 0.24, wall at 0.30
    wall = d.between("l_foot", WORLD)
    assert wall.distance == pytest.approx(0.06, abs=1e-3)
    assert wall.p_world_b[0] == pytest.approx(0.30, abs=1e-6)


def test_builtin_robots_stand_free(robovie, mini, room_world):
    for robot in (robovie, mini):
        q = robot.q_from((0.6, 0.7, 0.0))
        c = RobotCollisionChecker(robot, room_world, floor_z=0.0)
        assert c.is_free(q), c.check(q)
        assert len(c.self_pairs) == len(robot.self_collision_matrix().enabled_pairs())


def test_bad_configurations(toy_checker, toy_robot):
    with pytest.raises(InvalidArgument, match="nq"):
        toy_checker.check(np.zeros(3))
    q = toy_robot.q_standing.copy()
    q[9] = np.nan
    with pytest.raises(InvalidArgument, match="NaN"):
        toy_checker.is_free(q)
    with pytest.raises(InvalidArgument, match="security_margin"):
        RobotCollisionChecker(toy_robot, security_margin=-1)


def test_check_batch_is_is_free_row_by_row(toy_robot, toy_checker):
    Q = np.tile(toy_robot.q_standing, (3, 1))
    Q[1, 0] = 0.28  # into the wall
    assert toy_checker.check_batch(Q).tolist() == [False, True, False]
    assert toy_checker.check_batch(Q[1]).tolist() == [True]
