"""The whole ``passo walk --simulate`` per robot: time per stage, and how many robots pass.

Figure 1: wall-clock and CPU seconds of every stage (robot, world, start/goal check, footsteps,
walking pattern, whole-body IK, ZMP correction, checks, simulation) of the 4 m route round a
box (``tests/integration/routes.py``: ARA*'s first solution at ε = 2, the simulation at its
defaults, no pictures) for each robot; anchor: the walk's own duration (the ratio is pipeline
seconds per walked second).
Figure 2: the fraction of example-robot-data's humanoids (talos, romeo, icub, g1, alexander,
human) whose walk passes everything — multibody ZMP ≥ 5 mm inside on every tick, world- and
self-collision-free, joint position and velocity limits, stays up in MuJoCo, final stance
≤ 5 cm from the plan (``summary.json`` status ``ok``); target 1.0.

    python benchmarks/bench_walk_simulate_robots.py [--routes box,straight,turn] [--robots talos,g1]
                                                   [--json OUT.jsonl]

Run from the repository root (it imports ``tests/integration/routes.py``). Timings are noisy on
a machine shared with other jobs; run with ``nice``.
"""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
import traceback
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from tests.integration.routes import BUILTINS, ERD_URDFS, ROBOTS, ROUTES, run_route

STAGES = ("robot", "world", "start/goal check", "footsteps", "walking pattern", "whole-body IK",
          "multibody ZMP correction", "check: multibody ZMP", "check: collisions", "simulation")
SHORT = {"start/goal check": "stance", "walking pattern": "pattern", "whole-body IK": "wb IK",
         "multibody ZMP correction": "zmp corr", "check: multibody ZMP": "zmp chk",
         "check: collisions": "coll chk", "simulation": "sim"}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--routes", default="box", help="comma-separated routes: " + ", ".join(ROUTES))
    ap.add_argument("--robots", default=",".join(ROBOTS), help="comma-separated robots: " + ", ".join(ROBOTS))
    ap.add_argument("--json", metavar="OUT.jsonl", help="also append one JSON line per run")
    ap.add_argument("--debug", action="store_true", help="print the traceback of a run that raised")
    args = ap.parse_args()
    from passo.progress import set_quiet

    set_quiet(True)
    rows = []
    tmp = Path(tempfile.mkdtemp(prefix="bench-walk-sim-"))
    for route in args.routes.split(","):
        for robot in args.robots.split(","):
            try:
                run = run_route(robot, route, tmp / f"{robot}-{route}", tmp / "worlds")
            except Exception as e:  # a robot the pipeline refuses: its row says why
                row = {"robot": robot, "route": route, "status": "error",
                       "failed": f"{type(e).__name__}: {' '.join(str(e).split())[:160]}"}
                if "--debug" in sys.argv:
                    traceback.print_exc()
            else:
                row = run.row()
                s = run.summary
                row["duration_s"] = s.get("duration_s")
                row["stages"] = {k: (s["timings_s"].get(k, 0.0), s.get("cpu_times_s", {}).get(k, 0.0))
                                 for k in STAGES}
            rows.append(row)
            print(json.dumps({k: v for k, v in row.items() if k != "stages"}), flush=True)
            if args.json:
                with open(args.json, "a") as f:
                    f.write(json.dumps(row) + "\n")
    print()
    head = (f"{'robot':11s} {'route':8s} {'status':17s} {'steps':>5s} {'ZMP mm':>7s} {'final mm':>8s} "
            f"{'slip mm':>7s} {'walk s':>6s} {'wall s':>7s} {'CPU s':>6s} {'wall/walk':>9s}")
    print(head)
    for r in rows:
        ratio = r["wall_s"] / r["duration_s"] if r.get("duration_s") else float("nan")
        print(f"{r['robot']:11s} {r['route']:8s} {r['status']:17s} {r.get('steps', '-')!s:>5s} "
              f"{r.get('zmp_margin_mm', float('nan')):7.1f} {r.get('final_error_mm', float('nan')):8.1f} "
              f"{r.get('slip_mm', float('nan')):7.1f} {r.get('duration_s') or float('nan'):6.1f} "
              f"{r.get('wall_s', float('nan')):7.1f} {r.get('cpu_s', float('nan')):6.1f} {ratio:9.2f}"
              + (f"  {r['failed']}" if r.get("failed") else ""))
    print("\nper stage, wall / CPU seconds:")
    print(f"{'robot':11s} {'route':8s} " + " ".join(f"{SHORT.get(k, k):>13s}" for k in STAGES))
    for r in rows:
        if "stages" in r:
            print(f"{r['robot']:11s} {r['route']:8s} "
                  + " ".join(f"{w:6.1f}/{c:6.1f}" for w, c in r["stages"].values()))
    for route in args.routes.split(","):
        erd = [r for r in rows if r["route"] == route and r["robot"] in ERD_URDFS]
        own = [r for r in rows if r["route"] == route and r["robot"] in BUILTINS]
        if erd:
            frac = sum(r["status"] == "ok" for r in erd) / len(erd)
            print(f"\n{route}: example-robot-data humanoids passing {frac:.2f} (target 1.00, ratio {frac:.2f}): "
                  + ", ".join(f"{r['robot']} {r['status']}" for r in erd))
        if own:
            print(f"{route}: built-ins: " + ", ".join(f"{r['robot']} {r['status']}" for r in own))


if __name__ == "__main__":
    main()
