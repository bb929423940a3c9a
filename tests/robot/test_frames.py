"""Frames: hand-computed forward kinematics, transforms between frames, the frame tree."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from passo.errors import FrameNotFound, InvalidArgument
from passo.robot import Robot
from passo.robot.frames import frame_tree_dot, transform, world_pose, write_frame_tree


def _Ry(t: float) -> np.ndarray:
    c, s = np.cos(t), np.sin(t)
    return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])


def test_fk_of_a_hand_computed_configuration(robovie: Robot) -> None:
    """Robovie-X's left leg with hip pitch a, knee b, ankle pitch c, from its URDF numbers:
    hip at (0, 0.033, -0.025); thigh and shin 0.07 m; the ankle at
    hip + R_y(a)(0,0,-0.07) + R_y(a+b)(0,0,-0.07); the foot turned by R_y(a+b+c)."""
    a, b, c = -0.4, 0.9, -0.2
    base = pin.SE3(pin.utils.rpyToMatrix(0, 0, 0.3), np.array([0.5, -0.2, 0.3]))
    q = robovie.q_from(pin.SE3ToXYZQUAT(base), {"l_hip_pitch": a, "l_knee_pitch": b, "l_ankle_pitch": c,
                                                "l_hip_roll": 0.0, "l_ankle_roll": 0.0})
    down = np.array([0.0, 0.0, -0.07])
    p_base_ankle = np.array([0, 0.033, -0.025]) + _Ry(a) @ down + _Ry(a + b) @ down
    T = world_pose(robovie, q, "l_foot")
    assert T.translation == pytest.approx(base.act(p_base_ankle), abs=1e-12)
    assert T.rotation == pytest.approx(base.rotation @ _Ry(a + b + c), abs=1e-12)


@settings(max_examples=25, deadline=None)
@given(st.lists(st.floats(-1.0, 1.0), min_size=17, max_size=17))
def test_transforms_compose_and_invert(robovie: Robot, values: list[float]) -> None:
    r = robovie
    q = r.q_from((0.1, 0.2, 0.3), np.clip(values, r.lower, r.upper))
    T_ab = transform(r, q, "l_forearm", "r_foot")
    T_bc = transform(r, q, "r_foot", "head")
    T_ac = transform(r, q, "l_forearm", "head")
    assert (T_ab * T_bc).homogeneous == pytest.approx(T_ac.homogeneous, abs=1e-10)
    assert (T_ab * transform(r, q, "r_foot", "l_forearm")).homogeneous == pytest.approx(np.eye(4), abs=1e-10)
    assert transform(r, q, "world", "head").homogeneous == pytest.approx(
        world_pose(r, q, "head").homogeneous, abs=1e-12)


def test_unknown_frame_and_bad_q(robovie: Robot) -> None:
    with pytest.raises(FrameNotFound, match="l_foot"):
        transform(robovie, robovie.q_standing, "world", "left_foot")
    with pytest.raises(InvalidArgument, match="nq = 24"):
        world_pose(robovie, np.zeros(3), "l_foot")


def test_frame_tree_dot_and_png(mini: Robot, tmp_path: Path) -> None:
    dot = frame_tree_dot(mini)
    for lk in mini.link_names:
        assert f'"{lk}"' in dot
    assert dot.count("->") == len(mini.description.joints) + 1  # + the virtual joint from world
    png = write_frame_tree(mini, tmp_path / "frames.png")
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert write_frame_tree(mini, tmp_path / "frames.dot").read_text() == dot
    with pytest.raises(InvalidArgument, match=".dot, .png"):
        write_frame_tree(mini, tmp_path / "frames.txt")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["frames.dot", "frames.png"]
