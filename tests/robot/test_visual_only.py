"""A URDF that gives only visual geometry is checked for collisions with its visuals."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from passo.robot import load_robot

URDF = """<robot name="visual_only">
  <link name="base"><inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><origin xyz="0 0 0.1"/><geometry><box size="0.1 0.2 0.3"/></geometry></visual></link>
  <link name="arm"><inertial><mass value="0.5"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><geometry><sphere radius="0.05"/></geometry></visual></link>
  <joint name="j" type="revolute"><parent link="base"/><child link="arm"/><origin xyz="0 0 0.4"/>
    <axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
</robot>
"""


def test_visuals_stand_in_for_missing_collision_geometry(tmp_path: Path) -> None:
    path = tmp_path / "visual_only.urdf"
    path.write_text(URDF)
    robot = load_robot(path, humanoid=False)
    assert robot.collision_model.ngeoms == robot.visual_model.ngeoms == 2
    for c, v in zip(robot.collision_model.geometryObjects, robot.visual_model.geometryObjects, strict=True):
        assert c.parentJoint == v.parentJoint
        assert np.allclose(c.placement.homogeneous, v.placement.homogeneous)


def test_collision_geometry_is_kept_when_there_is_some(tmp_path: Path) -> None:
    text = URDF.replace('<visual><geometry><sphere radius="0.05"/></geometry></visual>',
                        '<visual><geometry><sphere radius="0.05"/></geometry></visual>'
                        '<collision><geometry><sphere radius="0.04"/></geometry></collision>')
    path = tmp_path / "mixed.urdf"
    path.write_text(text)
    robot = load_robot(path, humanoid=False)
    assert robot.collision_model.ngeoms == 1 and robot.visual_model.ngeoms == 2
