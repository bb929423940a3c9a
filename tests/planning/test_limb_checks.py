"""passo's limb checks against the exact one: the group's sphere check misses no collision,
the fast re-check answers exactly what the exact check answers (boxes and meshes)."""

from __future__ import annotations

import numpy as np
import pytest

from passo.planning.benchmark.problems import arm_box, arm_box_mesh


@pytest.fixture(scope="module", params=["boxes", "meshes"])
def setup(request):
    bp = arm_box() if request.param == "boxes" else arm_box_mesh()
    return bp.problem.is_valid.__self__


def _states(setup, n: int, seed: int) -> np.ndarray:
    """Uniform group states and states near the start–goal line (close to the box)."""
    rng = np.random.default_rng(seed)
    sp = setup.space
    x = sp.sample_uniform(rng, n // 2)
    t = rng.random(n - n // 2)
    s, g = setup.problem(*_ends()).start, setup.problem(*_ends()).goal
    line = s + t[:, None] * (g - s) + rng.normal(0.0, 0.15, (len(t), sp.dim))
    return np.concatenate([x, sp.enforce_bounds(line)])


def _ends():
    from passo.planning.benchmark.problems import ARM_GOAL, ARM_START

    return ARM_START, ARM_GOAL


def test_group_spheres_miss_nothing_and_recheck_is_exact(setup) -> None:
    x = _states(setup, 2000, 3)
    truth = setup.valid_exact_no_margin(x)
    assert truth.any() and (~truth).any()
    # in one batch and in the small batches the planners make
    def check(y):
        return setup.check_batch_touching(y)[0]

    maybe = np.concatenate([check(x[:1000])] + [check(x[i:i + 4]) for i in range(1000, 2000, 4)])
    assert not np.any(~truth & ~maybe), "the sphere check called a colliding state free"
    assert (~maybe).sum() > 0.5 * truth.sum()  # and it does call most free states free
    assert np.array_equal(setup.valid_recheck(x), truth)
    # the planning check (spheres, exact with the margin on flagged states) never accepts a
    # state the exact check with the margin rejects
    maybe2, touching = setup.check_batch_touching(x)
    assert np.array_equal(maybe2, check(x)) and not np.any(touching & ~maybe2)
    # touching: within 0.1 mm, so the exact check with the 5 mm planning margin rejects it
    assert touching.any() and not np.any(touching & setup.valid_exact(x))
    plan = setup.valid_spheres(x)
    assert not np.any(plan & ~setup.valid_exact(x))


def test_still_pairs_and_rigid_pairs_are_left_out(setup) -> None:
    from passo.planning.limb_setup import moving_links

    moving = moving_links(setup.robot, setup.joint_names)
    model = setup.robot.model
    ids = {model.getJointId(j) for j in setup.joint_names}
    movers = {f.name: frozenset(ids & set(model.supports[f.parentJoint])) for f in model.frames}
    for a, b in setup.exact.self_pairs:  # every pair tested while planning can change
        assert movers[a] != movers[b]
        assert a in moving or b in moving


def test_group_by_joint_names(setup) -> None:
    from passo.errors import UnknownName
    from passo.planning.limb_setup import group_joints

    robot = setup.robot
    joints = group_joints(robot, setup.group)
    assert group_joints(robot, ",".join(joints[:2])) == joints[:2]
    assert group_joints(robot, f"{setup.group}+{joints[0]}") == joints
    with pytest.raises(UnknownName, match="group"):
        group_joints(robot, "no_such_joint_or_group")


def test_recheck_reuses_only_exactly_free_states_and_still_catches_collisions(setup) -> None:
    from passo.planning.limb import LimbOptions, exact_recheck, plan_limb_motion

    start, goal = _ends()
    plan = plan_limb_motion(setup, start, goal, LimbOptions(planner="RRTConnect", simplify=False),
                            rng=3)
    assert plan.exact_valid and plan.path is not None
    known = np.array([np.frombuffer(b) for b in setup.known_free])
    assert len(known) and setup.valid_exact(known).all()  # free with the margin, exactly
    res = setup.problem(start, goal).resolution
    assert exact_recheck(setup, plan.path, res)
    # the straight line runs through the box: the re-check finds it, memo or not
    line = np.array([start, goal], dtype=float)
    x = setup.space.interpolate(line[0], line[1], np.linspace(0, 1, 200))
    assert not setup.valid_exact_no_margin(x).all()
    assert not exact_recheck(setup, line, res)
