"""Benchmark: the Willow Garage building into MuJoCo (target: the import costs no more than
loading the world for the walk, ratio ≤ 1).

The figure: ``passo.simulation.model.build_sim_model`` of passo-mini in the Willow Garage
collision mesh for the thesis' route (15.0, 2.5) → (21.0, 2.5) with the walk's 1 m margin —
the mesh cut into convex pieces (``passo.simulation.mesh_pieces``), the robot imported, the
model compiled — minus the same build without a world (the robot's own part). Anchor, in the
same run: ``passo.world.load_world`` of the same mesh at 0.05 m (read, voxelize, octree), which
every walk in that world pays first. The whole building without a region is printed beside it
(what a walk never asks for: the region is always given).

CPU time is printed beside wall time: on a shared machine it is the better estimate.

Run: ``.venv/bin/python benchmarks/bench_simulation_world_import.py``.
"""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
MESH = ROOT.parent / "shared" / "worlds" / "willowgarage" / "meshes" / "willowgarage_collision.dae"
START, GOAL, MARGIN = (15.0, 2.5), (21.0, 2.5), 1.0


def _timed(fn):
    t0, c0 = time.perf_counter(), time.process_time()
    out = fn()
    return out, time.perf_counter() - t0, time.process_time() - c0


def main() -> None:
    from passo.progress import set_quiet
    from passo.robot import load_robot
    from passo.simulation import SimulationParams
    from passo.simulation.model import build_sim_model
    from passo.world import load_world

    set_quiet(True)
    robot = load_robot("passo-mini")
    params = SimulationParams(obstacles="mesh")
    world, load_s, load_cpu = _timed(lambda: load_world(MESH, resolution=0.05))
    xy = np.array([START, GOAL])
    region = np.stack([xy.min(axis=0) - MARGIN, xy.max(axis=0) + MARGIN])
    build_sim_model(robot, None, params)  # warm the robot's import (trimesh, MuJoCo)
    _, bare_s, bare_cpu = _timed(lambda: build_sim_model(robot, None, params))
    sim, with_s, with_cpu = _timed(lambda: build_sim_model(robot, world, params, region=region))
    _, all_s, all_cpu = _timed(lambda: build_sim_model(robot, world, params))
    imp_s, imp_cpu = with_s - bare_s, with_cpu - bare_cpu
    info = sim.world_info
    print(f"Willow Garage ({len(world.mesh.faces)} triangles), route {START} → {GOAL}, margin {MARGIN} m")
    print(f"  pieces: {info['count']} geoms (whole {info['whole']}, flat parts {info['flat_parts']}, "
          f"clipped {info['clipped']}, "
          f"thickened {info['thickened']}, skipped {info['skipped_degenerate']})")
    print(f"  world import (region): {imp_s:.2f} s wall, {imp_cpu:.2f} s CPU")
    print(f"  anchor load_world 0.05 m: {load_s:.2f} s wall, {load_cpu:.2f} s CPU")
    print(f"  ratio import/anchor: {imp_s / load_s:.2f} wall, {imp_cpu / load_cpu:.2f} CPU (target ≤ 1)")
    print(f"  the whole building, no region: {all_s - bare_s:.2f} s wall, {all_cpu - bare_cpu:.2f} s CPU")


if __name__ == "__main__":
    main()
