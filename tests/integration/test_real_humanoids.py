"""passo's pipeline on humanoid URDFs that others wrote (PyPI ``example-robot-data``).

Each robot goes through every stage a walk needs: the humanoid description (legs, feet, soles),
the standing configuration (soles flat on z = 0, CoM over the support polygon), the leg IK
(structure recognized, FK → IK → FK round trip), the standing check on the ``empty`` world
(free under the robot's own self-collision matrix), a footstep plan and a walk whose multibody
ZMP stays in the support polygon. Nothing here names a robot's links in ``src``: the robots are
found by their files only. Skipped when the package is absent; robots are loaded once.
"""

from __future__ import annotations

from itertools import pairwise
from typing import Any

import numpy as np
import pinocchio as pin
import pytest
from tests.integration.routes import robots_dir
from tests.robot.humanoid_checks import check_description

from passo.balance import signed_distance, sole_polygons_world, support_polygon
from passo.progress import set_quiet

ROBOTS = robots_dir()
pytestmark = pytest.mark.skipif(ROBOTS is None, reason="example-robot-data is not installed")

# name → (URDF inside example-robot-data, the leg IK kind its legs must get)
HUMANOIDS: dict[str, tuple[str, str]] = {
    "talos": ("talos_data/robots/talos_reduced.urdf", "analytic6"),
    "romeo": ("romeo_description/urdf/romeo_small.urdf", "analytic6"),
    "icub": ("icub_description/robots/icub_reduced.urdf", "analytic6"),  # y-up COLLADA meshes
    "g1": ("g1_description/urdf/g1_29dof_rev_1_0.urdf", "numerical"),  # hip axes offset
    "alexander": ("alexander_description/urdf/alexander_v1.lowerBodyOnly.urdf", "numerical"),
    "human": ("human_description/robots/human.urdf", "analytic6"),  # y-up, visual geometry only
}
NAMES = list(HUMANOIDS)
START, GOAL = (0.0, 0.0, 0.0), (0.6, 0.1, 0.3)  # a short walk with a turn, inside `empty`


def _xfail(reason: str) -> pytest.MarkDecorator:
    return pytest.mark.xfail(reason=reason, strict=False, run=not reason.startswith(NOT_RUN))


NOT_RUN = "(not run: "  # a known failure too slow to repeat in the 60 s budget


WALK_XFAIL = {  # robot → why passo.pipeline.walk_footsteps does not give a valid walk yet
    # romeo passes since the fit raises the CoM for a leg bent against its ankle limit; g1's
    # 10.7 mm ZMP excursion at lift-off and iCub's unreachable stance ankle no longer occur
    # (with the 2026-12-25 changes: legs read on their own, the clearance table, the walk fit)
    "icub": "walking: the right thigh (r_upper_leg) meets the root link on 258 of 1601 ticks from "
            "t≈0.99 s (a swing with the CoM lowered: the thigh lifts into the pelvis), and the "
            "multibody ZMP falls under the 5 mm margin in places (the fit's ZMP rounds stretch "
            "steps 3, 5, 8 and 10); the apex lowering for lowered swings does not clear it yet",
}
COLLISION_XFAIL: dict[str, str] = {}  # Talos: its arms were 12 mm from the thighs; see standing.clear_arms


def _params(names: list[str], marks: dict[str, str]) -> list[Any]:
    return [pytest.param(n, marks=_xfail(marks[n])) if n in marks else n for n in names]


@pytest.fixture(scope="module")
def cache() -> dict[str, Any]:
    set_quiet(True)
    return {}


def _robot(cache: dict[str, Any], name: str) -> Any:
    from passo.robot import load_robot

    assert ROBOTS is not None
    key = ("robot", name)
    if key not in cache:
        path = ROBOTS / HUMANOIDS[name][0]
        if not path.is_file():
            pytest.skip(f"{path.name} is not in this version of example-robot-data")
        cache[key] = load_robot(path, package_paths=[ROBOTS])
    return cache[key]


def _world(cache: dict[str, Any]) -> tuple[Any, Any]:
    from passo.world import load_world

    if "world" not in cache:
        world = load_world("empty")
        cache["world"] = (world, world.floor_map())
    return cache["world"]


def _plan(cache: dict[str, Any], name: str) -> Any:
    from passo.footsteps import FootstepPlanner, FootstepPlannerParams

    key = ("plan", name)
    if key not in cache:
        robot, (_, fm) = _robot(cache, name), _world(cache)
        params = FootstepPlannerParams(until_first_solution=True, time_limit=10.0)
        cache[key] = FootstepPlanner(fm, robot.humanoid, params).plan(START, GOAL)
    return cache[key]


def _walk(cache: dict[str, Any], name: str) -> Any:
    from passo.pipeline import walk_footsteps
    from passo.walking import WalkingParams

    key = ("walk", name)
    if key not in cache:
        plan = _plan(cache, name)
        if plan.status != "exact":
            pytest.skip(f"no footstep plan for {name} ({plan.status})")
        try:
            cache[key] = walk_footsteps(_robot(cache, name), plan, WalkingParams(), floor_map=_world(cache)[1])
        except Exception as e:  # kept, so that the ZMP and collision tests fail alike
            cache[key] = e
    if isinstance(cache[key], Exception):
        raise cache[key]
    return cache[key]


@pytest.mark.parametrize("name", NAMES)
def test_humanoid_description_is_plausible(cache: dict[str, Any], name: str) -> None:
    robot = _robot(cache, name)
    h = robot.humanoid
    check_description(h)
    assert robot.collada_up_axis == (name == "icub")  # only iCub's meshes need their declared up axis
    up = robot.q_standing[3:7]  # the root's orientation: only the y-up model is turned
    assert (abs(abs(up[3]) - 1.0) < 1e-9 or abs(abs(up[2]) - 1.0) < 1e-9) == (name != "human")
    lim = h.step_limits
    assert lim.max_inward < h.foot_separation < lim.max_outward


@pytest.mark.parametrize("name", NAMES)
def test_standing_on_flat_soles_with_the_com_over_the_feet(cache: dict[str, Any], name: str) -> None:
    robot = _robot(cache, name)
    q = robot.q_standing
    data = robot.new_data()
    pin.framesForwardKinematics(robot.model, data, q)
    soles = {}
    for side, leg in robot.humanoid.legs.items():
        T = data.oMf[robot.frame_id(leg.foot_frame)] * leg.T_foot_sole
        assert abs(T.translation[2]) < 1e-6, f"{side} sole at z = {T.translation[2]:.2e}"
        assert T.rotation == pytest.approx(np.eye(3), abs=1e-5)  # flat, facing +x
        soles[side] = T.translation
    assert soles["left"][1] > soles["right"][1]  # left is +y
    # independent polygon: the corners from the sole spec, through the standing FK
    poly = support_polygon(sole_polygons_world(robot, q))
    own = support_polygon([np.asarray(leg.sole) + soles[s][:2] for s, leg in robot.humanoid.legs.items()])
    assert signed_distance(np.zeros(2), own) == pytest.approx(signed_distance(np.zeros(2), poly), abs=1e-6)
    com = pin.centerOfMass(robot.model, data, q)
    margin = float(signed_distance(com[:2], poly))
    half_width = min(leg.sole_size[1] for leg in robot.humanoid.legs.values()) / 2
    assert margin > 0.5 * half_width, f"CoM margin {margin:.4f} m"
    assert 0.3 * robot.humanoid.height < com[2] < 0.8 * robot.humanoid.height


@pytest.mark.parametrize("name", NAMES)
def test_leg_ik_round_trip(cache: dict[str, Any], name: str) -> None:
    from passo.kinematics import LegIK

    robot = _robot(cache, name)
    rng = np.random.default_rng(7)
    for side in ("left", "right"):
        ik = LegIK.for_leg(robot, side)
        assert ik.kind == HUMANOIDS[name][1], ik.reason
        idx = [robot.joint_names.index(j) for j in ik.joints]
        lo, hi = robot.lower[idx], robot.upper[idx]
        stand = np.array([robot.humanoid.standing[j] for j in ik.joints])
        n = 24 if ik.kind.startswith("analytic") else 6
        q = np.clip(stand + rng.uniform(-0.3, 0.3, (n, len(idx))), lo, hi)  # reachable poses
        T = ik.fk(q)
        q_ik, ok = ik.solve(T)
        assert np.mean(ok) >= 0.9, f"{side}: {np.sum(~ok)} of {n} reachable poses not solved"
        T2 = ik.fk(q_ik[ok])
        assert np.max(np.abs(T2 - T[ok])) < 1e-5
        assert np.all((q_ik[ok] >= lo - 1e-9) & (q_ik[ok] <= hi + 1e-9))
        # the same frames through pinocchio's own FK of the whole robot
        qf = robot.q_standing.copy()
        qf[[robot.joint_q_index(j) for j in ik.joints]] = q_ik[np.flatnonzero(ok)[0]]
        data = robot.new_data()
        pin.framesForwardKinematics(robot.model, data, qf)
        leg = robot.humanoid.legs[side]
        T_pf = data.oMf[robot.frame_id(robot.humanoid.pelvis)].actInv(data.oMf[robot.frame_id(leg.foot_frame)])
        assert T_pf.homogeneous == pytest.approx(T[np.flatnonzero(ok)[0]], abs=1e-5)


@pytest.mark.parametrize("name", NAMES)
def test_standing_robot_is_free_on_the_empty_world(cache: dict[str, Any], name: str) -> None:
    from passo.collision.pose import check_pose

    robot = _robot(cache, name)
    res = check_pose(robot, _world(cache)[0], (0.0, 0.0, 0.0))
    assert res.free, f"colliding: {res.report.pairs}"


@pytest.mark.parametrize("name", NAMES)
def test_footstep_plan_stays_within_the_step_limits(cache: dict[str, Any], name: str) -> None:
    robot, plan = _robot(cache, name), _plan(cache, name)
    assert plan.status == "exact", plan.status
    lim = robot.humanoid.step_limits
    steps = plan.footsteps
    assert len(steps) >= 4 and steps[-1].x == pytest.approx(GOAL[0], abs=0.1)
    for stance, swing in pairwise(steps[1:]):
        assert stance.side != swing.side
        c, s = np.cos(stance.yaw), np.sin(stance.yaw)
        dx = c * (swing.x - stance.x) + s * (swing.y - stance.y)
        dy = (-s * (swing.x - stance.x) + c * (swing.y - stance.y)) * (1 if swing.side == "left" else -1)
        assert -lim.max_backward - 1e-6 <= dx <= lim.max_forward + 1e-6
        assert lim.max_inward - 0.02 <= dy <= lim.max_outward + 1e-6  # lattice rounding inward


@pytest.mark.parametrize("name", _params(NAMES, WALK_XFAIL))
def test_walk_keeps_the_multibody_zmp_in_the_support_polygon(cache: dict[str, Any], name: str) -> None:
    from passo.balance import zmp_multibody_trajectory

    out = _walk(cache, name)
    robot, plan, q = _robot(cache, name), out.plan, out.body.q
    # independent check: the multibody ZMP from central differences of the joint trajectory
    dt = float(plan.time[1] - plan.time[0])
    back = np.array([pin.difference(robot.model, a, b) for a, b in pairwise(q[:-1])])
    ahead = np.array([pin.difference(robot.model, a, b) for a, b in pairwise(q[1:])])
    zmp = zmp_multibody_trajectory(robot, q[1:-1], (back + ahead) / (2 * dt), (ahead - back) / dt**2)
    assert np.allclose(zmp, out.zmp.zmp[1:-1], atol=0.01)
    required = out.params.check_margin  # 5 mm by default
    assert np.all(plan.zmp_margins(np.vstack([zmp[:1], zmp, zmp[-1:]])) > required - 0.002)
    assert out.zmp.fraction_outside == 0.0 and out.zmp.min_margin >= required, out.zmp.to_json()
    assert out.limits.ok, out.limits.to_json()


@pytest.mark.parametrize("name", _params(NAMES, {**WALK_XFAIL, **COLLISION_XFAIL}))
def test_walk_is_free_of_self_collision(cache: dict[str, Any], name: str) -> None:
    out = _walk(cache, name)
    assert out.collisions.free, f"colliding pairs {out.collisions.pairs}"


@pytest.mark.parametrize("name", NAMES)
def test_walk_feet_exact_in_contact_and_swinging_soles_above_the_ground(cache: dict[str, Any], name: str) -> None:
    from passo.walking.timeline import LEFT, RIGHT
    from passo.walking.whole_body import SWING_TILT_MAX

    out = _walk(cache, name)
    robot, plan, q = _robot(cache, name), out.plan, out.body.q
    data = robot.new_data()
    tol = out.params.swing_tolerance
    for side, bit in (("left", LEFT), ("right", RIGHT)):
        leg = robot.humanoid.legs[side]
        fid = robot.frame_id(leg.foot_frame)
        contact = (plan.support & bit).astype(bool)
        for i in range(0, len(q), 3):  # independent: pinocchio's FK of the whole robot
            pin.framesForwardKinematics(robot.model, data, q[i])
            T = data.oMf[fid] * leg.T_foot_sole
            x, y, z, yaw = plan.feet[side][i]
            planned_sole = pin.SE3(pin.rpy.rpyToMatrix(0.0, 0.0, yaw), np.array([x, y, z]))
            d = np.linalg.norm(data.oMf[fid].translation - (planned_sole * leg.T_foot_sole.inverse()).translation)
            corners_z = T.translation[2] + np.asarray(leg.sole) @ T.rotation[2, :2]
            if contact[i]:
                assert d < 1e-3, f"{side} sole {d * 1e3:.2f} mm off its planned pose at t={plan.time[i]:.3f} s"
                R = pin.rpy.rpyToMatrix(0.0, 0.0, yaw)
                assert np.linalg.norm(pin.log3(R.T @ T.rotation)) < 1e-3
            else:
                assert d <= tol + 1e-6, f"swinging {side} foot {d * 1e3:.1f} mm off its path"
                assert corners_z.min() > -1e-3, f"swinging {side} sole dips below the floor at t={plan.time[i]:.3f} s"
                tilt = float(np.linalg.norm(pin.log3(pin.rpy.rpyToMatrix(0.0, 0.0, yaw).T @ T.rotation)))
                assert tilt <= SWING_TILT_MAX + 1e-6, f"swinging {side} sole tilted {tilt:.3f} rad"


SIM_STAND = ("talos", "romeo", "icub", "g1", "alexander", "human")  # life-size (scaled gains); xacro in the temp
# folder; y-up COLLADA + zero inertias; hip offsets; no collision geometry at all (visuals collide); massless
# links between joints (bound_chain_links)


@pytest.mark.parametrize("name", SIM_STAND)
def test_stands_in_mujoco(cache: dict[str, Any], name: str) -> None:
    """In MuJoCo the robot holds its standing pose: it does not fall or tilt, its feet stay put and
    the feet carry its weight. Before the default servo gains were scaled with the robot's weight
    torque, Talos fell standing still; before zero-inertia links got a bound and passo's turn of
    y-up COLLADA meshes was applied to MuJoCo's copy, iCub could not be simulated; before MuJoCo
    searched the package folders passo's loader used, Romeo (an expanded xacro) could not; before
    massless links between two joints got a tiny mass, MuJoCo refused the human model."""
    from passo.simulation import SimulationParams, simulate_trajectory
    from passo.simulation.scenarios import standing

    robot = _robot(cache, name)
    params = SimulationParams(keyframes=0, hold_time=0.0, settle_time=0.0)
    res, sim = simulate_trajectory(robot, standing(robot, 2.0), params, package_paths=(str(ROBOTS),))
    assert not res.fell
    assert res.max_tilt_rad < 0.02
    assert max(res.foot_slip_m.values()) < 0.005
    fz = res.samples["foot_fz"][-1].sum()
    assert fz == pytest.approx(sim.mass * 9.81, rel=0.05)
    lowest = res.samples["sole"][-1, :, 2]
    assert np.all(np.abs(lowest) < 0.01), f"soles at z = {lowest} m, not on the floor"
