"""Benchmark: the floor map of Willow Garage at 0.02 m (target ≤ 1 s).

The world is the collision mesh voxelized at 0.05 m (built once, not timed); timed is
``World.floor_map(0.02)``: projecting the octree leaves for the robot's height band onto a
2933 × 2285 grid, the height map, and the Euclidean distance field. Anchor, measured in the
same run: the same occupancy grid made the direct way — every occupied voxel in the band
expanded to the floor cells it overlaps with ``numpy`` index arithmetic — plus the same
``scipy`` distance transform with physical sampling; both grids must agree.

Run: ``.venv/bin/python benchmarks/bench_world_floor_map.py``.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np
from scipy import ndimage

from passo.progress import set_quiet
from passo.world import load_world

ROOT = Path(__file__).resolve().parents[1]
MESH = ROOT.parent / "shared" / "worlds" / "willowgarage" / "meshes" / "willowgarage_collision.dae"
TARGET_S = 1.0


def direct_grid(world, fm) -> tuple[np.ndarray, np.ndarray]:  # type: ignore[no-untyped-def]
    """The anchor: expand every occupied voxel in the band into floor cells, then EDT."""
    c, s = world.octree.occupied_leaves()
    z0, z1 = world.default_z_band()
    sel = (c[:, 2] + s / 2 > z0 + 1e-6) & (c[:, 2] - s / 2 < z1 - 1e-6)
    c, s = c[sel], s[sel]
    r = fm.resolution
    h, w = fm.shape
    grid = np.zeros((h, w), dtype=bool)
    lo = np.floor((c[:, :2] - s[:, None] / 2 - fm.origin) / r + 1e-3).astype(int)
    hi = np.ceil((c[:, :2] + s[:, None] / 2 - fm.origin) / r - 1e-3).astype(int)
    n = int((hi - lo).max())
    for dx in range(n):
        for dy in range(n):
            ok = (lo[:, 0] + dx < hi[:, 0]) & (lo[:, 1] + dy < hi[:, 1])
            grid[np.clip(lo[ok, 1] + dy, 0, h - 1), np.clip(lo[ok, 0] + dx, 0, w - 1)] = True
    dist = ndimage.distance_transform_edt(~grid, sampling=r)
    return grid, dist


def main() -> None:
    if not MESH.is_file():
        sys.exit(f"Willow Garage mesh not found at {MESH}")
    set_quiet(True)
    print("machine shared with other jobs: timings are noisy")
    world = load_world(MESH, resolution=0.05)
    times, cpu = [], []
    for _ in range(3):
        t0, c0 = time.perf_counter(), time.process_time()
        fm = world.floor_map(0.02)
        times.append(time.perf_counter() - t0)
        cpu.append(time.process_time() - c0)
    t = min(times)
    t0 = time.perf_counter()
    grid, dist = direct_grid(world, fm)
    t_anchor = time.perf_counter() - t0
    same = np.array_equal(grid, fm.occupancy == 1)
    h, w = fm.shape
    print(f"floor map of Willow Garage at 0.02 m: {w} × {h} cells, {(fm.occupancy == 1).sum():,} occupied")
    print(f"  passo floor_map: best of 3 {t:.3f} s (runs {', '.join(f'{x:.3f}' for x in times)})"
          f"  target ≤ {TARGET_S:g} s  ratio target/measured {TARGET_S / t:.2f}; CPU best {min(cpu):.3f} s")
    print(f"  anchor (direct voxel expansion + EDT with sampling): {t_anchor:.3f} s → "
          f"{t_anchor / t:.2f}× ; same occupancy: {same}; max distance difference "
          f"{np.abs(dist - fm.distance).max():.2e} m")


if __name__ == "__main__":
    main()
