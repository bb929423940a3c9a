"""Benchmark: a Gazebo world of 23 included models → OctoMap .bt (target: the SDF world costs at
most 1.25× its meshes and primitives voxelized as one plain mesh).

The world (written to a temporary folder): Willow Garage's model folder (``model://willowgarage``,
its 1.1 MB collision COLLADA in inches, posed at (−20, −20)), two NIST stairs
(``model://nist_stairs_120``) and 20 crates (a box and a cylinder each, one model placed 20
times at different poses), a ground plane; ``model://`` resolved through ``--model-path``.
``passo map WORLD -o OUT.bt`` at 0.05 m, run in a fresh process.

Anchor, in the same run and process kind: the very same triangles (what the SDF reader
produced, concatenated) written to one PLY file and mapped with ``passo map MESH -o OUT.bt``
(no SDF, no includes, primitives not filled). The ratio says what reading the SDF (parsing,
includes, poses, per-primitive solid fill) adds to a plain mesh map.

The CPU time of each process is printed beside the wall time: on a machine shared with other
jobs it is the better estimate (the work is single-threaded).

Run: ``.venv/bin/python benchmarks/bench_world_sdf_models.py [--resolution 0.05]``.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SHARED = ROOT.parent / "shared" / "worlds"
TARGET_RATIO = 1.25

CHILD = r"""
import json, resource, sys, time
from passo.cli import main
from passo.progress import set_quiet
set_quiet(True)
t0 = time.perf_counter(); c0 = time.process_time()
status = main(sys.argv[1:])
res = {"status": status, "wall_s": time.perf_counter() - t0, "cpu_s": time.process_time() - c0,
       "peak_rss_bytes": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024}
print(json.dumps(res))
"""

CRATE = """<?xml version="1.0"?>
<sdf version="1.9"><model name="crate"><static>true</static>
  <link name="body"><pose>0 0 0.2 0 0 0</pose>
    <collision name="box"><geometry><box><size>0.6 0.4 0.4</size></box></geometry></collision>
    <collision name="drum"><pose>0.5 0 0.1 0 0 0</pose>
      <geometry><cylinder><radius>0.15</radius><length>0.6</length></cylinder></geometry></collision>
  </link></model></sdf>
"""


def write_world(d: Path) -> Path:
    crate = d / "models" / "crate"
    crate.mkdir(parents=True)
    (crate / "model.sdf").write_text(CRATE)
    (crate / "model.config").write_text('<?xml version="1.0"?><model><name>crate</name>'
                                        '<sdf version="1.9">model.sdf</sdf></model>')
    inc = ["<include><uri>model://willowgarage</uri></include>"]
    inc += [f"<include><uri>model://nist_stairs_120</uri><name>stairs_{i}</name>"
            f"<pose>{x} 2.0 0 0 0 {yaw}</pose></include>" for i, (x, yaw) in enumerate([(2.0, 0.0), (6.0, 1.57)])]
    for i in range(20):
        x, y = 1.0 + 1.5 * (i % 5), -6.0 - 1.5 * (i // 5)
        inc.append(f"<include><uri>model://crate</uri><name>crate_{i}</name>"
                   f"<pose>{x} {y} 0 0 0 {0.3 * i:.2f}</pose></include>")
    ground = ('<model name="ground"><static>true</static><link name="l"><collision name="c"><geometry>'
              "<plane><normal>0 0 1</normal><size>200 200</size></plane></geometry></collision></link></model>")
    world = d / "depot.world"
    world.write_text('<?xml version="1.0"?>\n<sdf version="1.9"><world name="depot">' + ground
                     + "".join(inc) + "</world></sdf>\n")
    return world


def run(argv: list[str]) -> dict[str, float]:
    proc = subprocess.run([sys.executable, "-c", CHILD, *argv], capture_output=True, text=True)
    if proc.returncode != 0 or not proc.stdout.strip():
        sys.exit(f"passo {' '.join(argv)} failed: {proc.stderr.strip()[-2000:]}")
    return json.loads(proc.stdout.strip().splitlines()[-1])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--resolution", type=float, default=0.05)
    args = ap.parse_args()
    if not (SHARED / "willowgarage").is_dir():
        sys.exit(f"shared worlds not found at {SHARED}")
    print("machine shared with other jobs: timings are noisy")
    with tempfile.TemporaryDirectory() as tmp:
        d = Path(tmp)
        world = write_world(d)
        from passo.progress import set_quiet
        from passo.world.sdf import read_sdf
        from passo.world.sdf.sdf_world import scene_meshes

        set_quiet(True)
        scene = read_sdf(world, model_path=[d / "models", SHARED])
        parts, _ = scene_meshes(scene, args.resolution)
        import trimesh

        trimesh.util.concatenate([m for m, _ in parts]).export(d / "same.ply")
        r = str(args.resolution)
        sdf = run(["map", str(world), "-o", str(d / "sdf.bt"), "--resolution", r,
                   "--model-path", str(d / "models"), "--model-path", str(SHARED)])
        mesh = run(["map", str(d / "same.ply"), "-o", str(d / "mesh.bt"), "--resolution", r])
        bt_size = (d / "sdf.bt").stat().st_size
    n_models = len(scene.models)
    ratio = sdf["cpu_s"] / mesh["cpu_s"]
    print(f"\n== SDF world of {n_models} models ({len(scene.geometries)} geometries, "
          f"{sum(len(m.faces) for m, _ in parts)} triangles) → .bt at {args.resolution:g} m")
    print(f"  passo map depot.world   {sdf['wall_s']:6.2f} s wall  {sdf['cpu_s']:6.2f} s CPU  "
          f"peak {sdf['peak_rss_bytes'] / 2**20:.0f} MiB  .bt {bt_size / 2**20:.1f} MiB")
    print(f"  anchor: same triangles  {mesh['wall_s']:6.2f} s wall  {mesh['cpu_s']:6.2f} s CPU  "
          f"peak {mesh['peak_rss_bytes'] / 2**20:.0f} MiB")
    print(f"  ratio SDF / mesh (CPU)  {ratio:.2f}  (target ≤ {TARGET_RATIO}) "
          + ("met" if ratio <= TARGET_RATIO else "NOT met"))


if __name__ == "__main__":
    main()
