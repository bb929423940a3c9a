"""Path simplification and time parameterization."""

from __future__ import annotations

import numpy as np
import planning_problems as problems
import pytest

from passo.errors import InvalidArgument
from passo.planning import (
    MotionValidator,
    make_planner,
    reduce_vertices,
    shortcut,
    simplify,
    smooth_bspline,
    time_parameterize,
    to_joint_trajectory,
)


@pytest.fixture(scope="module")
def raw(arm: problems.Case) -> np.ndarray:
    r = make_planner("KPIECE1", rng=1).solve(arm.problem, 5.0)
    assert r.path is not None
    return r.path


@pytest.mark.parametrize("fn", ["reduce", "shortcut", "simplify", "smooth"])
def test_simplified_paths_stay_valid_and_no_longer(fn: str, arm: problems.Case, raw: np.ndarray) -> None:
    p = arm.problem
    v = MotionValidator(p.space, p.is_valid)
    rng = np.random.default_rng(0)
    out = {
        "reduce": lambda: reduce_vertices(raw, v),
        "shortcut": lambda: shortcut(raw, v, rng),
        "simplify": lambda: simplify(raw, v, rng),
        "smooth": lambda: smooth_bspline(simplify(raw, v, rng), v),
    }[fn]()
    assert p.space.distance(out[0], raw[0]) < 1e-12 and p.space.distance(out[-1], raw[-1]) < 1e-12
    assert problems.exactly_valid(arm, out)
    if fn != "smooth":
        assert p.space.path_length(out) <= p.space.path_length(raw) + 1e-9
    if fn == "simplify":
        assert p.space.path_length(out) < 0.9 * p.space.path_length(raw)
        assert len(out) < len(raw)


def test_time_parameterization_respects_limits() -> None:
    path = np.array([[0.0, 0.0], [1.0, 0.2], [1.0, 1.5], [0.2, 1.5]])
    vmax, amax = np.array([0.5, 1.0]), np.array([2.0, 0.7])
    dt = 0.002
    t, q = time_parameterize(path, vmax, amax, dt=dt)
    assert np.allclose(q[0], path[0]) and np.allclose(q[-1], path[-1])
    v = np.diff(q, axis=0) / np.diff(t)[:, None]
    assert np.all(np.abs(v) <= vmax * 1.001 + 1e-9)
    a = np.diff(v, axis=0) / dt
    inner = np.abs(a[1:-1])
    assert np.all(inner <= amax * 1.05 + 1e-6)
    # the path's vertices are passed through
    for w in path:
        assert np.min(np.linalg.norm(q - w, axis=1)) < 1e-6 + dt * vmax.max()
    traj = to_joint_trajectory(t, q, ["a", "b"], fixed={"c": 0.3, "a": 9.0})
    assert traj.joint_names == ["a", "b", "c"]
    assert np.allclose(traj.column("c"), 0.3) and np.allclose(traj.column("a"), q[:, 0])


def test_time_parameterization_rejects_bad_limits() -> None:
    with pytest.raises(InvalidArgument):
        time_parameterize(np.zeros((2, 2)), [0.0, 1.0], [1.0, 1.0])


def test_joint_limits_yaml(tmp_path) -> None:
    from passo.errors import InputError
    from passo.planning.path.joint_limits import load_joint_limits

    f = tmp_path / "joint_limits.yaml"
    f.write_text("joint_limits:\n  a:\n    has_velocity_limits: true\n    max_velocity: 0.5\n"
                 "    has_acceleration_limits: true\n    max_acceleration: 2.0\n"
                 "  b:\n    has_velocity_limits: false\n    max_velocity: 9.0\n")
    lim = load_joint_limits(f)
    v, a = lim.arrays(["a", "b"], np.array([1.0, 1.0]), 3.0)
    assert v.tolist() == [0.5, 1.0] and a.tolist() == [2.0, 3.0]
    t, q = time_parameterize(np.array([[0.0, 0.0], [1.0, 1.0]]), v, a, dt=0.001)
    assert np.max(np.abs(np.diff(q[:, 0]) / np.diff(t))) <= 0.5 * 1.001
    f.write_text("joint_limits:\n  a:\n    max_velocity: -1\n")
    with pytest.raises(InputError, match="positive"):
        load_joint_limits(f)
    f.write_text("limits: 3\n")
    with pytest.raises(InputError, match="joint_limits"):
        load_joint_limits(f)
