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
