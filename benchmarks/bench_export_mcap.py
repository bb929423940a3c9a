"""Benchmark: the demo walk (83 steps, simulated) → a ROS 2 MCAP bag (targets: ≤ 1 s CPU per 10 s of
walk, ≤ 1 MiB per 10 s of walk).

``passo demo`` writes the walk directory (or ``--walk-dir DIR`` reuses one), then
``passo.export.export_ros2(DIR, mcap=OUT.mcap)`` is timed: reading the walk files, building every
message, CDR serialization and the zstd-chunked MCAP file (rosbags' writer).

Anchor, in the same run: the other way to write it — ``mcap`` + ``mcap-ros2-support``'s
``Writer`` (its own CDR encoder from the message definition text, the same zstd chunks) writing
the bulk of the bag, the ``/joint_states`` and ``/tf`` messages of the plan, from plain dicts.
The ratio is passo's whole export (every topic) against that part alone.

Run: ``.venv/bin/python benchmarks/bench_export_mcap.py [--walk-dir DIR]``.
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import tempfile
import time
from pathlib import Path

TARGET_CPU_PER_10S = 1.0  # [s CPU] per 10 s of walk
TARGET_MIB_PER_10S = 1.0


def anchor(walk_dir: Path, out: Path) -> float:
    """CPU seconds for mcap-ros2-support to write the plan's /joint_states and /tf."""
    import numpy as np
    from mcap_ros2.writer import Writer

    from passo.export.ros2_messages import TYPESTORE
    from passo.trajectory import JointTrajectory

    c0 = time.process_time()
    traj = JointTrajectory.from_csv(walk_dir / "trajectory.csv")
    qd = np.gradient(traj.positions, traj.time, axis=0)
    with open(out, "wb") as f:
        w = Writer(f)
        js = w.register_msgdef("sensor_msgs/msg/JointState",
                               TYPESTORE.generate_msgdef("sensor_msgs/msg/JointState", ros_version=2)[0])
        tf = w.register_msgdef("tf2_msgs/msg/TFMessage",
                               TYPESTORE.generate_msgdef("tf2_msgs/msg/TFMessage", ros_version=2)[0])
        names = list(traj.joint_names)
        for i, t in enumerate(traj.time):
            ns = round(float(t) * 1e9)
            stamp = {"sec": ns // 1_000_000_000, "nanosec": ns % 1_000_000_000}
            w.write_message("/joint_states", js, {"header": {"stamp": stamp, "frame_id": ""}, "name": names,
                                                  "position": traj.positions[i].tolist(),
                                                  "velocity": qd[i].tolist(), "effort": []}, log_time=ns)
            b = traj.base[i]
            w.write_message("/tf", tf, {"transforms": [{
                "header": {"stamp": stamp, "frame_id": "world"}, "child_frame_id": "base_link",
                "transform": {"translation": {"x": b[0], "y": b[1], "z": b[2]},
                              "rotation": {"x": b[3], "y": b[4], "z": b[5], "w": b[6]}}}]}, log_time=ns)
        w.finish()
    return time.process_time() - c0


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--walk-dir", type=Path, help="a walk directory to export (default: run passo demo)")
    args = ap.parse_args()
    print("machine shared with other jobs: timings are noisy")
    with tempfile.TemporaryDirectory() as tmp:
        d = Path(tmp)
        walk = args.walk_dir
        if walk is None:
            walk = d / "demo"
            subprocess.run([sys.executable, "-m", "passo", "demo", "-o", str(walk)], check=True,
                           stdout=subprocess.DEVNULL)
        import json

        from passo.export import export_ros2
        from passo.progress import set_quiet

        set_quiet(True)
        summary = json.loads((walk / "summary.json").read_text())
        t0, c0 = time.perf_counter(), time.process_time()
        res = export_ros2(walk, mcap=d / "demo.mcap")
        wall, cpu = time.perf_counter() - t0, time.process_time() - c0
        size = (d / "demo.mcap").stat().st_size
        cpu_anchor = anchor(walk, d / "anchor.mcap")
        size_anchor = (d / "anchor.mcap").stat().st_size
    dur = float(summary["duration_s"])
    n = sum(res.counts.values())
    print(f"\n== {summary['steps']}-step walk, {dur:.1f} s, {summary['ticks']} ticks → MCAP "
          f"({len(res.counts)} topics, {n} messages)")
    print(f"  passo export        {wall:6.2f} s wall  {cpu:6.2f} s CPU  {size / 2**20:6.2f} MiB")
    print(f"  anchor (mcap-ros2, /joint_states + /tf only)  {cpu_anchor:6.2f} s CPU  {size_anchor / 2**20:6.2f} MiB")
    print(f"  ratio passo / anchor (CPU)  {cpu / cpu_anchor:.2f}")
    per10, mib10 = cpu / dur * 10, size / 2**20 / dur * 10
    print(f"  per 10 s of walk: {per10:.2f} s CPU (target ≤ {TARGET_CPU_PER_10S}) "
          + ("met" if per10 <= TARGET_CPU_PER_10S else "NOT met")
          + f", {mib10:.2f} MiB (target ≤ {TARGET_MIB_PER_10S}) " + ("met" if mib10 <= TARGET_MIB_PER_10S else "NOT met"))


if __name__ == "__main__":
    main()
