"""The viewer in a real browser (headless Chromium through playwright).

Screenshots land in ``test-artifacts/viewer/`` to be looked at.
"""

from __future__ import annotations

import time

import numpy as np
import pytest

from passo.viewer.app import Viewer
from passo.viewer.server import find_free_port
from passo.world.floor_map import FloorMap

pytestmark = pytest.mark.browser


def _wait(cond, timeout=10.0):
    t0 = time.time()
    while not cond():
        if time.time() - t0 > timeout:
            return False
        time.sleep(0.1)
    return True


def _non_background_fraction(png_path) -> float:
    import matplotlib.image as mpimg

    img = mpimg.imread(png_path)[..., :3]
    return float(np.mean(np.abs(img - img[2, 2]).sum(axis=-1) > 0.05))


def _click_canvas_centre(page):
    bb = page.locator("canvas").first.bounding_box()
    page.mouse.click(bb["x"] + bb["width"] / 2, bb["y"] + bb["height"] / 2)


@pytest.fixture()
def map_viewer():
    occ = np.zeros((100, 150), dtype=np.int8)
    occ[40:60, 70:80] = 1
    v = Viewer(floor_map=FloorMap(occ, 0.02, origin=(-1.0, -1.0)), port=find_free_port())
    v.start()
    yield v
    v.stop()


def test_page_loads_map_and_click_sets_goal(open_page, map_viewer, artifacts):
    v = map_viewer
    page = open_page(v)
    assert v.handles.get("map")
    v.set_mode("goal")
    v.look_at_point((0.2, 0.1), 3.0)
    time.sleep(1.5)
    _click_canvas_centre(page)
    assert _wait(lambda: v.goal_pose is not None), "the click never reached the viewer"
    np.testing.assert_allclose(v.goal_pose[:2], (0.2, 0.1), atol=0.03)
    # a second click, to the -x side of the first (the panel is on the right), turns it to face -x
    bb = page.locator("canvas").first.bounding_box()
    time.sleep(0.6)
    page.mouse.click(bb["x"] + bb["width"] * 0.25, bb["y"] + bb["height"] / 2)
    assert _wait(lambda: v._click_stage is None), "the heading click never reached the viewer"
    assert abs(abs(v.goal_pose[2]) - np.pi) < 0.15
    page.screenshot(path=str(artifacts / "map_goal.png"))
    assert _non_background_fraction(artifacts / "map_goal.png") > 0.01
    hosts = {u.split("/")[2] for u in page.requests if u.startswith("http")}
    assert hosts <= {f"localhost:{v.port}", f"127.0.0.1:{v.port}"}, f"the page fetched from elsewhere: {hosts}"
    page.close()


@pytest.fixture(scope="module")
def room_robot():
    from passo.robot import load_robot
    from passo.world import builtin_world_route, load_world

    world = load_world("room")
    robot = load_robot("robovie-x")
    return world, robot, builtin_world_route("room")


def test_ghost_colour_matches_collision_check(open_page, room_robot, artifacts):
    from passo.collision.pose import check_pose
    from passo.viewer.app import GREEN, RED

    world, robot, (start, goal) = room_robot
    free_pose = start
    # a pose inside the partition wall: the midpoint between start and goal is cut by it
    wall_pose = ((start[0] + goal[0]) / 2, (start[1] + goal[1]) / 2, 0.0)
    truth = {p: check_pose(robot, world, p).free for p in (free_pose, wall_pose)}
    assert truth[free_pose] and not truth[wall_pose], "the test poses are not one free and one colliding"
    from passo.viewer.config import DisplayConfig

    config = DisplayConfig()
    config.octree.enabled = False  # thousands of cubes under software WebGL make each frame take seconds
    v = Viewer(world=world, robot=robot, port=find_free_port(), config=config)
    v.start()
    try:
        page = open_page(v)
        assert v.handles["map"] and v.handles["octree"] and v.robot_view.handles
        for name, pose in (("free", free_pose), ("collision", wall_pose)):
            v.set_mode("goal")
            v.look_at_point(pose[:2], 2.5)
            time.sleep(1.5)
            _click_canvas_centre(page)
            assert _wait(lambda pose=pose: v.goal_pose is not None and np.hypot(v.goal_pose[0] - pose[0], v.goal_pose[1] - pose[1]) < 0.05, 15)
            assert _wait(lambda: v.last_check is not None and v.last_check.pose == v.goal_pose
                         and v.ghost_color is not None, 20)
            assert v.last_check.free == check_pose(robot, world, v.goal_pose).free
            assert v.ghost_color == (GREEN if truth[pose] else RED)
            if not truth[pose]:
                assert v.last_check.links, "a colliding ghost names its links"
            time.sleep(1.0)
            page.screenshot(path=str(artifacts / f"ghost_{name}.png"))
            v._click_stage = None
        page.close()
    finally:
        v.stop()


def test_playing_a_walk_moves_the_robot(open_page, artifacts):
    from passo.footsteps import FootstepPlannerParams
    from passo.robot import load_robot
    from passo.world import load_world

    v = Viewer(world=load_world("empty"), robot=load_robot("robovie-x"), start=(0.0, 0.0, 0.0),
               goal=(0.25, 0.0, 0.0), port=find_free_port())
    v.start()
    try:
        v.footstep_params = FootstepPlannerParams(time_limit=1.0)
        assert v.plan().found
        v.build_walk()
        page = open_page(v)
        handle = v.robot_view.handles[0][1]
        before = np.array(handle.position, dtype=float)
        # dispatch the click (no wait for the page to be idle: software WebGL keeps it busy)
        page.get_by_role("button", name="Play").dispatch_event("click")
        assert _wait(lambda: v.time_now > 1.0, 20), "Play did not start the animation"
        page.screenshot(path=str(artifacts / "walk_playing.png"))
        assert _wait(lambda: not v._playing.is_set(), 30)
        after = np.array(handle.position, dtype=float)
        assert np.linalg.norm(after[:2] - before[:2]) > 0.1, "the robot did not move along the walk"
        page.close()
    finally:
        v.stop()
