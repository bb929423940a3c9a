"""Benchmark: passo's exact voxelizer against trimesh's ``voxelized`` (the anchor).

trimesh's voxelizer subdivides triangles until their edges are shorter than the pitch and keeps
the vertices' voxels; on the whole Willow Garage mesh at 0.1 m it exhausted 24 GB. Here both run
on a 15 m × 15 m corner of Willow Garage at 0.2 m, where trimesh finishes. Printed: both times,
the ratio, and each one's holes — the share of 20,000 points sampled on the surface that fall
outside its occupied voxels (passo: none by construction).

Run: ``.venv/bin/python benchmarks/bench_world_voxelize_trimesh.py``.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np
import trimesh

from passo.world.mesh_io import load_mesh
from passo.world.voxelize import voxelize_surface

ROOT = Path(__file__).resolve().parents[1]
MESH = ROOT.parent / "shared" / "worlds" / "willowgarage" / "meshes" / "willowgarage_collision.dae"
PITCH = 0.2
BBOX = (0.0, 0.0, 0.0, 15.0, 15.0, 3.0)


def main() -> None:
    if not MESH.is_file():
        sys.exit(f"Willow Garage mesh not found at {MESH}")
    print("machine shared with other jobs: timings are noisy")
    mesh = load_mesh(MESH, bbox=BBOX)
    pts, _ = trimesh.sample.sample_surface(mesh, 20_000, seed=0)
    t0 = time.perf_counter()
    keys = voxelize_surface(mesh.triangles, PITCH)
    t_passo = time.perf_counter() - t0
    have = {tuple(k) for k in keys}
    miss_passo = np.mean([tuple(k) not in have for k in np.floor(pts * (1 / PITCH)).astype(int)])
    t0 = time.perf_counter()
    vg = mesh.voxelized(PITCH)
    t_tm = time.perf_counter() - t0
    miss_tm = 1.0 - float(np.mean(vg.is_filled(pts)))
    print(f"{len(mesh.faces)} triangles of Willow Garage in {BBOX}, pitch {PITCH} m")
    print(f"  passo exact SAT voxelizer: {t_passo:.3f} s, {len(keys):,} voxels, holes {miss_passo:.2%}")
    print(f"  anchor trimesh voxelized:  {t_tm:.3f} s, {int(vg.filled_count):,} voxels, holes {miss_tm:.2%}")
    print(f"  ratio anchor/passo: {t_tm / t_passo:.0f}× faster")


if __name__ == "__main__":
    main()
