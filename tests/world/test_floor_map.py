"""FloorMap: coordinates, the distance field against brute force, lookups, files, bad input."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from passo.errors import FileMissing, InvalidArgument, WorldError
from passo.world.floor_map import FREE, OCCUPIED, UNKNOWN, FloorMap


def _brute_distance(blocked: np.ndarray, r: float) -> np.ndarray:
    iy, ix = np.nonzero(blocked)
    yy, xx = np.mgrid[0 : blocked.shape[0], 0 : blocked.shape[1]]
    d = np.hypot(yy[..., None] - iy, xx[..., None] - ix).min(axis=-1)
    return d * r


@settings(max_examples=40, deadline=None)
@given(arrays(np.int8, st.tuples(st.integers(1, 14), st.integers(1, 14)), elements=st.sampled_from([-1, 0, 1])),
       st.sampled_from(["occupied", "free"]))
def test_distance_field_matches_brute_force(occ: np.ndarray, policy: str) -> None:
    fm = FloorMap.from_occupancy(occ, 0.05, unknown=policy)
    blocked = (occ == OCCUPIED) | ((occ == UNKNOWN) & (policy == "occupied"))
    if blocked.any():
        np.testing.assert_allclose(fm.distance, _brute_distance(blocked, 0.05), atol=1e-12)
        assert (fm.distance[blocked] == 0).all()
    else:
        assert np.isinf(fm.distance).all()


def test_coordinates_round_trip_and_indexing() -> None:
    occ = np.zeros((4, 6), dtype=np.int8)
    occ[1, 4] = OCCUPIED
    fm = FloorMap.from_occupancy(occ, 0.1, origin=(2.0, -1.0))
    xy = fm.cell_to_world([1, 4])
    np.testing.assert_allclose(xy, [2.45, -0.85])
    ij = fm.world_to_cell(xy)
    assert occ[ij[0], ij[1]] == OCCUPIED
    assert fm.occupied_at(xy) and not fm.occupied_at([2.05, -0.95])
    grid = np.stack(np.meshgrid(np.arange(4), np.arange(6), indexing="ij"), -1)
    np.testing.assert_array_equal(fm.world_to_cell(fm.cell_to_world(grid)), grid)
    np.testing.assert_allclose(fm.bounds, [[2.0, -1.0], [2.6, -0.6]])


def test_outside_the_map_blocks() -> None:
    fm = FloorMap.from_occupancy(np.zeros((3, 3), dtype=bool), 0.1)
    out = np.array([[-0.01, 0.1], [0.1, 0.31], [5, 5]])
    assert not fm.in_bounds(out).any()
    assert fm.occupied_at(out).all()
    assert (fm.distance_at(out) == 0).all()
    assert np.isnan(fm.height_at(out)).all()


def test_unknown_policy() -> None:
    occ = np.array([[FREE, UNKNOWN, FREE]])
    assert FloorMap.from_occupancy(occ, 0.1, unknown="occupied").occupied_at([0.15, 0.05])
    assert not FloorMap.from_occupancy(occ, 0.1, unknown="free").occupied_at([0.15, 0.05])


def test_save_load(tmp_path: Path) -> None:
    rng = np.random.default_rng(0)
    occ = rng.choice([-1, 0, 1], (7, 9)).astype(np.int8)
    h = rng.uniform(0, 0.1, (7, 9))
    h[0, 0] = np.nan
    fm = FloorMap.from_occupancy(occ, 0.03, origin=(0.5, 0.25), height=h, unknown="free")
    fm.save(tmp_path / "m.npz")
    back = FloorMap.load(tmp_path / "m.npz")
    np.testing.assert_array_equal(back.occupancy, fm.occupancy)
    np.testing.assert_array_equal(back.height, fm.height)
    np.testing.assert_array_equal(back.distance, fm.distance)
    assert back.resolution == fm.resolution and back.unknown == "free"
    np.testing.assert_array_equal(back.origin, fm.origin)


def test_load_errors(tmp_path: Path) -> None:
    with pytest.raises(FileMissing):
        FloorMap.load(tmp_path / "none.npz")
    (tmp_path / "bad.npz").write_bytes(b"not a zip")
    with pytest.raises(WorldError, match="not a passo floor map"):
        FloorMap.load(tmp_path / "bad.npz")


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"occupancy": np.zeros(5)}, "2-D"),
        ({"occupancy": np.full((2, 2), 3)}, "values"),
        ({"resolution": 0.0}, "resolution"),
        ({"resolution": -1.0}, "resolution"),
        ({"origin": (0.0, np.nan)}, "origin"),
        ({"height": np.zeros((3, 3))}, "height map shape"),
        ({"unknown": "maybe"}, "policy"),
    ],
)
def test_bad_input(kwargs: dict, match: str) -> None:
    args = {"occupancy": np.zeros((2, 2)), "resolution": 0.1, **kwargs}
    with pytest.raises(InvalidArgument, match=match):
        FloorMap.from_occupancy(**args)


def test_a_floor_map_too_large_for_memory_is_refused_with_its_size_first(monkeypatch: pytest.MonkeyPatch) -> None:
    """Estimated before anything is allocated: the message names the cells and the bytes."""
    import passo.validate
    from passo.errors import ResourceLimit
    from passo.world import load_world

    w = load_world("room")
    monkeypatch.setattr(passo.validate, "available_memory", lambda: 100 << 20)  # a 100 MiB machine
    with pytest.raises(ResourceLimit, match=r"4201 × 3201 cells.*MiB of memory.*coarser floor resolution"):
        w.floor_map(0.001)
    assert w.floor_map(0.02).distance.shape[0] > 0  # what fits is built as before
