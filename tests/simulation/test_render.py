"""Keyframe camera: MuJoCo's free-camera placement, occlusion by world obstacles, view choice."""

from __future__ import annotations

import mujoco
import numpy as np

from passo.simulation.render import VIEWS, camera_position, choose_view, occluded

SCENE = """<mujoco><worldbody>
  <geom name="floor" type="plane" size="10 10 0.1"/>
  <geom name="wall" type="box" pos="{wx} {wy} 0.5" size="0.05 3 0.5"/>
  <body name="robot" pos="0 0 0.3"><freejoint/><geom type="capsule" size="0.05 0.2"/></body>
</worldbody></mujoco>"""


def _model(wall_x: float) -> tuple[mujoco.MjModel, mujoco.MjData]:
    m = mujoco.MjModel.from_xml_string(SCENE.format(wx=wall_x, wy=0.0))
    d = mujoco.MjData(m)
    mujoco.mj_forward(m, d)
    return m, d


def test_camera_position_is_where_mujoco_puts_the_free_camera() -> None:
    m, d = _model(5.0)
    cam = mujoco.MjvCamera()
    cam.type = mujoco.mjtCamera.mjCAMERA_FREE
    cam.lookat[:], cam.distance = [0.2, -0.1, 0.4], 2.5
    scene = mujoco.MjvScene(m, maxgeom=100)
    for az, el in VIEWS[:5]:
        cam.azimuth, cam.elevation = az, el
        mujoco.mjv_updateScene(m, d, mujoco.MjvOption(), mujoco.MjvPerturb(), cam, mujoco.mjtCatBit.mjCAT_ALL, scene)
        eyes = 0.5 * (np.array(scene.camera[0].pos) + np.array(scene.camera[1].pos))
        assert np.allclose(camera_position(cam.lookat, cam.distance, az, el), eyes, atol=1e-5)


def test_a_wall_between_eye_and_robot_blocks_the_default_view_and_another_is_chosen() -> None:
    lookat, dist = np.array([0.0, 0.0, 0.3]), 2.0
    targets = np.array([[0.0, 0.0, 0.3], [0.0, 0.0, 0.5], [0.0, 0.0, 0.05]])
    default = camera_position(lookat, dist, *VIEWS[0])  # front-left: x > 0 (azimuth 135°)
    m, d = _model(0.5 * default[0])  # a wall half-way to the default eye
    assert occluded(m, d, default, targets) == len(targets)
    az, el = choose_view(m, d, lookat, dist, targets)
    assert (az, el) != VIEWS[0]
    assert occluded(m, d, camera_position(lookat, dist, az, el), targets) == 0
    # the robot's own geometry and the floor never count as occluders
    m2, d2 = _model(50.0)
    assert occluded(m2, d2, default, targets) == 0
    assert choose_view(m2, d2, lookat, dist, targets) == VIEWS[0]


def test_an_eye_inside_an_obstacle_counts_as_blocked() -> None:
    m, d = _model(1.0)
    assert occluded(m, d, np.array([1.0, 0.0, 0.5]), np.array([[0.0, 0.0, 0.3]])) == 1
