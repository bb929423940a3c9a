"""The world: where it came from, its octree, its floor, and the views other stages need.

``load_world`` turns a mesh file, an OctoMap ``.bt``, a Gazebo SDF world or model (file or
model folder, :mod:`passo.world.sdf`) or a built-in world name into a :class:`World` (binvox →
binvox2bt → octomap_server of the thesis, ch. 4, in one call).
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import trimesh
from numpy.typing import NDArray
from scipy import ndimage

from passo.errors import FileMissing, InvalidArgument, UnknownName, UnsupportedFormat
from passo.progress import stage
from passo.world.boxes import cubes_to_boxes
from passo.world.builtin import BUILTIN_WORLDS, builtin_world_mesh
from passo.world.floor_map import FloorMap
from passo.world.floor_projection import STAND_DEPTH, SurfaceBand, project_floor
from passo.world.mesh_io import MESH_FORMATS, check_bbox, crop_mesh, load_mesh
from passo.world.octree import OccupancyOctree
from passo.world.voxelize import check_memory, check_resolution, voxelize_surface

DEFAULT_BAND_HEIGHT = 0.4  # [m] the built-in robot's height (0.35 m) and a margin
_FLOOR_AREA_SHARE = 0.25  # a horizontal layer covering this share of the xy bounds is a floor
_FLOOR_SLAB = STAND_DEPTH  # [m] layers this close above the lowest floor layer belong to the same slab


FLOOR_MAP_BYTES_PER_CELL = 64  # a floor map's arrays and the distance transform's scratch [B]


@dataclass
class World:
    """A world model.

    Attributes:
        name: Built-in name or file name.
        octree: The occupancy octree (``.octree.tree`` is the ``octomap.OcTree``).
        mesh: The mesh it was voxelized from (``None`` for a ``.bt``).
        bounds: ``(2, 3)`` min/max corner [m] (the mesh's, else the octree's known leaves').
        floor_z: Height of the floor [m]: the top of the floor's voxels, or the lowest point.
        has_floor: Whether the floor is in the model (else a ground plane at ``floor_z`` — z = 0,
            or the lowest point if lower — is assumed under every floor map cell, as Gazebo's
            ground plane under Willow Garage).
        models: The SDF models it was read from (``{"name", "pose": [x, y, z, roll, pitch, yaw],
            "static", "file", "geometries"}``); empty for a mesh, a ``.bt`` or a built-in world.
    """

    name: str
    octree: OccupancyOctree
    mesh: trimesh.Trimesh | None
    bounds: NDArray[np.float64]
    floor_z: float = 0.0
    has_floor: bool = False
    source: str = ""
    _boxes: NDArray[np.float64] | None = field(default=None, repr=False)
    models: list[dict[str, Any]] = field(default_factory=list, repr=False)

    @property
    def resolution(self) -> float:
        """Voxel size of the octree [m]."""
        return self.octree.resolution

    @property
    def tree(self) -> Any:
        """The raw ``octomap.OcTree``."""
        return self.octree.tree

    def default_z_band(self) -> tuple[float, float]:
        """``(floor_z, floor_z + 0.4)``: the band a ~0.35 m robot's body occupies [m]."""
        return (self.floor_z, self.floor_z + DEFAULT_BAND_HEIGHT)

    def floor_map(self, resolution: float = 0.02, z_band: tuple[float, float] | None = None,
                  unknown: str = "occupied", *, surfaces: SurfaceBand | None = None,
                  margin: float = 0.0) -> FloorMap:
        """The 2-D floor map for the heights ``z_band`` (default :meth:`default_z_band`).

        See :mod:`passo.world.floor_projection` for what each cell means.

        Args:
            resolution: Cell size [m].
            z_band: The robot's band ``(z0, z1)`` [m]; with ``surfaces`` only ``z0`` counts.
            unknown: Unknown-cell policy.
            surfaces: Standing surfaces with a band above each (stairs, platforms: for 3-D
                footstep planning) instead of the global band; ``None`` (default): global band.
            margin: Extra ground around the world's xy bounds [m] (the floor in front of a
                staircase modelled without one); needs a ground plane (no floor in the model).
        """
        r = check_resolution(resolution)
        band = self.default_z_band() if z_band is None else (float(z_band[0]), float(z_band[1]))
        if not band[0] < band[1]:
            raise InvalidArgument(f"z band must have z_min < z_max, got {band}")
        if not (np.isfinite(margin) and margin >= 0):
            raise InvalidArgument(f"floor map margin must be a finite distance ≥ 0 [m], got {margin!r}")
        xy = self.bounds[:, :2] + np.array([[-margin], [margin]])
        shape = np.ceil((xy[1] - xy[0]) / r).astype(np.int64) + 1
        from passo.validate import check_memory

        # per cell: occupancy, heights and the distance field with its transform's scratch
        check_memory(FLOOR_MAP_BYTES_PER_CELL * float(np.prod(shape)),
                     f"a floor map of {shape[0]} × {shape[1]} cells at {r:g} m",
                     "use a coarser floor resolution (--resolution / [footsteps] resolution)")
        c, s, o = self.octree.leaves()
        return project_floor(c, s, o, resolution=r, xy_bounds=xy, z_band=band,
                             ground_z=None if self.has_floor else self.floor_z, unknown=unknown,
                             surfaces=surfaces)

    def occupied_boxes(self) -> NDArray[np.float64]:
        """Occupied space as merged axis-aligned boxes ``(N, 6)``: ``cx, cy, cz, sx, sy, sz`` [m]."""
        if self._boxes is None:
            c, s = self.octree.occupied_leaves()
            self._boxes = cubes_to_boxes(c, s, self.resolution)
        return self._boxes

    def occupied_centers(self, depth: int | None = None) -> tuple[NDArray[np.float64], float]:
        """Centres ``(N, 3)`` [m] of occupied cells at ``depth`` (default: voxels), cell size [m]."""
        return self.octree.occupied_centers(depth=depth)

    def save(self, path: str | os.PathLike[str]) -> None:
        """Write the octree as an OctoMap ``.bt`` file."""
        self.octree.write(path)

    def invalidate(self) -> None:
        """Forget cached views after editing ``octree`` (point clouds, boxes)."""
        self._boxes = None


def fill_interiors(keys: NDArray[np.int64], *, max_bytes: int | None = None,
                   resolution: float = 1.0) -> NDArray[np.int64]:
    """Voxels ``keys`` plus every voxel enclosed by them (not reachable from outside).

    Free space is labelled in 6-connected components (``scipy.ndimage.label``) on a dense grid
    one voxel larger than the voxels' bounds; components not touching its border are interiors.
    """
    if len(keys) == 0:
        return keys
    lo = keys.min(axis=0) - 1
    shape = keys.max(axis=0) - lo + 2
    check_memory(int(np.prod(shape)) // 12, resolution, "filling interiors (a dense grid)", max_bytes)
    solid = np.zeros(tuple(int(x) for x in shape), dtype=bool)
    k = keys - lo
    solid[k[:, 0], k[:, 1], k[:, 2]] = True
    labels, n = ndimage.label(~solid)
    if n <= 1:
        return keys
    border = np.unique(np.concatenate([
        labels[0].ravel(), labels[-1].ravel(), labels[:, 0].ravel(), labels[:, -1].ravel(),
        labels[:, :, 0].ravel(), labels[:, :, -1].ravel()]))
    inside = ~np.isin(labels, border) & (labels > 0)
    extra = np.argwhere(inside)
    return np.concatenate([keys, extra + lo])


def _exposed_tops(octree: OccupancyOctree) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Top heights [m] and areas [m²] of the occupied leaves with no occupied voxel on top."""
    c, s = octree.occupied_leaves()
    r = octree.resolution
    top = c[:, 2] + s / 2
    k = np.round((c - s[:, None] / 2) / r).astype(np.int64)  # min corner voxel of each leaf
    fine = np.round(s / r).astype(np.int64) == 1

    def pack(a: NDArray[np.int64]) -> NDArray[np.int64]:
        a = a + 32768
        return (a[:, 0] << 34) | (a[:, 1] << 17) | a[:, 2]

    table = np.sort(pack(k[fine]))
    above = pack(k + np.array([0, 0, 1], dtype=np.int64) * np.round(s / r).astype(np.int64)[:, None])
    i = np.minimum(np.searchsorted(table, above), max(table.size - 1, 0))
    covered = (table[i] == above) if table.size else np.zeros(len(c), dtype=bool)
    # Leaves the fine voxels do not cover: ask the tree (a coarse leaf may sit on top).
    ask = np.flatnonzero(~covered)
    if ask.size:
        probe = np.ascontiguousarray(c[ask] + np.stack([np.zeros(ask.size), np.zeros(ask.size),
                                                        s[ask] / 2 + r / 2], axis=1))
        covered[ask] = np.asarray(octree.tree.getLabels(probe)) == 1
    return top[~covered], s[~covered] ** 2


def _detect_floor(octree: OccupancyOctree, bounds: NDArray[np.float64]) -> tuple[float, bool]:
    """``(floor_z, has_floor)``.

    The floor is the lowest layer of upward-facing surfaces (occupied leaves with nothing
    occupied on top) covering at least a quarter of the xy bounds; of a floor slab modelled as
    a hollow box (a building's slab, its top 0.2 m above its bottom at z = 0), the top face:
    the highest such layer within the floor map's stand depth (0.3 m) above the lowest, so
    that the lower one stays a standing surface of the floor map while the higher one would
    be an obstacle in its band. Without one there is no floor in the model and the ground is
    Gazebo's plane ``z = 0`` (or the lowest point, if the world reaches below it).
    """
    if len(octree.occupied_leaves()[0]) == 0:
        return min(0.0, float(bounds[0, 2])), False
    r = octree.resolution
    area_xy = float(np.prod(np.maximum(bounds[1, :2] - bounds[0, :2], r)))
    top, area = _exposed_tops(octree)
    layer = np.round(top / r).astype(np.int64)
    z_idx, inv = np.unique(layer, return_inverse=True)
    per_layer = np.bincount(inv, weights=area)
    big = z_idx[per_layer >= _FLOOR_AREA_SHARE * area_xy]
    if big.size == 0:
        return min(0.0, float(bounds[0, 2])), False
    slab = big[big <= big[0] + int(np.ceil(_FLOOR_SLAB / r))]
    return float(slab.max() * r), True


def _world_from_mesh(name: str, mesh: trimesh.Trimesh, resolution: float, *, fill: bool,
                     mark_free: bool, box: NDArray[np.float64] | None, max_bytes: int | None,
                     source: str) -> World:
    r = check_resolution(resolution)
    with stage(f"voxelizing {name} at {r:g} m ({len(mesh.faces)} triangles)"):
        keys = voxelize_surface(mesh.triangles, r, max_bytes=max_bytes, unique=fill)
        if fill:
            keys = fill_interiors(keys, max_bytes=max_bytes, resolution=r)
    bounds = np.array(mesh.bounds, dtype=float)
    free_box = None
    if mark_free:
        b = bounds if box is None else box
        lo = np.floor(b[0] / r).astype(np.int64)
        hi = np.maximum(np.ceil(b[1] / r).astype(np.int64) - 1, lo)
        free_box = (lo, hi)
    with stage("building the octree"):
        octree = OccupancyOctree.from_voxels(keys, r, free_box=free_box)
    floor_z, has_floor = _detect_floor(octree, bounds)
    return World(name, octree, mesh, bounds, floor_z, has_floor, source)


def _reject_mesh_options(name: str, *, scale: float | None, up: str | None, fill: bool | None) -> None:
    """A built-in world is generated in metres, z up, its boxes solid: ``scale``, ``up`` and
    ``fill`` only shape a mesh import, so giving them for one is refused, not ignored."""
    given = [f"{k}={v!r}" for k, v in (("scale", scale), ("up", up if up != "z" else None),
                                         ("fill", fill)) if v is not None]
    if given:
        raise InvalidArgument(f"{', '.join(given)}: not for the built-in world {name!r} (it is "
                              "generated in metres, z up, with solid boxes); drop "
                              f"{'them' if len(given) > 1 else 'it'} or give a mesh file")


def load_world(source: str | os.PathLike[str], *, resolution: float = 0.05, scale: float | None = None,
               up: str | None = None, bbox: Any = None, fill: bool | None = None, mark_free: bool = False,
               max_bytes: int | None = None, model_path: Any = None, geometry: str = "collision") -> World:
    """A world from a mesh file, an OctoMap ``.bt`` file, an SDF file or model folder, or a built-in name.

    Args:
        source: Path (``.obj .stl .ply .off .dae .bt``, ``.sdf``/``.world``, a Gazebo model folder)
            or a name in ``BUILTIN_WORLDS``.
        resolution: Voxel size [m] for meshes (a ``.bt`` keeps its own).
        scale: Metres per mesh unit (default: 1, or the COLLADA ``<unit meter>``).
        up: ``"z"`` or ``"y"``: the mesh's up axis (default ``"z"``).
        bbox: Crop ``(xmin, ymin, zmin, xmax, ymax, zmax)`` [m].
        fill: Fill closed interiors (default: yes for built-in worlds, whose boxes are solid).
        mark_free: Mark the unknown space inside the bounds free.
        max_bytes: Memory budget for voxelization (default: the memory available).
        model_path: SDF only: extra folders for ``model://`` URIs (searched before
            ``GZ_SIM_RESOURCE_PATH``, ``GAZEBO_MODEL_PATH``, ``SDF_PATH``).
        geometry: SDF only: ``"collision"`` (default) or ``"visual"`` shapes.

    Raises:
        PassoError: Missing file, unknown name or format, bad mesh, bad arguments, too fine a
            resolution (:class:`~passo.errors.ResourceLimit`), corrupt ``.bt``.
    """
    text = os.fspath(source)
    box = check_bbox(bbox)
    check_resolution(resolution)
    if text in BUILTIN_WORLDS and not Path(text).exists():
        _reject_mesh_options(text, scale=scale, up=up, fill=fill)
        mesh = builtin_world_mesh(text)
        if box is not None:
            mesh = crop_mesh(mesh, box)
        return _world_from_mesh(text, mesh, resolution, fill=True if fill is None else fill,
                                mark_free=mark_free, box=box, max_bytes=max_bytes, source=text)
    p = Path(text)
    ext = p.suffix.lower()
    if not p.exists():
        if ext in (*MESH_FORMATS, ".bt", ".sdf", ".world") or os.sep in text:
            raise FileMissing(p, "world file")
        raise UnknownName("world (not a file, not a built-in world)", text, BUILTIN_WORLDS)
    from passo.world.sdf import is_sdf_source, load_sdf_world

    if is_sdf_source(p):
        if scale is not None or up not in (None, "z"):
            raise InvalidArgument("an SDF world carries its own <scale> and is Z-up; drop --scale/--up")
        return load_sdf_world(p, resolution=resolution, model_path=model_path, geometry=geometry,
                              fill=fill, bbox=box, mark_free=mark_free, max_bytes=max_bytes)
    if ext == ".bt":
        with stage(f"reading {p.name}"):
            octree = OccupancyOctree.read(p)
        bounds = octree.bounds()
        floor_z, has_floor = _detect_floor(octree, bounds)
        return World(p.name, octree, None, bounds, floor_z, has_floor, str(p.resolve()))
    if ext not in MESH_FORMATS:
        raise UnsupportedFormat(p, (*MESH_FORMATS, ".bt", ".sdf", ".world", "a Gazebo model folder"), "world")
    mesh = load_mesh(p, scale=scale, up=up or "z", bbox=box)
    return _world_from_mesh(p.name, mesh, resolution, fill=bool(fill), mark_free=mark_free,
                            box=box, max_bytes=max_bytes, source=str(p.resolve()))
