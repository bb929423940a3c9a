"""The tabulated link pairs' certificates answer exactly what coal answers with the margin."""

from __future__ import annotations

import coal
import numpy as np
import pytest

from passo.planning.benchmark.problems import arm_box_mesh
from passo.planning.pair_grid import PairDistanceGrid


@pytest.fixture(scope="module")
def setup():
    return arm_box_mesh().problem.is_valid.__self__


def _coal_near(grid: PairDistanceGrid, pairs, X: np.ndarray, margin: float) -> np.ndarray:
    """Independent: pinocchio's FK and coal on every geometry pair of ``pairs``."""
    import pinocchio as pin

    model, gm = grid.model, grid.geom_model
    data, gdata = model.createData(), pin.GeometryData(gm)
    req = coal.CollisionRequest()
    req.security_margin = margin
    link = [model.frames[g.parentFrame].name for g in gm.geometryObjects]
    out = np.zeros(len(X), dtype=bool)
    for n, q in enumerate(X):
        pin.updateGeometryPlacements(model, data, gm, gdata, q)
        for i, gi in enumerate(gm.geometryObjects):
            for j, gj in enumerate(gm.geometryObjects):
                if (link[i], link[j]) not in pairs:
                    continue
                res = coal.CollisionResult()
                Ti = coal.Transform3s(gdata.oMg[i].rotation, gdata.oMg[i].translation)
                Tj = coal.Transform3s(gdata.oMg[j].rotation, gdata.oMg[j].translation)
                out[n] |= coal.collide(gi.geometry, Ti, gj.geometry, Tj, req, res) > 0
    return out


def test_certificates_are_coal_with_the_margin(setup) -> None:
    r = setup.reduced
    names = list(setup.spheres.spheres.link_names)
    off = {frozenset(p) for p in setup.plan_acm}
    pairs = [(a, b) for i, a in enumerate(names) for b in names[i + 1:]
             if frozenset((a, b)) not in off]
    # a large margin and a coarse grid, so that pairs come near, certificates fail and coal
    # is asked at the states themselves
    margin = 0.03
    grid = PairDistanceGrid(r.model, r.collision_model, setup.spheres.spheres, pairs,
                            margin=margin, slack=0.01, max_points=400, max_joints=3)
    assert grid.pairs and all(len(set(p)) == 2 for p in grid.pairs)
    rng = np.random.default_rng(5)
    X = setup.space.sample_uniform(rng, 300)
    near = grid.check(X)
    truth = _coal_near(grid, set(grid.pairs) | {(b, a) for a, b in grid.pairs}, X, margin)
    assert truth.any() and (~truth).any()
    assert np.array_equal(near, truth)
    assert grid.coal_calls < len(X) * len(grid.pairs)  # the certificates settled some


def test_proven_pairs_never_come_near(setup) -> None:
    grid = setup.pair_grid
    names = list(setup.spheres.spheres.link_names)
    proven = {(names[a], names[b]) for a, b in grid.proven_free}
    if not proven:
        pytest.skip("no pair proven free on this robot")
    X = setup.space.sample_uniform(np.random.default_rng(6), 200)
    assert not _coal_near(grid, proven | {(b, a) for a, b in proven}, X, setup.margin).any()


def test_certificates_saved_and_loaded(setup, tmp_path) -> None:
    """Tables saved under the model's hash load back identical and answer as coal does; a
    different margin is another key (tabulated afresh)."""
    r = setup.reduced
    names = list(setup.spheres.spheres.link_names)
    off = {frozenset(p) for p in setup.plan_acm}
    pairs = [(a, b) for i, a in enumerate(names) for b in names[i + 1:]
             if frozenset((a, b)) not in off]
    kw = {"margin": 0.03, "slack": 0.01, "max_points": 400, "max_joints": 3}
    first = PairDistanceGrid(r.model, r.collision_model, setup.spheres.spheres, pairs,
                             cache_dir=tmp_path, **kw)
    second = PairDistanceGrid(r.model, r.collision_model, setup.spheres.spheres, pairs,
                              cache_dir=tmp_path, **kw)
    assert not first.from_cache and second.from_cache and second.build_coal_calls == 0
    assert second.pairs == first.pairs
    assert np.array_equal(second._D, first._D) and np.array_equal(second._iq, first._iq)
    X = setup.space.sample_uniform(np.random.default_rng(7), 200)
    truth = _coal_near(first, set(first.pairs) | {(b, a) for a, b in first.pairs}, X, 0.03)
    assert np.array_equal(second.check(X), truth)
    other = PairDistanceGrid(r.model, r.collision_model, setup.spheres.spheres, pairs,
                             cache_dir=tmp_path, **{**kw, "margin": 0.02})
    assert not other.from_cache and len(list(tmp_path.glob("pair_grid_*.npz"))) == 2


def test_unwritable_cache_is_skipped(setup, tmp_path) -> None:
    """A cache directory that cannot be made (here: a file is in the way) costs the save, not
    the set-up: the certificates are tabulated and answer as before."""
    r = setup.reduced
    names = list(setup.spheres.spheres.link_names)
    off = {frozenset(p) for p in setup.plan_acm}
    pairs = [(a, b) for i, a in enumerate(names) for b in names[i + 1:] if frozenset((a, b)) not in off]
    blocker = tmp_path / "not_a_dir"
    blocker.write_text("x")
    grid = PairDistanceGrid(r.model, r.collision_model, setup.spheres.spheres, pairs, margin=0.03,
                            slack=0.01, max_points=400, max_joints=3, cache_dir=blocker)
    assert not grid.from_cache and blocker.read_text() == "x"


def test_default_cache_dir(monkeypatch, tmp_path) -> None:
    from passo.planning.limb_setup import default_cache_dir

    monkeypatch.setenv("PASSO_CACHE_DIR", str(tmp_path / "c"))
    assert default_cache_dir() == str(tmp_path / "c")
    monkeypatch.setenv("PASSO_CACHE_DIR", "")
    assert default_cache_dir() is None  # empty: no cache
    monkeypatch.delenv("PASSO_CACHE_DIR")
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "xdg"))
    assert default_cache_dir() == str(tmp_path / "xdg" / "passo")
    monkeypatch.delenv("XDG_CACHE_HOME")
    monkeypatch.setenv("HOME", str(tmp_path / "home"))
    assert default_cache_dir() == str(tmp_path / "home" / ".cache" / "passo")
