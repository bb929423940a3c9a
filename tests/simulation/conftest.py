"""Fixtures of the simulation tests: a small generated biped and trajectories for it.

The biped (``testbot``) is written here, not taken from the built-in robots, so these tests
do not depend on their names; a stand-in robot object gives the simulation what it reads of a
:class:`passo.robot.Robot` (URDF path, pinocchio model, joints, efforts, legs and soles).
"""

from __future__ import annotations

from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pinocchio as pin
import pytest

from passo.trajectory import JointTrajectory

LEG = [("hip_yaw", "0 0 1"), ("hip_roll", "1 0 0"), ("hip_pitch", "0 1 0"),
       ("knee", "0 1 0"), ("ankle_pitch", "0 1 0"), ("ankle_roll", "1 0 0")]
THIGH, SHIN, HIP_Y = 0.09, 0.09, 0.035
FOOT = (0.09, 0.05, 0.01)  # length, width, thickness [m]
ANKLE_H = 0.025


def _inertial(mass: float, size: tuple[float, float, float], xyz: str = "0 0 0") -> str:
    a, b, c = size
    ixx, iyy, izz = (mass * (b * b + c * c) / 12, mass * (a * a + c * c) / 12, mass * (a * a + b * b) / 12)
    return (f'<inertial><origin xyz="{xyz}"/><mass value="{mass}"/>'
            f'<inertia ixx="{ixx:.3e}" iyy="{iyy:.3e}" izz="{izz:.3e}" ixy="0" ixz="0" iyz="0"/></inertial>')


def _box_link(name: str, mass: float, size: tuple[float, float, float], xyz: str = "0 0 0",
              collide: bool = True) -> str:
    geo = f'<origin xyz="{xyz}"/><geometry><box size="{size[0]} {size[1]} {size[2]}"/></geometry>'
    col = f"<collision>{geo}</collision>" if collide else ""
    return f'<link name="{name}">{_inertial(mass, size, xyz)}<visual>{geo}</visual>{col}</link>'


def make_testbot_urdf(massless_link: bool = False) -> str:
    """A 6-DoF-leg biped of ~0.3 m and ~1.2 kg, feet flat on z = 0 at zero joint angles."""
    parts = ['<robot name="testbot">', _box_link("pelvis", 0.35, (0.06, 0.1, 0.04)),
             _box_link("chest", 0.35, (0.06, 0.1, 0.09), xyz="0 0 0.065", collide=False),
             '<joint name="waist" type="fixed"><parent link="pelvis"/><child link="chest"/></joint>']
    for side, sign in (("l", 1), ("r", -1)):
        parent = "pelvis"
        for k, (jn, axis) in enumerate(LEG):
            link = f"{side}_{jn}_link"
            if jn == "knee":
                origin = f"0 0 {-THIGH}"
            elif jn == "ankle_pitch":
                origin = f"0 0 {-SHIN}"
            elif k == 0:
                origin = f"0 {sign * HIP_Y} -0.02"
            else:
                origin = "0 0 0"
            if jn == "hip_pitch":
                parts.append(_box_link(link, 0.06, (0.03, 0.03, THIGH), xyz=f"0 0 {-THIGH / 2}", collide=False))
            elif jn == "knee":
                parts.append(_box_link(link, 0.05, (0.03, 0.03, SHIN), xyz=f"0 0 {-SHIN / 2}", collide=False))
            elif jn == "ankle_roll":
                parts.append(_box_link(f"{side}_foot", 0.06, FOOT, xyz=f"0 0 {-ANKLE_H + FOOT[2] / 2}"))
                link = f"{side}_foot"
            else:
                parts.append(_box_link(link, 0.02, (0.02, 0.02, 0.02), collide=False))
            parts.append(
                f'<joint name="{side}_{jn}" type="revolute"><parent link="{parent}"/><child link="{link}"/>'
                f'<origin xyz="{origin}"/><axis xyz="{axis}"/>'
                f'<limit lower="-1.5" upper="1.5" effort="1.5" velocity="6"/></joint>')
            parent = link
    if massless_link:
        parts.append('<link name="antenna"><visual><geometry><box size="0.01 0.01 0.05"/></geometry></visual></link>')
        parts.append('<joint name="antenna_joint" type="revolute"><parent link="chest"/><child link="antenna"/>'
                     '<axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>')
    parts.append("</robot>")
    return "\n".join(parts)


def standin_robot(urdf_path: Path) -> SimpleNamespace:
    """What the simulation reads of a passo Robot, built straight from the URDF."""
    model = pin.buildModelFromUrdf(str(urdf_path), pin.JointModelFreeFlyer())
    joint_names = [n for n in model.names[2:]]
    effort = np.array([model.effortLimit[model.joints[model.getJointId(n)].idx_v] for n in joint_names])
    legs = {}
    for side, s in (("left", "l"), ("right", "r")):
        T = pin.SE3(np.eye(3), np.array([0.0, 0.0, -ANKLE_H]))
        legs[side] = SimpleNamespace(side=side, joints=[f"{s}_{jn}" for jn, _ in LEG],
                                     foot_frame=f"{s}_foot", T_foot_sole=T)
    z0 = THIGH + SHIN + ANKLE_H + 0.02
    q = pin.neutral(model)
    q[2] = z0
    return SimpleNamespace(name="testbot", urdf_path=Path(urdf_path), model=model,
                           joint_names=joint_names, effort_limit=effort,
                           humanoid=SimpleNamespace(legs=legs), q_standing=q)


def crouch(robot: SimpleNamespace, knee: float = 0.5) -> tuple[np.ndarray, float]:
    """Joint vector of a symmetric crouch (hip, knee, ankle pitch) and the base height."""
    joints = np.zeros(len(robot.joint_names))
    for s in ("l", "r"):
        joints[robot.joint_names.index(f"{s}_hip_pitch")] = -knee / 2
        joints[robot.joint_names.index(f"{s}_knee")] = knee
        joints[robot.joint_names.index(f"{s}_ankle_pitch")] = -knee / 2
    z = 0.02 + ANKLE_H + (THIGH + SHIN) * np.cos(knee / 2)
    return joints, float(z)


def hold(robot: SimpleNamespace, joints: np.ndarray, z: float, duration: float, dt: float = 0.01) -> JointTrajectory:
    """A trajectory that holds one pose for ``duration`` seconds."""
    t = np.arange(0.0, duration + 1e-9, dt)
    base = np.tile([0.0, 0.0, z, 0.0, 0.0, 0.0, 1.0], (len(t), 1))
    return JointTrajectory(time=t, base=base, joint_names=robot.joint_names, positions=np.tile(joints, (len(t), 1)))


@pytest.fixture(scope="session")
def testbot(tmp_path_factory: pytest.TempPathFactory) -> SimpleNamespace:
    d = tmp_path_factory.mktemp("testbot")
    path = d / "testbot.urdf"
    path.write_text(make_testbot_urdf())
    return standin_robot(path)


@pytest.fixture(scope="session")
def massless_bot(tmp_path_factory: pytest.TempPathFactory) -> SimpleNamespace:
    d = tmp_path_factory.mktemp("massless")
    path = d / "massless.urdf"
    path.write_text(make_testbot_urdf(massless_link=True))
    return standin_robot(path)
