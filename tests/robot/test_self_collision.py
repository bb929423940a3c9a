"""The self-collision matrix against hand answers, and its determinism."""

from __future__ import annotations

import math
from pathlib import Path

import coal
import numpy as np
import pinocchio as pin
import pytest
from tests.robot.urdf_snippets import joint, link, robot, write

from passo.robot import Robot, load_robot
from passo.robot.self_collision import compute_self_collision_matrix, random_configurations


def _load(tmp_path: Path, text: str) -> Robot:
    return load_robot(write(tmp_path, text), humanoid=False)


def test_two_link_robot_is_adjacent_only(tmp_path: Path) -> None:
    r = _load(tmp_path, robot("two", link("base"), link("stick", (0.02, 0.02, 0.3), (0, 0, 0.15)),
                              joint("j", "base", "stick", xyz=(0, 0, 0.05))))
    m = compute_self_collision_matrix(r, samples=500)
    assert m.disabled == {("base", "stick"): "Adjacent"}
    assert m.enabled_pairs() == []


def toy_five() -> str:
    """Each reason once or more, worked out by hand (see test below)."""
    return robot(
        "toy5",
        link("base"),  # cube 0.1 at the origin
        # mid: cube 0.05 at z = 0.2, turning about z (x, y extent ≤ 0.0354)
        link("mid", (0.05, 0.05, 0.05)),
        joint("j_mid", "base", "mid", xyz=(0, 0, 0.2), axis="0 0 1", lower=-math.pi, upper=math.pi),
        # pusher: x in [s - 1, s - 0.04], y in [-0.07, -0.01], z 0.15..0.25, s in [0, 1]
        link("pusher", (0.96, 0.06, 0.1), (-0.52, -0.04, 0.0)),
        joint("j_push", "base", "pusher", "prismatic", xyz=(0, 0, 0.2), axis="1 0 0", lower=0.0, upper=1.0),
        # stuck: cube 0.04 at (0, 0.04, 0.2), barely moving: overlaps mid at every angle
        link("stuck", (0.04, 0.04, 0.04), (0.0, 0.04, 0.2)),
        joint("j_stuck", "base", "stuck", axis="0 0 1", lower=-0.01, upper=0.01),
        # far: 1 m below, behind a link without geometry (still adjacent to base)
        link("ghost", None),
        joint("j_ghost", "base", "ghost", axis="0 0 1"),
        link("far", (0.1, 0.1, 0.1), (0, 0, -1.0)),
        joint("j_far", "ghost", "far", axis="1 0 0"),
    )


def test_toy_matrix_equals_hand_answer(tmp_path: Path) -> None:
    r = _load(tmp_path, toy_five())
    m = compute_self_collision_matrix(r, samples=2000, rng=np.random.default_rng(3))
    assert m.links == ("base", "far", "mid", "pusher", "stuck")
    expected = {
        ("base", "mid"): "Adjacent", ("base", "pusher"): "Adjacent", ("base", "stuck"): "Adjacent",
        ("base", "far"): "Adjacent",  # through the geometry-less 'ghost'
        ("mid", "stuck"): "Default",  # overlapping at q = 0 (and always)
        ("mid", "pusher"): "Always",  # in collision whenever s > 0.015: 98.5 % of samples
        ("far", "mid"): "Never", ("far", "pusher"): "Never", ("far", "stuck"): "Never",
        ("pusher", "stuck"): "Never",  # y ranges [-0.07, -0.01] and [0.02, 0.06] never meet
    }
    assert m.disabled == expected
    assert m.counts()["Enabled"] == 0


def _brute_force_seen(r: Robot, Q: np.ndarray) -> set[tuple[str, str]]:
    """Every link pair in collision in some configuration of ``Q``: plain coal, all pairs."""
    gl = r.geometry_link()
    gm = r.collision_model
    data, gd = r.new_data(), pin.GeometryData(gm)
    seen: set[tuple[str, str]] = set()
    for q in Q:
        pin.updateGeometryPlacements(r.model, data, gm, gd, q)
        for i in range(len(gl)):
            for j in range(i + 1, len(gl)):
                p = (min(gl[i], gl[j]), max(gl[i], gl[j]))
                if gl[i] == gl[j] or p in seen:
                    continue
                res = coal.CollisionResult()
                if coal.collide(gm.geometryObjects[i].geometry, gd.oMg[i], gm.geometryObjects[j].geometry,
                                gd.oMg[j], coal.CollisionRequest(), res):
                    seen.add(p)
    return seen


def test_never_and_enabled_match_a_brute_force_check(robovie: Robot) -> None:
    m = compute_self_collision_matrix(robovie, samples=300, rng=np.random.default_rng(0))
    assert "Always" not in m.disabled.values()  # so the samples were one round of 200, then 300
    rng = np.random.default_rng(0)
    Q = np.vstack([random_configurations(robovie, 200, rng), random_configurations(robovie, 300, rng)])
    seen = _brute_force_seen(robovie, Q)
    never = {p for p, reason in m.disabled.items() if reason == "Never"}
    assert never and not never & seen
    assert set(m.enabled_pairs()) <= seen
    assert set(m.enabled_pairs()) | never == {p for p in seen | never if m.reason(*p) in (None, "Never")}


def test_same_seed_same_matrix(mini: Robot) -> None:
    a = compute_self_collision_matrix(mini, samples=800, rng=np.random.default_rng(7))
    b = compute_self_collision_matrix(mini, samples=800, rng=np.random.default_rng(7))
    assert a.disabled == b.disabled


def test_standing_pose_has_no_enabled_collision(builtin_robot: Robot) -> None:
    from passo.robot.self_collision import _PairChecker

    m = builtin_robot.self_collision_matrix()  # the default one, as passo.collision uses it
    checker = _PairChecker(builtin_robot)
    checker.set_pairs(m.enabled_pairs())
    assert checker.colliding(builtin_robot.q_standing) == set()


def test_bad_options(robovie: Robot) -> None:
    from passo.errors import InvalidArgument

    with pytest.raises(InvalidArgument, match="samples"):
        compute_self_collision_matrix(robovie, samples=-1)
