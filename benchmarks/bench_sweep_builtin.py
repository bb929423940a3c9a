"""Walks-what-it-plans score of the built-in robots on seeded box clutter (goal ≥ 95 % each).

Figure: both built-in robots, ``--scenes`` scenes each (default 200) of box clutter (a 3 m × 3 m
floor, 10 % covered, start and goal 1 m apart and 0.25 m clear of boxes, a route for a disc of
radius 0.15 m guaranteed on the floor map), each job the whole pipeline and the MuJoCo simulation (``passo sweep``). Printed: the
score per robot — the fraction of jobs that walk to the goal and stay up — with its Wilson 95 %
interval, against the 95 % goal; the failures by cause; jobs per minute of the sweep (a process
per core, or ``--ray``); and its speed against a sequential loop of the same jobs in one process
(``--sequential K`` times only the first K jobs of each robot and scales up by their share of
the sweep's own job times). On a machine other work also loads, both are only as good as the
load is steady.

    python benchmarks/bench_sweep_builtin.py [--scenes 200] [--workers N] [--ray local] [-o DIR]
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

from passo.sweep import jobs, run_sweep, scores, spec_from_text
from passo.sweep.executor import default_workers
from passo.sweep.job import run_job

GOAL = 0.95
SPEC = """name = "builtin clutter"
seeds = {scenes}
robots = ["passo-mini", "robovie-x"]
simulate = true

[[scenes]]
generator = "clutter"
size = [3.0, 3.0]
density = 0.1
distance = 1.0
clearance = 0.15
"""


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--scenes", type=int, default=200, help="scenes per robot (default 200)")
    ap.add_argument("--workers", type=int, default=None, help="worker processes (default: one per core)")
    ap.add_argument("--ray", default=None, metavar="ADDRESS|local", help="run the sweep on Ray")
    ap.add_argument("--sequential", type=int, default=None, metavar="K",
                    help="time the sequential loop on the first K jobs of each robot (default: all)")
    ap.add_argument("-o", "--output", default=None, help="results folder (default: a temporary one)")
    args = ap.parse_args()
    spec = spec_from_text(SPEC.format(scenes=args.scenes))
    out = Path(args.output or tempfile.mkdtemp(prefix="passo-bench-sweep-"))
    res = run_sweep(spec, out, workers=args.workers, ray_address=args.ray)
    per_min = 60.0 * res.ran / res.wall_s if res.ran else float("nan")
    print(f"sweep: {len(res.rows)} jobs in {res.wall_s:.0f} s ({res.ran} run now): {per_min:.2f} jobs/min; {out}")
    worst = 1.0
    for s in scores(res.rows, "robot"):
        worst = min(worst, s["rate"])
        print(f"{s['robot']:12s} {s['ok']:4d}/{s['jobs']:<4d} score {100 * s['rate']:5.1f} % "
              f"[{100 * s['lo']:.1f}, {100 * s['hi']:.1f}] vs goal {100 * GOAL:.0f} %: ratio {s['rate'] / GOAL:.2f}  "
              + ", ".join(f"{c}: {n}" for c, n in s["causes"].items()))
    todo = jobs(spec)
    if args.sequential is not None:
        todo = [j for r in spec.robots for j in [j for j in todo if j.robot == r][: args.sequential]]
    t0 = time.perf_counter()
    for j in todo:
        run_job(j)
    seq_s = time.perf_counter() - t0
    # the sequential time of the whole sweep: the timed jobs scaled by their share of the
    # sweep's own per-job times (the first K jobs need not be typical)
    t_job = {r["job_id"]: float(r["t_total_s"]) for r in res.rows}
    share = sum(t_job[j.job_id] for j in todo) / sum(t_job.values())
    seq_all_s = seq_s / share
    busy = sum(t_job.values()) / (res.wall_s * (args.workers or default_workers())) if res.ran else float("nan")
    print(f"sequential loop: {len(todo)} jobs in {seq_s:.0f} s, the whole sweep ≈ {seq_all_s:.0f} s; "
          f"sweep / sequential speed = {seq_all_s / res.wall_s:.2f}; workers busy {100 * busy:.0f} % of the sweep")
    print(f"worst robot score {100 * worst:.1f} % vs goal {100 * GOAL:.0f} %: "
          f"{'met' if worst >= GOAL else 'NOT met'}")


if __name__ == "__main__":
    main()
