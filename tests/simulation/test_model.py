"""The MuJoCo model: free base, servos, floor, obstacles, meshes, and what MuJoCo rejects."""

from __future__ import annotations

from pathlib import Path
from types import SimpleNamespace

import mujoco
import numpy as np
import pytest
import trimesh
from tests.simulation.conftest import hold, make_testbot_urdf, standin_robot

from passo.errors import SimulationError, TrajectoryError
from passo.simulation import SimulationParams, build_reference, build_sim_model


def test_free_base_servos_and_floor(testbot: SimpleNamespace) -> None:
    params = SimulationParams(kp=5.0, kd=0.2, joints={"l_knee": {"kp": 7.0, "effort": 0.4}})
    sim = build_sim_model(testbot, None, params)
    m = sim.model
    assert m.jnt_type[0] == mujoco.mjtJoint.mjJNT_FREE
    assert m.nu == len(testbot.joint_names) == m.nv - 6
    k = testbot.joint_names.index("l_knee")
    assert sim.kp[k] == 7.0 and sim.effort[k] == 0.4 and sim.kd[k] == 0.2
    assert np.all(np.delete(sim.effort, k) == 1.5)  # the URDF's effort limits
    assert sim.mass == pytest.approx(1.16, rel=1e-6)
    assert mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, "passo_floor") >= 0
    assert m.opt.timestep == params.timestep


def test_servo_applies_pd_law_within_torque_limit(testbot: SimpleNamespace) -> None:
    sim = build_sim_model(testbot, None, SimulationParams(kp=4.0, kd=0.5))
    m, d = sim.model, mujoco.MjData(sim.model)
    d.qpos[:] = sim.qpos_from([0, 0, 1.0, 0, 0, 0, 1], np.zeros(m.nu))
    d.qvel[sim.dof_adr] = 0.3
    d.ctrl[:] = 0.1
    mujoco.mj_forward(m, d)
    expected = np.clip(4.0 * 0.1 - 0.5 * 0.3, -1.5, 1.5)
    assert np.allclose(d.actuator_force, expected)
    d.ctrl[:] = 2.0  # asks for 8 N m: clipped at the URDF's 1.5
    mujoco.mj_forward(m, d)
    assert np.allclose(d.actuator_force, 1.5)


def test_robot_mujoco_rejects_is_a_clear_error(massless_bot: SimpleNamespace) -> None:
    with pytest.raises(SimulationError, match=r"MuJoCo cannot compile.*mass"):
        build_sim_model(massless_bot, None, SimulationParams())


def test_trajectory_columns_must_match_the_robot(testbot: SimpleNamespace) -> None:
    sim = build_sim_model(testbot, None, SimulationParams())
    traj = hold(testbot, np.zeros(len(testbot.joint_names)), 0.22, 0.1)
    traj.joint_names[0] = "no_such_joint"
    with pytest.raises(TrajectoryError, match=r"missing l_hip_yaw.*not in the robot: no_such_joint"):
        build_reference(sim, traj)


def test_obstacle_boxes_near_the_walk_and_not_the_floor_slab(testbot: SimpleNamespace) -> None:
    boxes = np.array([[0.0, 0.0, 0.0, 10.0, 10.0, 0.05],   # floor slab: left to the plane
                      [0.5, 0.0, 0.1, 0.1, 0.1, 0.2],      # near: added
                      [9.0, 9.0, 0.1, 0.1, 0.1, 0.2]])     # far from the walk: skipped
    world = SimpleNamespace(resolution=0.05, mesh=None, occupied_boxes=lambda: boxes)
    region = np.array([[-1.0, -1.0], [1.0, 1.0]])
    sim = build_sim_model(testbot, world, SimulationParams(), region=region)
    m = sim.model
    assert sim.world_info == {"obstacles": "boxes", "count": 1, "floor_z": 0.0}
    gid = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, "passo_box_0")
    assert np.allclose(m.geom_size[gid], [0.05, 0.05, 0.1])


def test_mesh_world_as_convex_pieces(testbot: SimpleNamespace) -> None:
    step = trimesh.creation.box(extents=[0.3, 0.3, 0.05])
    step.apply_translation([0.6, 0.0, 0.025])
    wall = trimesh.creation.box(extents=[0.05, 2.0, 0.5])
    wall.apply_translation([-0.7, 0.0, 0.25])
    corner = np.array([[0, 0], [0.6, 0], [0.6, 0.2], [0.2, 0.2], [0.2, 0.6], [0, 0.6]], dtype=float)
    ell = trimesh.creation.extrude_triangulation(corner, np.array([[0, 1, 2], [0, 2, 3], [0, 3, 4], [0, 4, 5]]), 0.1)
    ell.apply_translation([0.0, 0.3, 0.0])  # an L-shaped block: one non-convex component
    assert ell.is_watertight and ell.volume < 0.9 * ell.convex_hull.volume
    world = SimpleNamespace(resolution=0.02, mesh=trimesh.util.concatenate([step, wall, ell]))
    sim = build_sim_model(testbot, world, SimulationParams(obstacles="mesh"),
                          region=np.array([[-1.0, -1.0], [1.0, 1.0]]))
    m = sim.model
    assert sim.world_info["count"] >= 3
    d = mujoco.MjData(m)
    mujoco.mj_forward(m, d)
    pts = []
    for g in range(m.ngeom):
        if m.geom_type[g] == mujoco.mjtGeom.mjGEOM_MESH and not sim.robot_bodies[m.geom_bodyid[g]]:
            k = m.geom_dataid[g]
            v = m.mesh_vert[m.mesh_vertadr[k]:m.mesh_vertadr[k] + m.mesh_vertnum[k]]
            pts.append(d.geom_xpos[g] + v @ d.geom_xmat[g].reshape(3, 3).T)
    lo, hi = np.vstack(pts).min(axis=0), np.vstack(pts).max(axis=0)
    assert np.allclose(lo, [-0.725, -1.0, 0.0], atol=1e-6) and np.allclose(hi, [0.75, 1.0, 0.5], atol=1e-6)
    # the L is cut into cell hulls that cover it and leave its inner corner empty
    in_ell = np.vstack([p for p in pts if p[:, 2].max() <= 0.1 + 1e-6 and p[:, 1].min() >= 0.3 - 1e-6])
    assert np.allclose(in_ell.min(axis=0), [0.0, 0.3, 0.0], atol=1e-6)
    assert np.allclose(in_ell.max(axis=0), [0.6, 0.9, 0.1], atol=1e-6)
    from scipy.spatial import Delaunay

    notch = np.array([0.45, 0.75, 0.05])  # inside the L's inner corner: free space
    assert not any(Delaunay(p).find_simplex(notch) >= 0 for p in pts)
    assert any(Delaunay(p).find_simplex([0.1, 0.4, 0.05]) >= 0 for p in pts)  # inside the L



def test_package_uri_meshes_are_resolved_and_converted(tmp_path: Path) -> None:
    pkg = tmp_path / "ws" / "bot_description"
    (pkg / "meshes").mkdir(parents=True)
    foot = trimesh.creation.box(extents=[0.09, 0.05, 0.01])
    foot.export(pkg / "meshes" / "foot.stl")
    foot.export(pkg / "meshes" / "foot.dae")
    text = make_testbot_urdf()
    text = text.replace('<collision><origin xyz="0 0 -0.02"/><geometry><box size="0.09 0.05 0.01"/></geometry>',
                        '<collision><origin xyz="0 0 -0.02"/><geometry><mesh filename="package://bot_description/meshes/foot.stl"/></geometry>', 1)
    text = text.replace('<visual><origin xyz="0 0 -0.02"/><geometry><box size="0.09 0.05 0.01"/></geometry>',
                        '<visual><origin xyz="0 0 -0.02"/><geometry><mesh filename="package://bot_description/meshes/foot.dae"/></geometry>', 1)
    assert "package://" in text
    urdf = tmp_path / "elsewhere" / "bot.urdf"
    urdf.parent.mkdir()
    urdf.write_text(text)
    robot = standin_robot(urdf)
    sim = build_sim_model(robot, None, SimulationParams(), package_paths=(str(tmp_path / "ws"),))
    m = sim.model
    assert m.nmesh == 2
    for k in range(m.nmesh):
        v = m.mesh_vert[m.mesh_vertadr[k]:m.mesh_vertadr[k] + m.mesh_vertnum[k]]
        # MuJoCo stores a mesh in its principal axes: compare the sorted extents
        assert np.allclose(np.sort(v.max(axis=0) - v.min(axis=0)), [0.01, 0.05, 0.09], atol=1e-6)
    from passo.errors import PackageNotFound

    with pytest.raises(PackageNotFound):
        build_sim_model(robot, None, SimulationParams())


@pytest.mark.parametrize("turned", [False, True])
def test_y_up_collada_meshes_are_turned_as_passo_turned_them(tmp_path: Path, turned: bool) -> None:
    """A robot whose y-up COLLADA meshes passo turned z-up (``Robot.collada_up_axis``) gets the
    same turn in MuJoCo; one read raw stays raw. trimesh writes ``<up_axis>Y_UP</up_axis>``."""
    foot = trimesh.creation.box(extents=[0.09, 0.05, 0.01])
    foot.export(tmp_path / "foot.dae")
    assert b"Y_UP" in (tmp_path / "foot.dae").read_bytes()
    text = make_testbot_urdf().replace(
        '<collision><origin xyz="0 0 -0.02"/><geometry><box size="0.09 0.05 0.01"/></geometry>',
        f'<collision><origin xyz="0 0 -0.02"/><geometry><mesh filename="{tmp_path / "foot.dae"}"/></geometry>', 1)
    urdf = tmp_path / "bot.urdf"
    urdf.write_text(text)
    robot = standin_robot(urdf)
    robot.collada_up_axis = turned
    sim = build_sim_model(robot, None, SimulationParams())
    m, d = sim.model, mujoco.MjData(sim.model)
    mujoco.mj_forward(m, d)
    (g,) = [g for g in range(m.ngeom) if m.geom_type[g] == mujoco.mjtGeom.mjGEOM_MESH]
    k = m.geom_dataid[g]
    v = m.mesh_vert[m.mesh_vertadr[k]:m.mesh_vertadr[k] + m.mesh_vertnum[k]]
    world = v @ d.geom_xmat[g].reshape(3, 3).T + d.geom_xpos[g]
    body = d.xmat[m.geom_bodyid[g]].reshape(3, 3)  # extents in the foot body's frame
    ext = np.ptp(world @ body, axis=0)
    want = [0.09, 0.01, 0.05] if turned else [0.09, 0.05, 0.01]  # R_x(+90°): y → z, z → −y
    assert np.allclose(ext, want, atol=1e-6)


def test_joints_without_urdf_effort_get_the_strongest_servo(tmp_path: Path) -> None:
    text = make_testbot_urdf().replace('effort="1.5"', 'effort="2.5"', 1).replace('effort="1.5"', 'effort="0"', 1)
    path = tmp_path / "bot.urdf"
    path.write_text(text)
    robot = standin_robot(path)
    sim = build_sim_model(robot, None, SimulationParams())
    assert len(sim.effort_fallback) == 1
    k = robot.joint_names.index(sim.effort_fallback[0])
    assert sim.effort[k] == 2.5
