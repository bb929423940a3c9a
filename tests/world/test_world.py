"""World: built-in worlds, floor projection, boxes for physics, Willow Garage, bad sources."""

from __future__ import annotations

from collections import deque
from pathlib import Path

import numpy as np
import pytest
import trimesh

from passo.errors import FileMissing, InvalidArgument, ResourceLimit, UnknownName, UnsupportedFormat
from passo.world import BUILTIN_WORLDS, FREE, OCCUPIED, UNKNOWN, builtin_world_route, load_world
from passo.world.builtin import builtin_world


def _reachable(free: np.ndarray, start: tuple[int, int]) -> np.ndarray:
    seen = np.zeros_like(free)
    q = deque([start])
    seen[start] = True
    while q:
        y, x = q.popleft()
        for dy, dx in ((1, 0), (-1, 0), (0, 1), (0, -1)):
            n = (y + dy, x + dx)
            if 0 <= n[0] < free.shape[0] and 0 <= n[1] < free.shape[1] and free[n] and not seen[n]:
                seen[n] = True
                q.append(n)
    return seen


def test_room_route_needs_a_turn_through_the_doorway(room_fine) -> None:
    fm = room_fine.floor_map(0.02)
    start, goal = builtin_world_route("room")
    clearance = 0.12  # half the robot's width and a margin [m]
    for p in (start, goal):
        assert fm.distance_at(p[:2]) > clearance
    line = np.linspace(start[:2], goal[:2], 200)
    assert (fm.distance_at(line) < clearance).any(), "the straight walk must be blocked"
    free = fm.distance > clearance
    seen = _reachable(free, tuple(fm.world_to_cell(start[:2])))
    assert seen[tuple(fm.world_to_cell(goal[:2]))], "the goal must be reachable through the doorway"
    door = np.array([2.0, 2.425])
    assert fm.distance_at(door) >= 0.45 / 2 - 0.03  # the doorway lets a 0.35 m robot through


def test_room_floor_heights_and_legs(room_fine) -> None:
    fm = room_fine.floor_map(0.02)
    assert room_fine.has_floor and room_fine.floor_z == pytest.approx(0.0)
    free = fm.occupancy == FREE
    np.testing.assert_allclose(fm.height[free], 0.0)
    w = builtin_world("room")
    legs = [b for b in w.boxes if b[5] - b[2] > 0.3 and (b[3] - b[0]) < 0.05]
    assert len(legs) == 4
    for b in legs:
        assert fm.occupied_at([(b[0] + b[3]) / 2, (b[1] + b[4]) / 2])
    # Under the table top (above the band) and between its legs the floor is free.
    assert not fm.occupied_at([0.95, 1.85])


def test_floor_map_marks_every_voxel_in_the_band(room) -> None:
    fm = room.floor_map(0.05)
    c, s = room.octree.occupied_leaves()
    z0, z1 = room.default_z_band()
    sel = (c[:, 2] + s / 2 > z0 + 1e-6) & (c[:, 2] - s / 2 < z1)
    assert fm.occupied_at(c[sel, :2]).all()


def test_floor_map_resolution_independent_of_octree(room) -> None:
    a = room.floor_map(0.05)
    b = room.floor_map(0.025)
    pts = np.random.default_rng(0).uniform([0.05, 0.05], [3.95, 2.95], (2000, 2))
    # A coarse cell is blocked if any fine cell inside it is: never free where the fine one is blocked.
    assert not (~a.occupied_at(pts) & b.occupied_at(pts)).any()


def test_platform_height_and_unknown_without_floor(tmp_path: Path) -> None:
    floor = trimesh.creation.box(extents=(2.0, 2.0, 0.05))
    floor.apply_translation((0, 0, -0.025))
    step = trimesh.creation.box(extents=(0.5, 0.5, 0.1))
    step.apply_translation((0.5, 0.0, 0.05))
    mesh = trimesh.util.concatenate([floor, step])
    mesh.export(tmp_path / "step.obj")
    w = load_world(tmp_path / "step.obj", resolution=0.025, fill=True)
    assert w.has_floor and w.floor_z == pytest.approx(0.0)
    fm = w.floor_map(0.025, z_band=(0.1, 0.5))
    assert fm.height_at([0.5, 0.0]) == pytest.approx(0.1)
    assert fm.height_at([-0.5, 0.0]) == pytest.approx(0.0)
    assert fm.occupancy[tuple(fm.world_to_cell([0.5, 0.0]))] == FREE
    walls = load_world("corridor", resolution=0.05, bbox=(-1, -1, 0.01, 5, 2, 1))
    assert not walls.has_floor  # no floor in the model: a ground plane is assumed
    assert walls.floor_z == pytest.approx(0.0)  # Gazebo's ground plane
    fmw = walls.floor_map(0.05)
    assert fmw.occupancy[tuple(fmw.world_to_cell([1.0, 0.4]))] == FREE


def test_mark_free_band_above_known_space_is_unknown() -> None:
    w2 = load_world("corridor", resolution=0.05, mark_free=True)
    high = w2.floor_map(0.05, z_band=(0.9, 1.2))  # above the known box (the walls end at 0.8 m)
    assert (high.occupancy == UNKNOWN).all()
    # Without free space in the tree, what is not occupied counts as free where one can stand:
    # on the wall tops (0.8 m, within the 0.3 m standing depth below the band), not in the corridor.
    plain = load_world("corridor", resolution=0.05).floor_map(0.05, z_band=(0.9, 1.2))
    on_wall, inside = plain.world_to_cell([1.0, -0.05]), plain.world_to_cell([1.0, 0.4])
    assert plain.occupancy[tuple(on_wall)] == FREE and plain.height_at([1.0, -0.05]) == pytest.approx(0.8)
    assert plain.occupancy[tuple(inside)] == UNKNOWN
    fm2 = w2.floor_map(0.05)
    assert fm2.occupancy[tuple(fm2.world_to_cell([1.0, 0.4]))] == FREE
    assert fm2.occupancy[tuple(fm2.world_to_cell([2.0, 0.2]))] == OCCUPIED


def test_occupied_boxes_cover_exactly_the_occupied_voxels(room) -> None:
    boxes = room.occupied_boxes()
    r = room.resolution
    lo = np.round((boxes[:, :3] - boxes[:, 3:] / 2) / r).astype(int)
    hi = np.round((boxes[:, :3] + boxes[:, 3:] / 2) / r).astype(int)
    cells = set()
    for a, b in zip(lo, hi, strict=True):
        g = np.stack(np.meshgrid(*[np.arange(a[i], b[i]) for i in range(3)], indexing="ij"), -1)
        cells.update(map(tuple, g.reshape(-1, 3)))
    vox = {tuple(v) for v in room.octree.occupied_voxels()}
    assert cells == vox
    assert len(boxes) < len(vox) / 20
    assert sum(int(np.prod(b - a)) for a, b in zip(lo, hi, strict=True)) == len(vox)  # disjoint


def test_builtin_worlds_load_and_have_free_routes() -> None:
    for name in BUILTIN_WORLDS:
        w = load_world(name, resolution=0.05)
        fm = w.floor_map(0.05)
        for p in builtin_world_route(name):
            assert not fm.occupied_at(p[:2]), (name, p)


def test_willow_garage_scaled_to_metres(willow) -> None:
    np.testing.assert_allclose(willow.bounds[1] - willow.bounds[0], [58.6, 45.7, 2.84], atol=0.05)
    assert not willow.has_floor and willow.floor_z == pytest.approx(0.0)
    fm = willow.floor_map(0.2)
    assert (fm.occupancy == OCCUPIED).sum() > 1000 and (fm.occupancy == FREE).sum() > 10000


def test_willow_no_holes(willow, willow_collision_mesh: Path) -> None:
    pts, _ = trimesh.sample.sample_surface(willow.mesh, 40_000, seed=0)
    assert (willow.octree.occupancy(pts) == OCCUPIED).all()


def test_bt_world_round_trip(tmp_path: Path, room) -> None:
    room.save(tmp_path / "r.bt")
    w = load_world(tmp_path / "r.bt")
    assert w.mesh is None and w.resolution == room.resolution
    assert w.floor_z == pytest.approx(room.floor_z) and w.has_floor
    a, b = room.floor_map(0.05), w.floor_map(0.05)
    pts = np.random.default_rng(1).uniform([0, 0], [4, 3], (3000, 2))
    np.testing.assert_array_equal(a.occupied_at(pts), b.occupied_at(pts))


def test_bad_sources(tmp_path: Path) -> None:
    with pytest.raises(FileMissing):
        load_world(tmp_path / "missing.dae")
    with pytest.raises(UnknownName, match="room"):
        load_world("atlantis")
    (tmp_path / "w.xyz").write_text("1 2 3")
    with pytest.raises(UnsupportedFormat):
        load_world(tmp_path / "w.xyz")
    with pytest.raises(InvalidArgument, match="resolution"):
        load_world("room", resolution=0)
    with pytest.raises(InvalidArgument, match="min exceeds max"):
        load_world("room", bbox=(1, 1, 1, 0, 0, 0))
    with pytest.raises(ResourceLimit, match="GiB"):
        load_world("room", resolution=1e-4)
    with pytest.raises(InvalidArgument, match="z_min < z_max"):
        load_world("empty").floor_map(0.05, z_band=(0.5, 0.1))


def test_fill_closed_objects_not_open_rooms(tmp_path: Path) -> None:
    box = trimesh.creation.box(extents=(1.0, 1.0, 1.0))
    box.apply_translation((0.5, 0.5, 0.5))
    box.export(tmp_path / "cube.ply")
    centre = np.array([[0.5, 0.5, 0.5]])
    hollow = load_world(tmp_path / "cube.ply", resolution=0.1)
    solid = load_world(tmp_path / "cube.ply", resolution=0.1, fill=True)
    assert hollow.octree.occupancy(centre)[0] == UNKNOWN
    assert solid.octree.occupancy(centre)[0] == OCCUPIED
    assert solid.octree.stats()["occupied_volume_m3"] == pytest.approx(1.0)
    assert solid.octree.stats()["leaves"] < 100  # pruned into big cubes
    room = load_world("room", resolution=0.1)  # filled by default, but open at the top
    assert room.octree.occupancy([[1.0, 1.0, 0.5]])[0] != OCCUPIED
    assert room.octree.occupancy([[1.45, 0.95, 0.1]])[0] == OCCUPIED  # inside a box


def test_scale_and_up_options(tmp_path: Path) -> None:
    box = trimesh.creation.box(extents=(10.0, 30.0, 5.0))  # decimetres, y up
    box.export(tmp_path / "dm.obj")
    w = load_world(tmp_path / "dm.obj", resolution=0.1, scale=0.1, up="y")
    np.testing.assert_allclose(w.bounds[1] - w.bounds[0], [1.0, 0.5, 3.0], atol=1e-9)
