"""The batched sphere check never calls a colliding configuration free (exact check as judge)."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest
from tests.collision.worlds import BoxWorld, box, random_joint_configs

from passo.collision import RobotCollisionChecker, SphereCollisionChecker
from passo.errors import InvalidArgument


def clutter(robot) -> BoxWorld:
    """A floor and blocks placed where the robot's limbs reach (sized by its height)."""
    h = robot.humanoid.height if getattr(robot, "humanoid", None) else 0.5
    return BoxWorld(np.array([
        box([-0.8 * h, -0.8 * h, -0.04], [0.8 * h, 0.8 * h, 0]),
        box([0.22 * h, -0.8 * h, 0], [0.5 * h, 0.8 * h, 0.35 * h]),  # knee-high block in front
        box([-0.3 * h, 0.36 * h, 0.45 * h], [0.2 * h, 0.6 * h, 0.65 * h]),  # shelf at the left arm
        box([-0.5 * h, -0.8 * h, 0.0], [-0.3 * h, 0.8 * h, 1.2 * h]),  # wall behind
    ]), resolution=0.01 if h < 0.6 else 0.02)


_CHECKERS: dict = {}


def _checkers(robot, refine_boxes):
    """The exact and the sphere checker of a robot in its clutter, built once per module."""
    key = (robot.name, refine_boxes)
    if key not in _CHECKERS:
        world = clutter(robot)
        exact = RobotCollisionChecker(robot, world, floor_z=0.0)
        assert exact.is_free(robot.q_standing), exact.check(robot.q_standing)
        _CHECKERS[key] = exact, SphereCollisionChecker(robot, world, floor_z=0.0,
                                                       refine_boxes=refine_boxes)
    return _CHECKERS[key]


def _no_misses(robot, joints, n, seed, refine_boxes=True, spread=None, move_base=True):
    exact, fast = _checkers(robot, refine_boxes)
    rng = np.random.default_rng(seed)
    Q = random_joint_configs(robot, n, rng, joints, spread)
    if move_base:
        Q[:, 0] += rng.uniform(-0.05, 0.05, n)
        Q[:, 2] += rng.uniform(-0.01, 0.03, n)
    maybe = fast.check_batch(Q)
    truth = np.array([not exact.is_free(q) for q in Q])
    misses = np.flatnonzero(truth & ~maybe)
    assert len(misses) == 0, f"sphere check called {len(misses)} colliding configurations free"
    return maybe, truth


@pytest.mark.parametrize("name", ["robovie", "mini"])
def test_no_misses_whole_body(name, request):
    robot = request.getfixturevalue(name)
    _no_misses(robot, None, 500, 3)  # uniform in the limits: nearly all collide
    maybe, truth = _no_misses(robot, None, 1000, 7, spread=0.5)
    assert 0.05 < (~truth).mean()  # some configurations are free: the test sees both kinds
    assert (~maybe).sum() > 0.25 * (~truth).sum()  # and the spheres find a fair part of them


@pytest.mark.parametrize("name", ["robovie", "mini"])
def test_no_misses_arms(name, request):
    robot = request.getfixturevalue(name)
    arms = [j for side in robot.humanoid.arms.values() for j in side]
    _no_misses(robot, arms, 500, 11)
    # only the arms move: the checker tests the still links and pairs once for the batch
    _, truth = _no_misses(robot, arms, 600, 12, move_base=False)
    assert truth.any() and (~truth).any()
    legs = [j for leg in robot.humanoid.legs.values() for j in leg.joints]
    _no_misses(robot, legs, 500, 13, move_base=False)


def _toy_case(toy_robot, n: int, seed: int):
    """The mesh robot's exact and sphere checkers in a small world, and ``n`` random
    configurations (the continuous neck as cos/sin)."""
    world = BoxWorld(np.array([box([-1, -1, -0.04], [1, 1, 0]), box([0.1, -1, 0], [0.3, 1, 0.3]),
                               box([-0.2, 0.15, 0.3], [0.2, 0.4, 0.5])]), resolution=0.02)
    exact = RobotCollisionChecker(toy_robot, world, floor_z=0.0)
    fast = SphereCollisionChecker(toy_robot, world, floor_z=0.0)
    rng = np.random.default_rng(seed)
    model = toy_robot.model
    Q = np.tile(toy_robot.q_standing, (n, 1))
    lo, hi = model.lowerPositionLimit[7:], model.upperPositionLimit[7:]
    fin = np.isfinite(lo) & np.isfinite(hi)
    Q[:, 7:][:, fin] = rng.uniform(lo[fin], hi[fin], (n, fin.sum()))
    neck = model.joints[model.getJointId("neck")].idx_q
    a = rng.uniform(-np.pi, np.pi, n)
    Q[:, neck], Q[:, neck + 1] = np.cos(a), np.sin(a)
    return exact, fast, Q, rng


def test_no_misses_spheres_only_and_mesh_robot(toy_robot, robovie):
    _no_misses(robovie, None, 400, 5, refine_boxes=False)
    exact, fast, Q, _ = _toy_case(toy_robot, 1000, 2)
    maybe = fast.check_batch(Q)
    truth = np.array([not exact.is_free(q) for q in Q])
    assert not np.any(truth & ~maybe)


def test_standing_is_free_and_batch_shapes(robovie, mini, room_world):
    for robot in (robovie, mini):
        q = robot.q_from((0.6, 0.7, 0.0))
        fast = SphereCollisionChecker(robot, room_world, floor_z=0.0,
                                      region=(np.array([0.2, 0.3, -0.1]), np.array([1.0, 1.1, 0.6])))
        out = fast.check_batch(np.stack([q, q]))
        assert out.shape == (2,) and not out.any()
        assert fast.free_batch(q).tolist() == [True]
        far = robot.q_from((3.0, 0.7, 0.0))  # outside the cropped region: unknown, so colliding
        assert fast.check_batch(far).tolist() == [True]


def test_bad_inputs(robovie):
    fast = SphereCollisionChecker(robovie)
    with pytest.raises(InvalidArgument, match="nq"):
        fast.check_batch(np.zeros((3, 5)))
    Q = np.tile(robovie.q_standing, (2, 1))
    Q[1, 9] = np.inf
    with pytest.raises(InvalidArgument, match="NaN or infinite"):
        fast.check_batch(Q)


@pytest.mark.parametrize("name", ["robovie", "mini"])
def test_no_misses_group_mode(name, request):
    """The robot reduced to one arm (the rest locked at its stance), the world tested for the
    arm's links only, pairs settled by coal where their spheres overlap: every configuration
    it calls free is free under the exact check, on thousands of random arm configurations."""
    import pinocchio as pin

    robot = request.getfixturevalue(name)
    arm = list(next(iter(robot.humanoid.arms.values())))
    m = robot.model
    keep = {m.getJointId(j) for j in arm}
    lock = [j for j in range(1, m.njoints) if j not in keep]
    q0 = robot.q_standing
    rm, rg = pin.buildReducedModel(m, robot.collision_model, lock, q0)
    reduced = SimpleNamespace(model=rm, collision_model=rg, self_collision_matrix=None, name=name)
    moving = {f.name for f in m.frames if keep & set(m.supports[f.parentJoint])}
    world = clutter(robot)
    exact = RobotCollisionChecker(robot, world, floor_z=0.0)
    assert exact.is_free(q0)
    acm = robot.self_collision_matrix()
    for refine in (True, False):
        fast = SphereCollisionChecker(reduced, world, acm, floor_z=0.0, world_links=moving,
                                      refine_exact=refine)
        assert not fast._const_hit  # the still part is free: calls test only the arm
        rng = np.random.default_rng(21)
        Q = random_joint_configs(robot, 3000, rng, arm)
        idx = [robot.joint_q_index(j) for j in arm]
        X = Q[:, idx]
        maybe = np.concatenate([fast.check_batch(X[:2000])] +
                               [fast.check_batch(X[i:i + 5]) for i in range(2000, 3000, 5)])
        truth = np.array([not exact.is_free(q) for q in Q])
        assert truth.any() and (~truth).any()
        misses = np.flatnonzero(truth & ~maybe)
        assert len(misses) == 0, f"group mode called {len(misses)} colliding configurations free"
        assert (~maybe).sum() > 0.5 * (~truth).sum()


@pytest.mark.parametrize("name", ["robovie", "mini"])
def test_compiled_equals_numpy_path(name, request):
    """The compiled kernel (float64, early exit, learnt order) answers as the numpy path
    (float32) on thousands of random configurations — whole body, arms only, near the
    standing pose — up to round-off at the EPS margin, and never calls free a configuration
    the exact check finds colliding; its touching rows fail a check with that clearance."""
    robot = request.getfixturevalue(name)
    exact, fast = _checkers(robot, True)
    assert fast.compiled is not None
    rng = np.random.default_rng(31)
    arms = [j for side in robot.humanoid.arms.values() for j in side]
    Q = np.concatenate([random_joint_configs(robot, 2000, rng), random_joint_configs(robot, 1500, rng, arms),
                        random_joint_configs(robot, 1500, rng, None, 0.4)])
    Q[:, 0] += rng.uniform(-0.05, 0.05, len(Q))
    maybe, touch = fast.check_batch_touching(Q)
    ref, _ = fast.check_batch_numpy(Q)
    assert np.all(maybe | ~touch)  # touching is a subset
    differ = np.flatnonzero(maybe != ref)
    assert len(differ) <= 0.001 * len(Q)
    assert not any(not exact.is_free(Q[i]) for i in differ if not maybe[i])
    margin = RobotCollisionChecker(robot, clutter(robot), floor_z=0.0,
                                   security_margin=fast.touch_distance)
    for i in np.flatnonzero(touch)[:200]:
        assert not margin.is_free(Q[i])
    # without a world: self-collision only, whole batches and one configuration at a time
    alone = SphereCollisionChecker(robot)
    got = alone.check_batch(Q[:1500])
    assert (~got).any() and np.mean(got != alone.check_batch_numpy(Q[:1500])[0]) <= 0.001
    assert [bool(alone.check_batch(q)[0]) for q in Q[:100]] == got[:100].tolist()
    # the answer does not depend on the order of the tests nor on the batch split
    fast.compiled._order = rng.permutation(fast.compiled._order)
    again = np.concatenate([fast.check_batch(Q[:3000])] + [fast.check_batch(Q[i:i + 7])
                                                            for i in range(3000, len(Q), 7)])
    assert np.array_equal(again, maybe)


def test_compiled_mesh_robot_equals_numpy(toy_robot):
    """A robot with a mesh link and a continuous joint: spheres against spheres and boxes."""
    exact, fast, Q, rng = _toy_case(toy_robot, 3000, 8)
    Q[:, :3] += rng.uniform(-0.05, 0.05, (3000, 3))  # the floating base moves too
    maybe = fast.check_batch(Q)
    ref, _ = fast.check_batch_numpy(Q)
    assert 0.05 < maybe.mean() < 0.999
    differ = np.flatnonzero(maybe != ref)
    assert len(differ) <= 0.001 * len(Q)
    truth = np.array([not exact.is_free(q) for q in Q[:1000]])
    assert not np.any(truth & ~maybe[:1000])


@pytest.mark.parametrize("name", ["robovie", "mini"])
def test_compiled_group_mode_equals_numpy(name, request):
    """Group mode with coal refinement (deferred items settled in Python), a tiny item buffer
    (the kernel stops and resumes), small and large batches: the same answer as the numpy
    path, touching included."""
    import pinocchio as pin

    robot = request.getfixturevalue(name)
    arm = list(next(iter(robot.humanoid.arms.values())))
    m = robot.model
    keep = {m.getJointId(j) for j in arm}
    lock = [j for j in range(1, m.njoints) if j not in keep]
    rm, rg = pin.buildReducedModel(m, robot.collision_model, lock, robot.q_standing)
    reduced = SimpleNamespace(model=rm, collision_model=rg, self_collision_matrix=None, name=name)
    moving = {f.name for f in m.frames if keep & set(m.supports[f.parentJoint])}
    fast = SphereCollisionChecker(reduced, clutter(robot), robot.self_collision_matrix(), floor_z=0.0,
                                  world_links=moving, refine_exact=True, refine_boxes=False)
    c = fast.compiled
    c._items_i, c._items_f = c._items_i[:c._row_items + 3], c._items_f[:c._row_items + 3]
    rng = np.random.default_rng(22)
    idx = [robot.joint_q_index(j) for j in arm]
    X = random_joint_configs(robot, 1500, rng, arm)[:, idx]
    maybe, touch = fast.check_batch_touching(X)
    ref, ref_touch = fast.check_batch_numpy(X)
    assert maybe.any() and (~maybe).any()
    assert np.array_equal(maybe, ref) and np.array_equal(touch, ref_touch)
    small = np.concatenate([fast.check_batch(X[i:i + 3]) for i in range(0, 300, 3)])
    assert np.array_equal(small, ref[:300])
