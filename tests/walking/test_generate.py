"""Both pattern generators on footstep lists alone (no robot): balance, rest, consistency."""

from __future__ import annotations

import itertools
from types import SimpleNamespace

import numpy as np
import pytest

from passo.errors import InvalidArgument, UnknownName, WalkingError
from passo.walking import GENERATOR_NAMES, LEFT, RIGHT, WalkingParams, generate
from passo.walking.lip import G

Z_C = 0.22


@pytest.fixture(scope="module", params=[(g, p) for g in GENERATOR_NAMES for p in ("toy_plan", "toy_turn_plan")])
def plan(request: pytest.FixtureRequest):
    gen, fixture = request.param
    fs = request.getfixturevalue(fixture)
    return generate(fs, None, WalkingParams(generator=gen), com_height=Z_C)


def test_zmp_inside_the_support_polygon_with_margin_at_every_tick(plan) -> None:
    margins = plan.zmp_margins()
    assert margins.min() >= WalkingParams().zmp_margin - 1e-6


def test_zmp_is_the_lip_zmp_of_the_com(plan) -> None:
    expected = plan.com[:, :2] - plan.com_height / G * plan.com_acc[:, :2]
    assert np.abs(plan.zmp - expected).max() < 1e-9


def test_com_acceleration_is_the_derivative_of_its_velocity(plan) -> None:
    dt = plan.dt
    fd = np.gradient(plan.com_vel[:, :2], dt, axis=0)
    jumps = np.abs(fd - plan.com_acc[:, :2])[2:-2]
    # continuous except at the instants the ZMP jumps (support exchange): few ticks
    assert np.mean(jumps.max(axis=1) < 0.05) > 0.97
    assert np.abs(np.diff(plan.com[:, :2], axis=0)).max() < 2.0 * dt  # no jump in position (< 2 m/s)


def test_starts_and_ends_at_rest_between_the_feet(plan) -> None:
    f = plan.footsteps
    assert plan.com[0, :2] == pytest.approx(0.5 * (f[0, :2] + f[1, :2]), abs=1e-9)
    assert plan.com[-1, :2] == pytest.approx(0.5 * (f[-1, :2] + f[-2, :2]), abs=1e-3)
    assert np.linalg.norm(plan.com_vel[0, :2]) < 1e-9
    assert np.linalg.norm(plan.com_vel[-1, :2]) < 5e-3


def test_feet_follow_the_footsteps_and_support_is_consistent(plan) -> None:
    for ph in plan.phase_list:
        m = (plan.time >= ph.t0) & (plan.time < ph.t1)
        for side in ph.support:
            assert np.abs(plan.feet[side][m] - ph.poses[side]).max() < 1e-12  # a foot in contact does not move
        if ph.kind == "single":
            swing = plan.feet[ph.swing][m]
            assert swing[:, 2].max() > ph.poses[ph.swing][2] + 0.01  # the swing foot lifts
    assert plan.support[0] == LEFT | RIGHT and plan.support[-1] == LEFT | RIGHT
    # every footstep is reached: the last pose of each side is its last footstep
    for side in ("left", "right"):
        last = max(i for i, s in enumerate(plan.sides) if s == side)
        assert plan.feet[side][-1] == pytest.approx(plan.footsteps[last])


def test_phases_cover_the_time(plan) -> None:
    ph = plan.phases
    assert ph[0]["t0"] == 0.0 and ph[-1]["t1"] == pytest.approx(plan.time[-1], abs=plan.dt)
    assert all(a["t1"] == pytest.approx(b["t0"]) for a, b in itertools.pairwise(ph))


def test_lipm_without_double_support_is_the_thesis_walk(toy_plan) -> None:
    p = generate(toy_plan, None, WalkingParams(generator="lipm", double_support=0.0), com_height=Z_C)
    assert not any(ph.kind == "double" for ph in p.phase_list)
    assert p.zmp_margins().min() >= WalkingParams().zmp_margin - 1e-6


def test_bad_inputs(toy_plan) -> None:
    with pytest.raises(UnknownName, match="walking generator 'zmp'; known: lipm, preview"):
        WalkingParams(generator="zmp")
    with pytest.raises(InvalidArgument, match="double_support"):
        WalkingParams(generator="preview", double_support=0.0)
    with pytest.raises(InvalidArgument, match="single_support"):
        WalkingParams(single_support=-1.0)
    with pytest.raises(WalkingError, match="footstep 1 has side 'middle'"):
        generate([{"side": "left", "x": 0, "y": 0, "yaw": 0}, {"side": "middle", "x": 0, "y": 0, "yaw": 0}],
                 None, WalkingParams(), com_height=Z_C)
    with pytest.raises(WalkingError, match="start stance"):
        generate(SimpleNamespace(footsteps=toy_plan.footsteps[1::2], feet=toy_plan.feet), None,
                 WalkingParams(), com_height=Z_C)
    with pytest.raises(WalkingError, match="sole polygons"):
        generate(toy_plan.footsteps, None, WalkingParams(), com_height=Z_C)


def test_com_zmp_csv(tmp_path, toy_plan) -> None:
    p = generate(toy_plan, None, WalkingParams(), com_height=Z_C)
    p.to_csv(tmp_path / "com_zmp.csv")
    header = (tmp_path / "com_zmp.csv").read_text().splitlines()[0]
    assert header == "time,com_x,com_y,com_z,zmp_x,zmp_y"
    data = np.loadtxt(tmp_path / "com_zmp.csv", delimiter=",", skiprows=1)
    assert data.shape == (len(p), 6)
    assert data[:, 4:] == pytest.approx(p.zmp, abs=1e-8)
