"""Pictures of a world: the floor map with its distance field, and octree slices (viewvox).

``write_world_pictures(world, floor_map, out_dir)`` writes ``floor_map.png`` (a top view:
obstacles black, unknown grey, free space coloured by the distance to the nearest obstacle,
with the demo route when given) and ``octree_slices.png`` (horizontal cuts through the octree
at several heights, as binvox's viewvox shows them).
"""

from __future__ import annotations

import os
from collections.abc import Callable, Sequence
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from numpy.typing import NDArray

from passo._io import atomic_path
from passo.world.floor_map import OCCUPIED, UNKNOWN, FloorMap
from passo.world.floor_projection import _cells, _raster
from passo.world.world import World

Pose = Sequence[float]


def _max_pool(grid: NDArray[np.int8], max_px: int = 700) -> NDArray[np.int8]:
    """Shrink a grid for drawing by keeping each block's maximum (thin walls stay visible)."""
    k = int(np.ceil(max(grid.shape) / max_px))
    if k <= 1:
        return grid
    h, w = grid.shape
    pad = np.full(((h + k - 1) // k * k, (w + k - 1) // k * k), grid.min(), dtype=grid.dtype)
    pad[:h, :w] = grid
    return pad.reshape(pad.shape[0] // k, k, pad.shape[1] // k, k).max(axis=(1, 3))


def _save(fig: plt.Figure, path: Path) -> Path:
    with atomic_path(path) as tmp:
        fig.savefig(tmp, format="png", dpi=110, bbox_inches="tight")
    plt.close(fig)
    return path


def plot_floor_map(floor_map: FloorMap, path: str | os.PathLike[str], *, title: str = "",
                   route: tuple[Pose, Pose] | None = None) -> Path:
    """Draw the floor map's distance field, obstacles and unknown cells to ``path`` (PNG)."""
    fm = floor_map
    b = fm.bounds
    extent = (b[0, 0], b[1, 0], b[0, 1], b[1, 1])
    h, w = fm.shape
    fig, ax = plt.subplots(figsize=(min(12.0, 3 + 7 * w / max(h, w)), min(10.0, 2 + 7 * h / max(h, w))))
    dist = np.where(np.isfinite(fm.distance), fm.distance, np.nan)
    d = np.where(fm.blocked, 0.0, dist)  # not masked: masked pixels shimmer white when downsampled
    im = ax.imshow(d, origin="lower", extent=extent, cmap="viridis", interpolation="nearest")
    fig.colorbar(im, ax=ax, shrink=0.8, label="distance to nearest obstacle [m]")
    # Obstacles drawn from a max-pooled grid (1 obstacle > 0 unknown > -1 free) so thin walls show.
    code = np.where(fm.occupancy == OCCUPIED, 1, np.where(fm.occupancy == UNKNOWN, 0, -1)).astype(np.int8)
    code = _max_pool(code)
    overlay = np.zeros((*code.shape, 4))
    overlay[code == 1] = (0, 0, 0, 1)
    overlay[code == 0] = (0.6, 0.6, 0.6, 1)
    ax.imshow(overlay, origin="lower", extent=extent, interpolation="nearest")
    if route is not None:
        for pose, colour, label in ((route[0], "tab:green", "start"), (route[1], "tab:red", "goal")):
            x, y, yaw = pose
            ax.plot(x, y, "o", color=colour, ms=8, label=label)
            ax.arrow(x, y, 0.2 * np.cos(yaw), 0.2 * np.sin(yaw), color=colour, width=0.015)
        ax.legend(loc="upper right")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title(title or f"floor map, {fm.resolution:g} m cells (black: obstacle, grey: unknown)")
    ax.set_aspect("equal")
    return _save(fig, Path(path))


def octree_slice(world: World, z: float, resolution: float | None = None
                 ) -> tuple[NDArray[np.int8], NDArray[np.float64]]:
    """Occupancy of the horizontal plane at height ``z`` [m]: grid (1 occupied, 0 free, −1
    unknown) indexed ``[iy, ix]`` and its extent ``(x0, x1, y0, y1)``."""
    r = world.resolution if resolution is None else resolution
    c, s, o = world.octree.leaves()
    half = s / 2
    cut = (c[:, 2] - half <= z) & (c[:, 2] + half > z)
    b = world.bounds
    origin = np.floor(b[0, :2] / r) * r
    w = max(1, int(np.ceil((b[1, 0] - origin[0]) / r)))
    h = max(1, int(np.ceil((b[1, 1] - origin[1]) / r)))
    grid = np.full((h, w), -1, dtype=np.int8)
    for state, sel in ((0, cut & ~o), (1, cut & o)):
        ix0, ix1 = _cells(c[sel, 0] - half[sel], c[sel, 0] + half[sel], origin[0], r, w, centre=True)
        iy0, iy1 = _cells(c[sel, 1] - half[sel], c[sel, 1] + half[sel], origin[1], r, h, centre=True)
        grid[_raster((h, w), ix0, ix1, iy0, iy1) > 0.5] = state
    if not (~o).any():  # no free space in the tree: what is not occupied is simply empty
        grid[grid == -1] = 0
    return grid, np.array([origin[0], origin[0] + w * r, origin[1], origin[1] + h * r])


def plot_octree_slices(world: World, path: str | os.PathLike[str], *,
                       heights: Sequence[float] | None = None) -> Path:
    """Draw horizontal slices of the octree at ``heights`` [m] (default: six through the world)."""
    b = world.bounds
    if heights is None:
        lo = world.floor_z + 0.5 * world.resolution
        heights = list(np.linspace(lo, max(lo, b[1, 2] - 0.5 * world.resolution), 6))
    n = len(heights)
    cols = min(3, n)
    rows = int(np.ceil(n / cols))
    aspect = (b[1, 1] - b[0, 1]) / max(b[1, 0] - b[0, 0], 1e-9)
    fig, axes = plt.subplots(rows, cols, figsize=(4.2 * cols, 4.2 * rows * min(max(aspect, 0.4), 1.5) + 0.6),
                             squeeze=False)
    cmap = matplotlib.colors.ListedColormap(["#bbbbbb", "#ffffff", "#1f3b73"])
    for ax, z in zip(axes.ravel(), heights, strict=False):
        grid, ext = octree_slice(world, float(z))
        grid = _max_pool(grid)  # the pooled grid keeps the extent (padding is negligible)
        ax.imshow(grid + 1, origin="lower", extent=tuple(ext), cmap=cmap, vmin=0, vmax=2,
                  interpolation="nearest")
        ax.set_title(f"z = {z:.2f} m")
        ax.set_aspect("equal")
        ax.tick_params(labelsize=7)
    for ax in axes.ravel()[n:]:
        ax.axis("off")
    fig.suptitle(f"{world.name}: octree slices at {world.resolution:g} m (blue occupied, grey unknown)")
    return _save(fig, Path(path))


def write_world_pictures(world: World, floor_map: FloorMap, out_dir: str | os.PathLike[str], *,
                         route: tuple[Pose, Pose] | None = None) -> list[Path]:
    """Write ``floor_map.png`` and ``octree_slices.png`` into ``out_dir``; returns their paths."""
    d = Path(out_dir)
    return [
        plot_floor_map(floor_map, d / "floor_map.png", route=route,
                       title=f"{world.name}: floor map at {floor_map.resolution:g} m"),
        plot_octree_slices(world, d / "octree_slices.png"),
    ]


def build_world_demo(source: str, out_dir: str | os.PathLike[str], *, resolution: float = 0.02,
                     echo: Callable[[str], object] = print) -> list[Path]:
    """The world part of ``passo demo``: octree (``world.bt``), floor map (``floor_map.npz``),
    ``world.json`` and the pictures, written into the existing directory ``out_dir``.

    ``echo`` receives one line per stage.
    """
    import time

    from passo._io import write_json
    from passo.world.builtin import BUILTIN_WORLDS, builtin_world_route
    from passo.world.world import load_world

    d = Path(out_dir)
    t0 = time.perf_counter()
    world = load_world(source, resolution=resolution)
    st = world.octree.stats()
    echo(f"world {world.name}: {st['occupied_leaves']} occupied leaves at {world.resolution:g} m "
         f"({time.perf_counter() - t0:.2f} s)")
    t0 = time.perf_counter()
    world.save(d / "world.bt")
    echo(f"octree written: world.bt ({(d / 'world.bt').stat().st_size / 1024:.0f} KiB)")
    fm = world.floor_map(resolution)
    fm.save(d / "floor_map.npz")
    n_free = int((fm.occupancy == 0).sum())
    echo(f"floor map {fm.shape[1]}×{fm.shape[0]} cells: {n_free} free, max clearance "
         f"{float(fm.distance[np.isfinite(fm.distance)].max()):.2f} m ({time.perf_counter() - t0:.2f} s)")
    route = builtin_world_route(source) if source in BUILTIN_WORLDS else None
    pics = write_world_pictures(world, fm, d, route=route)
    echo("pictures: " + ", ".join(p.name for p in pics))
    from passo.commands.map import world_summary

    summary = world_summary(world)
    if route is not None:
        summary["route"] = {"start": list(route[0]), "goal": list(route[1])}
    write_json(d / "world.json", summary)
    return [d / "world.bt", d / "floor_map.npz", d / "world.json", *pics]
