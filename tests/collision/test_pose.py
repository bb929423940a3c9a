"""The pose check (thesis §5.9): the standing robot at (x, y, yaw), free or which links."""

from __future__ import annotations

import numpy as np
import pytest

from passo.collision import RobotCollisionChecker, check_pose
from passo.collision.pose_plot import render_pose_check
from passo.errors import InvalidArgument
from passo.world import builtin_world_route


@pytest.mark.parametrize("name", ["robovie", "mini"])
def test_route_start_is_free(name, request, real_room):
    robot = request.getfixturevalue(name)
    start, goal = builtin_world_route("room")
    for pose in (start, goal):
        res = check_pose(robot, real_room, pose)
        assert res.free, res.report
        assert res.floor_z == pytest.approx(0.0, abs=1e-9)
        # the soles lie on the floor: their corners at z = floor
        for s in res.soles.values():
            assert np.allclose(s[:, 2], res.floor_z, atol=1e-6)


def test_in_the_wall_names_links_and_agrees_with_the_exact_checker(robovie, real_room):
    res = check_pose(robovie, real_room, (0.03, 0.7, 0.3))  # the room's wall is at x ≤ 0
    assert not res.free and res.links
    exact = RobotCollisionChecker(robovie, real_room, floor_z=res.floor_z).check(res.q)
    assert exact.links == res.links


def test_on_a_box_the_robot_stands_on_its_top(robovie):
    from tests.collision.worlds import BoxWorld, box

    w = BoxWorld(np.array([box([-1, -1, -0.04], [1, 1, 0]), box([-0.2, -0.2, 0], [0.2, 0.2, 0.04])]))
    res = check_pose(robovie, w, (0.0, 0.0, 0.0))
    assert res.floor_z == pytest.approx(0.04)
    assert res.free
    assert res.q[2] == pytest.approx(robovie.q_standing[2] + 0.04)


def test_png_is_written(robovie, real_room, tmp_path):
    res = check_pose(robovie, real_room, (0.03, 0.7, 0.3))
    out = tmp_path / "pose.png"
    render_pose_check(robovie, real_room, res, out)
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert [p.name for p in tmp_path.iterdir()] == ["pose.png"]


@pytest.mark.parametrize("pose", [(0.0, float("nan"), 0.0), (0.0, 0.0), "abc", (1, 2, float("inf"))])
def test_bad_poses(robovie, real_room, pose):
    with pytest.raises(InvalidArgument, match="pose"):
        check_pose(robovie, real_room, pose)
