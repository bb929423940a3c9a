"""Footstep sets: the NAO set, sets from limits, files, bad sets."""

from __future__ import annotations

import json

import numpy as np
import pytest

from passo.errors import FileMissing, InvalidArgument, Unreachable, UnsupportedFormat
from passo.footsteps import FootSpec, FootstepSet, footstep_set_from_limits, load_footstep_set


def no_yaw_spec() -> FootSpec:
    return FootSpec(sole_length=0.12, sole_width=0.07, separation=0.09, max_forward=0.06,
                    max_backward=0.03, max_inward=0.08, max_outward=0.13, max_turn_in=0.0,
                    max_turn_out=0.0, has_yaw=False, name="robovie-like")


def test_nao_set_fits_nao(nao, nao_set):
    assert len(nao_set) == 12
    nao_set.validate(nao)
    assert nao_set.reach_polygon is not None


def test_mirror(nao_set):
    r = nao_set.mirrored("right")
    assert np.allclose(r[:, 0], nao_set.steps[:, 0])
    assert np.allclose(r[:, 1:], -nao_set.steps[:, 1:])


def test_set_from_limits_is_inside(nao):
    fs = footstep_set_from_limits(nao)
    assert len(fs) >= 8
    assert nao.within_limits(*fs.steps.T).all()
    assert (np.abs(fs.steps[:, 2]) > 0).any()


def test_no_yaw_robot_gets_no_rotation():
    fs = footstep_set_from_limits(no_yaw_spec())
    assert len(fs) >= 5
    assert np.all(fs.steps[:, 2] == 0.0)


def test_file_roundtrip_json_and_yaml(tmp_path, nao, nao_set):
    pj = tmp_path / "set.json"
    pj.write_text(json.dumps(nao_set.to_dict()))
    a = load_footstep_set(pj, nao)
    assert np.allclose(a.steps, nao_set.steps) and np.allclose(a.reach_polygon, nao_set.reach_polygon)
    yaml = pytest.importorskip("yaml")
    py = tmp_path / "set.yaml"
    py.write_text(yaml.safe_dump(nao_set.to_dict()))
    assert np.allclose(load_footstep_set(py, nao).steps, nao_set.steps)


def test_file_with_unreachable_step(tmp_path, nao):
    p = tmp_path / "bad.json"
    p.write_text(json.dumps({"footsteps": {"x": [0.04, 0.30], "y": [0.1, 0.1], "theta": [0.0, 0.0]}}))
    with pytest.raises(Unreachable, match=r"footstep 1 \(dx=0.3"):
        load_footstep_set(p, nao)


def test_rotation_for_a_robot_without_yaw(tmp_path):
    p = tmp_path / "turn.json"
    p.write_text(json.dumps({"footsteps": {"x": [0.0], "y": [0.1], "theta": [0.2]}}))
    with pytest.raises(Unreachable, match="no hip yaw"):
        load_footstep_set(p, no_yaw_spec())


def test_empty_set(tmp_path):
    with pytest.raises(InvalidArgument, match="at least one step"):
        FootstepSet(np.zeros((0, 3)))
    p = tmp_path / "empty.json"
    p.write_text(json.dumps({"footsteps": {"x": [], "y": [], "theta": []}}))
    with pytest.raises(InvalidArgument, match="at least one step"):
        load_footstep_set(p)


def test_bad_files(tmp_path):
    with pytest.raises(FileMissing):
        load_footstep_set(tmp_path / "nope.json")
    p = tmp_path / "x.txt"
    p.write_text("hello")
    with pytest.raises(UnsupportedFormat):
        load_footstep_set(p)
    p = tmp_path / "y.json"
    p.write_text(json.dumps({"footsteps": {"x": [0.0, 0.1], "y": [0.1], "theta": [0.0]}}))
    with pytest.raises(InvalidArgument, match="different lengths"):
        load_footstep_set(p)
    p.write_text("{not json")
    with pytest.raises(InvalidArgument, match="not valid JSON"):
        load_footstep_set(p)


def test_bad_spec():
    with pytest.raises(InvalidArgument, match="separation"):
        FootSpec(sole_length=0.1, sole_width=0.05, separation=0.3, max_forward=0.05,
                 max_backward=0.02, max_inward=0.08, max_outward=0.12)
    with pytest.raises(InvalidArgument, match="sole_length"):
        FootSpec(sole_length=float("nan"), sole_width=0.05, separation=0.1, max_forward=0.05,
                 max_backward=0.02, max_inward=0.08, max_outward=0.12)


def test_soles_overlap_matches_dense_sampling(nao):
    """The separating-axis test agrees with sampling the swing sole's area densely."""
    rng = np.random.default_rng(3)
    n = 400
    dx, dy = rng.uniform(-0.2, 0.2, n), rng.uniform(-0.15, 0.15, n)
    dt = rng.uniform(-np.pi, np.pi, n)
    overlap = nao.soles_overlap(dx, dy, dt)
    a, b = nao.sole_length / 2, nao.sole_width / 2
    u, v = np.meshgrid(np.linspace(-a, a, 61), np.linspace(-b, b, 61))
    seen_inside = 0
    for k in range(n):
        c, s = np.cos(dt[k]), np.sin(dt[k])
        x = dx[k] + c * u - s * v
        y = dy[k] + s * u + c * v
        inside = (np.abs(x) < a - 1e-6) & (np.abs(y) < b - 1e-6)
        if not overlap[k]:
            assert not inside.any(), (dx[k], dy[k], dt[k])
        else:
            seen_inside += bool(inside.any())
    assert 0.1 < overlap.mean() < 0.9
    assert seen_inside >= 0.95 * overlap.sum()  # overlaps the samples miss are slivers


def test_default_sets_never_land_on_the_stance_sole(nao):
    for spec in (nao, no_yaw_spec()):
        fs = footstep_set_from_limits(spec)
        assert not spec.soles_overlap(*fs.steps.T).any()
