"""The viewer's displays (Rviz's Displays panel): what is drawn, each toggleable.

Each ``draw_*`` function (re)creates the scene nodes of one display under its own root name
(``/grid``, ``/map``, ``/octree``, ``/tf``, ``/markers/...``, ``/odometry``) from plain data and
the display's properties in :mod:`passo.viewer.config`, and returns the handles it made so the
app can hide or remove them.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import matplotlib
import numpy as np

from passo.viewer.config import GridDisplay, MapDisplay, OctreeDisplay, OdometryDisplay, TFDisplay
from passo.world.floor_map import FREE, OCCUPIED, FloorMap

LEFT_COLOR = (40, 110, 230)
RIGHT_COLOR = (230, 60, 50)
COM_COLOR = (20, 160, 60)
ZMP_COLOR = (230, 120, 20)


def draw_grid(scene: Any, props: GridDisplay, center_xy: Sequence[float] = (0.0, 0.0)) -> list[Any]:
    """Rviz's Grid: ``cell_count`` × ``cell_count`` cells of ``cell_size`` on ``plane``."""
    size = props.cell_count * props.cell_size
    plane = {"xy": "xy", "xz": "xz", "yz": "yz"}[props.plane]
    h = scene.add_grid(
        "/grid", width=size, height=size, plane=plane, cell_size=props.cell_size,
        section_size=props.cell_size * 5, cell_color=props.color, section_color=props.color,
        position=(float(center_xy[0]), float(center_xy[1]), 0.0), visible=props.enabled,
    )
    return [h]


def floor_map_image(floor_map: FloorMap, *, show_distance: bool = False) -> np.ndarray:
    """An RGB image of the floor map, row 0 at the map's top (largest y).

    Occupied black, free white, unknown grey (Rviz's map colours); with ``show_distance`` the
    free cells are shaded by their distance to the nearest obstacle.
    """
    occ = floor_map.occupancy
    img = np.full((*occ.shape, 3), 128, dtype=np.uint8)
    img[occ == OCCUPIED] = 0
    free = occ == FREE
    if show_distance:
        d = np.asarray(floor_map.distance, dtype=float)
        finite = np.isfinite(d)
        dmax = float(d[finite & free].max()) if np.any(finite & free) else 1.0
        shade = np.clip(np.where(finite, d, dmax) / max(dmax, 1e-9), 0, 1)
        cmap = matplotlib.colormaps["magma"]
        rgb = (255 * cmap(0.25 + 0.75 * shade)[..., :3]).astype(np.uint8)
        img[free] = rgb[free]
    else:
        img[free] = 255
    return np.ascontiguousarray(img[::-1])


def draw_map(scene: Any, floor_map: FloorMap, props: MapDisplay) -> list[Any]:
    """Rviz's Map: the occupancy image on the floor plane."""
    (x0, y0), (x1, y1) = floor_map.bounds
    img = floor_map_image(floor_map, show_distance=props.show_distance)
    h = scene.add_image(
        "/map", img, render_width=float(x1 - x0), render_height=float(y1 - y0), format="png",
        position=(float(x0 + x1) / 2, float(y0 + y1) / 2, -0.002), visible=props.enabled,
        cast_shadow=False, receive_shadow=False,
    )
    try:
        h.opacity = props.alpha
    except AttributeError:  # older viser images have no opacity
        pass
    return [h]


def draw_octree(scene: Any, centers: np.ndarray, sizes: np.ndarray | float, props: OctreeDisplay,
                floor_z: float = 0.0) -> list[Any]:
    """OctoMap's occupied cells as boxes coloured by height (like octomap_rviz_plugins).

    Args:
        centers: ``(N, 3)`` cell centres [m].
        sizes: cell edge length(s) [m], scalar or ``(N,)``.
        floor_z: the floor's height [m]; with ``props.hide_floor`` the cells whose top is at
            or below it are left out (they are the floor slab, drawn by the Map display).
    """
    centers = np.asarray(centers, dtype=np.float32).reshape(-1, 3)
    sizes_arr = np.broadcast_to(np.asarray(sizes, dtype=np.float32), (len(centers),))
    if props.hide_floor and len(centers):
        keep = centers[:, 2] + 0.5 * sizes_arr > floor_z + 1e-3
        centers, sizes_arr = centers[keep], sizes_arr[keep]
    if len(centers) == 0:
        return []
    if len(centers) > props.max_cells:
        # keep the highest-z cells last drawn out; a deterministic subsample keeps the picture
        idx = np.linspace(0, len(centers) - 1, props.max_cells).astype(np.int64)
        centers, sizes_arr = centers[idx], sizes_arr[idx]
    z = centers[:, 2]
    t = (z - z.min()) / max(float(np.ptp(z)), 1e-9)
    colors = (255 * matplotlib.colormaps[props.colormap](t)[:, :3]).astype(np.uint8)
    unit = _unit_cube()
    h = scene.add_batched_meshes_simple(
        "/octree", unit[0], unit[1],
        batched_wxyzs=np.tile(np.array([1.0, 0, 0, 0], dtype=np.float32), (len(centers), 1)),
        batched_positions=centers, batched_scales=sizes_arr.astype(np.float32) * 0.98,
        batched_colors=colors, visible=props.enabled,
        opacity=None if props.alpha >= 1 else props.alpha, cast_shadow=False, receive_shadow=False,
        lod="off",  # level-of-detail meshes are built on the client: costly, and cubes need none
    )
    return [h]


def _unit_cube() -> tuple[np.ndarray, np.ndarray]:
    v = np.array([[x, y, z] for x in (-0.5, 0.5) for y in (-0.5, 0.5) for z in (-0.5, 0.5)], dtype=np.float32)
    f = np.array([[0, 1, 3], [0, 3, 2], [4, 6, 7], [4, 7, 5], [0, 4, 5], [0, 5, 1],
                  [2, 3, 7], [2, 7, 6], [0, 2, 6], [0, 6, 4], [1, 5, 7], [1, 7, 3]], dtype=np.uint32)
    return v, f


def sole_outline(x: float, y: float, z: float, yaw: float, sole: np.ndarray) -> np.ndarray:
    """The closed outline ``(M+1, 3)`` of a sole polygon placed at a sole-centre pose."""
    c, s = np.cos(yaw), np.sin(yaw)
    R = np.array([[c, -s], [s, c]])
    pts = np.asarray(sole, dtype=float) @ R.T + np.array([x, y])
    pts = np.vstack([pts, pts[:1]])
    return np.column_stack([pts, np.full(len(pts), z + 0.003)])


def polyline_segments(points: np.ndarray) -> np.ndarray:
    """Consecutive point pairs ``(N-1, 2, 3)`` of a polyline, for ``add_line_segments``."""
    p = np.asarray(points, dtype=np.float32)
    return np.stack([p[:-1], p[1:]], axis=1)


def draw_footsteps(scene: Any, footsteps: Sequence[dict[str, Any]], feet: dict[str, Any],
                   name: str = "/markers/footsteps", visible: bool = True) -> list[Any]:
    """Footstep soles as outlines, left blue and right red, numbered."""
    segs, cols = [], []
    for fs in footsteps:
        side = fs["side"]
        sole = np.asarray(feet[side]["sole"], dtype=float)
        outline = sole_outline(fs["x"], fs["y"], fs.get("z", 0.0), fs["yaw"], sole)
        s = polyline_segments(outline)
        segs.append(s)
        cols.append(np.tile(np.array(LEFT_COLOR if side == "left" else RIGHT_COLOR, dtype=np.uint8), (len(s), 2, 1)))
    if not segs:
        return []
    h = scene.add_line_segments(name, np.concatenate(segs), np.concatenate(cols), thickness=2.5,
                                thickness_units="screen", visible=visible)
    return [h]


def draw_trace(scene: Any, name: str, points: np.ndarray, color: tuple[int, int, int], visible: bool = True,
               thickness: float = 2.5) -> list[Any]:
    """A polyline (CoM or ZMP trace, a path); ``thickness`` in screen pixels."""
    pts = np.asarray(points, dtype=np.float32)
    if len(pts) < 2:
        return []
    seg = polyline_segments(pts)
    cols = np.tile(np.array(color, dtype=np.uint8), (len(seg), 2, 1))
    return [scene.add_line_segments(name, seg, cols, thickness=thickness, thickness_units="screen", visible=visible)]


def draw_polygons(scene: Any, name: str, polygons: Sequence[np.ndarray], z: float, color: tuple[int, int, int],
                  visible: bool = True) -> list[Any]:
    """Closed 2D polygons (support polygons) at height ``z``."""
    segs = []
    for poly in polygons:
        p = np.asarray(poly, dtype=float)
        if len(p) < 2:
            continue
        p = np.vstack([p, p[:1]])
        segs.append(polyline_segments(np.column_stack([p, np.full(len(p), z)])))
    if not segs:
        return []
    seg = np.concatenate(segs)
    cols = np.tile(np.array(color, dtype=np.uint8), (len(seg), 2, 1))
    return [scene.add_line_segments(name, seg, cols, thickness=2.0, thickness_units="screen", visible=visible)]


def draw_tf(scene: Any, names: Sequence[str], T_world: Sequence[np.ndarray], parents: Sequence[int],
            props: TFDisplay) -> list[Any]:
    """Rviz's TF: a frame per link (axes, optional names) and arrows from parent to child."""
    handles: list[Any] = []
    positions = np.array([T[:3, 3] for T in T_world]) if len(T_world) else np.zeros((0, 3))
    for name, T in zip(names, T_world):
        from passo.viewer.robot_view import _wxyz

        handles.append(scene.add_frame(
            f"/tf/{name}", show_axes=props.show_axes, axes_length=props.axes_length,
            axes_radius=props.axes_length / 12, position=tuple(float(v) for v in T[:3, 3]),
            wxyz=_wxyz(T[:3, :3]), visible=props.enabled,
        ))
        if props.show_names:
            handles.append(scene.add_label(f"/tf/{name}/label", name, visible=props.enabled))
    if props.show_arrows:
        pairs = [(positions[p], positions[i]) for i, p in enumerate(parents) if p >= 0]
        if pairs:
            seg = np.array(pairs, dtype=np.float32)
            cols = np.tile(np.array([230, 200, 40], dtype=np.uint8), (len(seg), 2, 1))
            handles.append(scene.add_line_segments("/tf_arrows", seg, cols, thickness=0.002, visible=props.enabled))
    return handles


def draw_odometry(scene: Any, base_xyz: np.ndarray, props: OdometryDisplay) -> list[Any]:
    """Rviz's Odometry: the trail of the base (the last ``keep`` samples)."""
    pts = np.asarray(base_xyz, dtype=float)[-props.keep:]
    return draw_trace(scene, "/odometry", pts, props.color, visible=props.enabled, thickness=2.0)
