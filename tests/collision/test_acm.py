"""Which link pairs the self-collision checks skip."""

from __future__ import annotations

import pytest

from passo.collision.acm import adjacent_link_pairs, disabled_link_pairs
from passo.errors import InvalidArgument


def test_adjacent_skips_links_without_geometry(toy_robot):
    adj = adjacent_link_pairs(toy_robot.model, toy_robot.collision_model)
    # l_hip has no geometry: pelvis and l_thigh are adjacent through it
    assert frozenset(("pelvis", "l_thigh")) in adj
    assert frozenset(("l_thigh", "l_shin")) in adj
    assert frozenset(("torso", "head")) in adj
    assert frozenset(("pelvis", "l_shin")) not in adj
    assert frozenset(("l_forearm", "torso")) not in adj
    assert len(adj) == 12  # 13 links with geometry in one tree


def test_matrix_forms(toy_robot, robovie):
    m, g = toy_robot.model, toy_robot.collision_model
    pairs = disabled_link_pairs([("pelvis", "head")], m, g)
    assert pairs == {frozenset(("pelvis", "head"))}
    acm = robovie.self_collision_matrix()
    got = disabled_link_pairs(acm, robovie.model, robovie.collision_model)
    assert got == {frozenset(p) for p in acm.disabled}


def test_unknown_link_is_an_error(toy_robot):
    with pytest.raises(InvalidArgument, match="nosuchlink"):
        disabled_link_pairs([("pelvis", "nosuchlink")], toy_robot.model, toy_robot.collision_model)
    with pytest.raises(InvalidArgument, match="self-collision matrix"):
        disabled_link_pairs(42, toy_robot.model, toy_robot.collision_model)
