"""Example 2: updating a world — a sensor scan, an obstacle moved, coarse queries.

The octree of the built-in room is edited as octomap_server would: a point cloud with its sensor
origin (rays free, end points occupied), a box added where something was put down and another
cleared where something was taken away; then occupancy is asked at coarser depths
(multi-resolution) and the floor map is rebuilt.

Run: ``.venv/bin/python examples/02_world_updates.py [-o OUT_DIR]``.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from passo.world import load_world
from passo.world.report import plot_floor_map


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("-o", "--out", default="example-world-updates", help="output folder")
    args = ap.parse_args()
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)

    world = load_world("room", resolution=0.05, mark_free=True)
    octree = world.octree
    before = world.floor_map(0.05)

    # A scan from a sensor at 0.3 m height looking at a new crate at x ≈ 1.0 m.
    rng = np.random.default_rng(0)
    hits = np.column_stack([np.full(400, 1.0), rng.uniform(0.3, 0.6, 400), rng.uniform(0.02, 0.2, 400)])
    for _ in range(4):  # space known free needs several hits to turn occupied (log-odds)
        octree.insert_point_cloud(hits, origin=(0.3, 0.45, 0.3))
    # Someone put a box down in the right half and took the box at (1.45, 0.95) away.
    octree.add_box((2.5, 0.4, 0.0), (2.8, 0.7, 0.25))
    octree.clear_box((1.3, 0.8, 0.0), (1.6, 1.1, 0.3))
    world.invalidate()
    after = world.floor_map(0.05)

    probe = np.array([[1.0, 0.45, 0.1], [2.65, 0.55, 0.1], [1.45, 0.95, 0.1]])
    for depth in (16, 14, 12):
        size = world.resolution * 2 ** (16 - depth)
        print(f"depth {depth} ({size:.2f} m cells): occupancy {octree.occupancy(probe, depth=depth).tolist()}")
    changed = int((before.occupancy != after.occupancy).sum())
    print(f"floor map cells changed by the updates: {changed}")
    plot_floor_map(before, out / "floor_before.png", title="room before the updates")
    plot_floor_map(after, out / "floor_after.png", title="after a scan, a new box, a box removed")
    print(f"wrote {out / 'floor_before.png'} and {out / 'floor_after.png'}")


if __name__ == "__main__":
    main()
