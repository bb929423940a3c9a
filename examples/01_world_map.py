"""Example 1: a world map — mesh → exact voxels → OctoMap .bt → floor map with distance field.

Run: ``.venv/bin/python examples/01_world_map.py [WORLD] [-o OUT_DIR] [--resolution M]``
(default: the built-in ``room``; WORLD may be a mesh such as
``../shared/worlds/willowgarage/meshes/willowgarage_collision.dae`` or a ``.bt``). Writes
``world.bt`` (open it with octovis), ``floor_map.npz``, ``floor_map.png`` and
``octree_slices.png`` into OUT_DIR.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from passo.world import BUILTIN_WORLDS, FREE, OCCUPIED, builtin_world_route, load_world
from passo.world.report import write_world_pictures


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("world", nargs="?", default="room", help="mesh, .bt or built-in world name")
    ap.add_argument("-o", "--out", default="example-world", help="output folder")
    ap.add_argument("--resolution", type=float, default=0.02, help="voxel size [m]")
    args = ap.parse_args()
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)

    world = load_world(args.world, resolution=args.resolution)
    st = world.octree.stats()
    print(f"{world.name}: {st['occupied_leaves']} occupied leaves at {world.resolution:g} m, "
          f"occupied volume {st['occupied_volume_m3']:.3f} m³, floor at z = {world.floor_z:.3f} m "
          f"({'in the model' if world.has_floor else 'ground plane assumed'})")
    world.save(out / "world.bt")

    fm = world.floor_map(resolution=args.resolution)  # band: floor .. floor + 0.4 m
    fm.save(out / "floor_map.npz")
    print(f"floor map {fm.shape[1]}×{fm.shape[0]} cells: {(fm.occupancy == FREE).sum()} free, "
          f"{(fm.occupancy == OCCUPIED).sum()} occupied")

    route = builtin_world_route(args.world) if args.world in BUILTIN_WORLDS else None
    if route is not None:
        start, goal = route
        print(f"demo route: start {start} (clearance {float(fm.distance_at(start[:2])):.2f} m), "
              f"goal {goal} (clearance {float(fm.distance_at(goal[:2])):.2f} m)")
    boxes = world.occupied_boxes()
    print(f"occupied space as {len(boxes)} merged boxes (for physics); largest "
          f"{np.round(boxes[np.argmax(np.prod(boxes[:, 3:], axis=1)), 3:], 2).tolist()} m")
    for p in write_world_pictures(world, fm, out, route=route):
        print(f"wrote {p}")


if __name__ == "__main__":
    main()
