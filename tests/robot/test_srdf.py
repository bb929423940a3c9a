"""Planning groups and SRDF write/read."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from passo.errors import FileMissing, FrameNotFound, URDFError
from passo.robot import Robot
from passo.robot.srdf import (
    PlanningDescription,
    PlanningGroup,
    VirtualJoint,
    chain_joints,
    planning_description,
    planning_groups,
    read_srdf,
    write_srdf,
)


def test_groups_of_a_humanoid(mini: Robot) -> None:
    g = planning_groups(mini)
    assert list(g) == ["left_leg", "right_leg", "left_arm", "right_arm", "head", "whole_body"]
    assert g["left_leg"].joints == mini.humanoid.legs["left"].joints
    assert g["left_arm"].joints == mini.humanoid.arms["left"]
    assert g["head"].joints == mini.humanoid.head
    assert g["whole_body"].joints == tuple(mini.joint_names)
    assert g["whole_body"].chain is None


def test_chain_errors(mini: Robot) -> None:
    with pytest.raises(URDFError, match="not above"):
        chain_joints(mini, "l_foot", "base_link")
    with pytest.raises(FrameNotFound, match="nope"):
        chain_joints(mini, "nope", "l_foot")


def test_srdf_round_trip(robovie: Robot, tmp_path: Path) -> None:
    pd = planning_description(robovie, samples=400, rng=np.random.default_rng(2))
    out = tmp_path / "robovie.srdf"
    write_srdf(out, pd)
    text = out.read_text()
    assert '<virtual_joint name="virtual_joint" type="floating" parent_frame="world" child_link="base_link"' in text
    assert 'reason="Adjacent"' in text and 'reason="Never"' in text
    assert '<chain base_link="base_link" tip_link="l_foot"' in text
    back = read_srdf(out, robovie)
    assert back.robot_name == pd.robot_name
    assert back.groups == pd.groups
    assert back.group_states == pd.group_states
    assert back.virtual_joint == pd.virtual_joint
    assert back.matrix.disabled == pd.matrix.disabled
    assert back.matrix.links == pd.matrix.links
    assert back.matrix.samples == 400
    assert back.matrix.enabled_pairs() == pd.matrix.enabled_pairs()
    # written again, identical
    write_srdf(tmp_path / "again.srdf", back)
    assert (tmp_path / "again.srdf").read_text() == text


def test_read_bad_srdf(robovie: Robot, tmp_path: Path) -> None:
    with pytest.raises(FileMissing):
        read_srdf(tmp_path / "none.srdf")
    (tmp_path / "a.srdf").write_text("<robot name='x'><group name='g'>")
    with pytest.raises(URDFError, match="not well-formed"):
        read_srdf(tmp_path / "a.srdf")
    (tmp_path / "b.srdf").write_text("<robot name='x'><disable_collisions link1='a'/></robot>")
    with pytest.raises(URDFError, match="link2"):
        read_srdf(tmp_path / "b.srdf")
    (tmp_path / "c.srdf").write_text("<robot name='x'><group name='g'><joint name='elbow'/></group></robot>")
    with pytest.raises(FrameNotFound, match="elbow"):
        read_srdf(tmp_path / "c.srdf", robovie)


_names = st.text(alphabet="abcdefghij_", min_size=1, max_size=6)


@settings(max_examples=30, deadline=None)
@given(st.dictionaries(st.tuples(_names, _names).filter(lambda p: p[0] != p[1]),
                       st.sampled_from(["Adjacent", "Default", "Always", "Never", "User"]), max_size=25),
       st.integers(0, 100_000))
def test_any_matrix_survives_write_and_read(tmp_path_factory: pytest.TempPathFactory,
                                            pairs: dict[tuple[str, str], str], samples: int) -> None:
    from passo.robot.self_collision import SelfCollisionMatrix, pair

    disabled = {pair(a, b): r for (a, b), r in pairs.items()}
    links = tuple(sorted({lk for p in disabled for lk in p}))
    pd = PlanningDescription("toy", {"g": PlanningGroup("g", ("j1", "j2"))}, {}, VirtualJoint(child_link="base"),
                             SelfCollisionMatrix(links, disabled, samples))
    out = tmp_path_factory.mktemp("srdf") / "toy.srdf"
    write_srdf(out, pd)
    back = read_srdf(out)
    assert back.matrix.disabled == disabled and back.matrix.links == links and back.matrix.samples == samples
    assert back.groups == pd.groups and back.virtual_joint == pd.virtual_joint
