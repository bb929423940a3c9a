"""Benchmark: Willow Garage collision mesh → OctoMap .bt (targets: 0.05 m ≤ 5 s and ≤ 2 GB peak
memory; 0.02 m ≤ 20 s).

Each resolution runs in a fresh process (so the peak RSS is that resolution's alone): load the
COLLADA mesh (inches → metres), voxelize it exactly, build the octree and write the ``.bt``.
Anchor, measured in the same run: OctoMap's own bulk insertion — ``OcTree.updateNodes`` of the
very same voxel centres (one C++ call, lazy inner-node updates, then ``updateInnerOccupancy``)
— against passo's octree construction (the ``.bt`` stream built in numpy, read by
``readBinary``). Both trees are compared: they must serialize to identical bytes.

The CPU time of the process is printed beside the wall time: on a machine shared with other
jobs it is the better estimate of the wall time on an idle one (the work is single-threaded).

Run: ``.venv/bin/python benchmarks/bench_world_octree_willow.py [--resolutions 0.05,0.02]``.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
MESH = ROOT.parent / "shared" / "worlds" / "willowgarage" / "meshes" / "willowgarage_collision.dae"
TARGETS_S = {0.05: 5.0, 0.02: 20.0}
TARGET_RSS_GB = 2.0  # at 0.05 m

CHILD = r"""
import json, resource, sys, tempfile, time
from pathlib import Path
import numpy as np, octomap
from passo.progress import set_quiet
from passo.world.mesh_io import load_mesh
from passo.world.octree import OccupancyOctree
from passo.world.voxelize import unique_voxels, voxelize_surface
set_quiet(True)
r = float(sys.argv[1]); mesh_path = sys.argv[2]; anchor = sys.argv[3] == "1"
t0 = time.perf_counter(); c0 = time.process_time()
mesh = load_mesh(mesh_path)
t1 = time.perf_counter()
keys = voxelize_surface(mesh.triangles, r, unique=False)
t2 = time.perf_counter(); c2 = time.process_time()
octree = OccupancyOctree.from_voxels(keys, r)
t3 = time.perf_counter(); c3 = time.process_time()
out = Path(tempfile.mkdtemp()) / "willow.bt"
octree.write(out)
t4 = time.perf_counter(); c4 = time.process_time()
rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024
res = {"r": r, "load_s": t1 - t0, "voxelize_s": t2 - t1, "octree_s": t3 - t2, "write_s": t4 - t3,
       "total_s": t4 - t0, "cpu_s": c4 - c0, "octree_cpu_s": c3 - c2, "peak_rss_bytes": rss, "raw_voxels": int(len(keys)),
       "leaves": int(octree.tree.getNumLeafNodes()), "bt_bytes": out.stat().st_size}
if anchor:
    uniq = unique_voxels(keys)
    ref = octomap.OcTree(r)
    ta = time.perf_counter(); ca = time.process_time()
    ref.updateNodes((uniq + 0.5) * r, 1000.0, lazy_eval=True)
    ref.updateInnerOccupancy()
    res["anchor_updateNodes_s"] = time.perf_counter() - ta
    res["anchor_cpu_s"] = time.process_time() - ca
    res["identical_bytes"] = bytes(ref.writeBinary()) == octree.to_bytes()
print(json.dumps(res))
"""


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--resolutions", default="0.05,0.02")
    ap.add_argument("--no-anchor", action="store_true", help="skip the updateNodes anchor")
    args = ap.parse_args()
    if not MESH.is_file():
        sys.exit(f"Willow Garage mesh not found at {MESH}")
    print("machine shared with other jobs: timings are noisy")
    for r in (float(x) for x in args.resolutions.split(",")):
        proc = subprocess.run([sys.executable, "-c", CHILD, str(r), str(MESH), "0" if args.no_anchor else "1"],
                              capture_output=True, text=True, check=True)
        m = json.loads(proc.stdout.strip().splitlines()[-1])
        target = TARGETS_S.get(r)
        print(f"\n== Willow Garage → .bt at {r:g} m")
        print(f"  load {m['load_s']:.2f} s, voxelize {m['voxelize_s']:.2f} s ({m['raw_voxels']:,} raw voxels), "
              f"octree {m['octree_s']:.2f} s ({m['leaves']:,} leaves), write {m['write_s']:.2f} s "
              f"({m['bt_bytes'] / 2**20:.1f} MiB)")
        line = f"  total {m['total_s']:.2f} s wall ({m['cpu_s']:.2f} s CPU of this process)"
        if target:
            line += f"  target ≤ {target:g} s  ratio target/measured {target / m['total_s']:.2f}"
        print(line)
        gb = m["peak_rss_bytes"] / 1e9
        line = f"  peak RSS {gb:.2f} GB"
        if r == 0.05:
            line += f"  target ≤ {TARGET_RSS_GB:g} GB  ratio {TARGET_RSS_GB / gb:.2f}"
        print(line)
        if "anchor_updateNodes_s" in m:
            print(f"  anchor: octomap updateNodes of the same voxels (deduplicated and sorted first, not "
                  f"timed) {m['anchor_updateNodes_s']:.2f} s wall / {m['anchor_cpu_s']:.2f} s CPU vs passo's "
                  f"octree build {m['octree_s']:.2f} s / {m['octree_cpu_s']:.2f} s CPU → "
                  f"{m['anchor_cpu_s'] / m['octree_cpu_s']:.2f}× (CPU); identical .bt bytes: {m['identical_bytes']}")


if __name__ == "__main__":
    main()
