"""Standing surfaces: a band above each cell's own surface (stairs, platforms) vs the global band."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import trimesh

from passo.errors import InvalidArgument
from passo.world import FREE, OCCUPIED, World, load_world
from passo.world.floor_projection import SurfaceBand

BAND = SurfaceBand(clearance=0.02, body_height=1.5, max_height=1.0)
# name: (x0, x1, z0, z1) of boxes spanning y ∈ [0, 1]; no floor in the model (ground z = 0).
BOXES = {
    "platform": (0.5, 1.0, 0.0, 0.15),  # free on top at 0.15
    "wall": (1.5, 1.6, 0.0, 2.0),  # its top is above max_height: an obstacle
    "shelf": (2.0, 2.5, 1.2, 1.25),  # floating inside the body band above the floor: blocks it
    "slab": (3.0, 3.5, 2.0, 2.05),  # above the body band: the floor under it is free
}


@pytest.fixture(scope="module")
def scene(tmp_path_factory: pytest.TempPathFactory) -> World:
    parts = []
    for x0, x1, z0, z1 in BOXES.values():
        b = trimesh.creation.box(extents=(x1 - x0, 1.0, z1 - z0))
        b.apply_translation(((x0 + x1) / 2, 0.5, (z0 + z1) / 2))
        parts.append(b)
    path = Path(tmp_path_factory.mktemp("surfaces")) / "scene.obj"
    trimesh.util.concatenate(parts).export(path)
    return load_world(path, resolution=0.05, fill=True)


def _cell(fm, x: float, y: float = 0.5) -> tuple[int, float]:
    iy, ix = fm.world_to_cell([x, y])
    return int(fm.occupancy[iy, ix]), float(fm.height[iy, ix])


def test_tops_free_at_their_height_obstacles_in_the_band_occupied(scene: World) -> None:
    fm = scene.floor_map(0.05, surfaces=BAND, margin=0.3)
    assert not scene.has_floor and scene.floor_z == 0.0
    assert _cell(fm, 0.3) == (FREE, 0.0)  # the margin: ground
    assert _cell(fm, 0.75) == (FREE, pytest.approx(0.15))  # platform top
    assert _cell(fm, 1.55)[0] == OCCUPIED  # wall
    assert _cell(fm, 2.25)[0] == OCCUPIED  # floor under the shelf
    assert _cell(fm, 3.25) == (FREE, 0.0)  # floor under the high slab
    assert _cell(fm, 1.25) == (FREE, 0.0)


def test_occupied_exactly_where_something_is_in_the_cells_band(scene: World) -> None:
    """Independent check: every cell's band against the boxes themselves."""
    fm = scene.floor_map(0.05, surfaces=BAND, margin=0.3)
    h, w = fm.shape
    centres = fm.cell_to_world(np.stack(np.mgrid[0:h, 0:w], -1).reshape(-1, 2)).reshape(h, w, 2)
    inner = (centres[..., 1] > 0.05) & (centres[..., 1] < 0.95)  # away from the y faces
    for x0, x1, z0, z1 in BOXES.values():
        col = inner & (centres[..., 0] > x0) & (centres[..., 0] < x1)
        hh = fm.height[col]
        in_band = (z1 > hh + BAND.clearance) & (z0 < hh + BAND.body_height)
        assert ((fm.occupancy[col] == OCCUPIED) == in_band).all()


def test_global_band_unchanged_by_default(scene: World) -> None:
    """Without ``surfaces`` the platform lies in the (0, 0.4) band: occupied, as before."""
    fm = scene.floor_map(0.05)
    assert _cell(fm, 0.75)[0] == OCCUPIED and _cell(fm, 3.25) == (FREE, 0.0)
    assert fm.shape == scene.floor_map(0.05, margin=0.0).shape


@pytest.mark.parametrize("kwargs", [{"clearance": -0.1}, {"body_height": float("nan")},
                                    {"clearance": 0.5, "body_height": 0.4}])
def test_bad_surface_band(kwargs: dict[str, float]) -> None:
    with pytest.raises(InvalidArgument, match="surface band"):
        SurfaceBand(**kwargs)


def test_bad_margin(scene: World) -> None:
    with pytest.raises(InvalidArgument, match="margin"):
        scene.floor_map(0.05, margin=-1.0)
