"""The algorithms alone: passo's planners against OMPL's on the same problems, same validity.

For every planner OMPL's Python package also has (PRM, RRT, RRTConnect, KPIECE1, BKPIECE1,
LBKPIECE1), on the built-in problems (2D narrow passage, SE(3) rod through a hole, passo-mini's
left arm around a box with the exact coal check), both libraries get the same exact validity
function — passo in batches, OMPL one state at a time — and the same longest valid segment
fraction (0.01). Prints the median solve time of each, their ratio passo/OMPL (target ≤ 1.0)
and both success rates. RRT* and PRM* are left out: OMPL's run to the time limit whatever
happens (its default cost threshold is 0), so their solve times are equal by construction.

Run: ``.venv/bin/python benchmarks/bench_planning_algorithms.py [--runs N] [--time-limit S]``
"""

from __future__ import annotations

import argparse

import numpy as np

from passo.planning.benchmark import benchmark, summarize

PLANNERS = ["PRM", "RRT", "RRTConnect", "KPIECE1", "BKPIECE1", "LBKPIECE1"]
PROBLEMS = ["narrow_passage", "rod_hole", "arm_box"]


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--runs", type=int, default=20)
    ap.add_argument("--time-limit", type=float, default=5.0)
    ap.add_argument("--workers", type=int, default=1, help="1 keeps timings clean (default)")
    a = ap.parse_args()
    exps = benchmark(PROBLEMS, PLANNERS, runs=a.runs, time_limit=a.time_limit, ompl=True,
                     workers=a.workers)
    print(f"{'problem':15s} {'planner':11s} {'passo [s]':>10s} {'OMPL [s]':>10s} {'ratio':>7s} "
          f"{'passo ok':>8s} {'OMPL ok':>8s}  (target ratio <= 1.0)")
    ratios = []
    for e in exps:
        rows = {r["planner"]: r for r in summarize(e)}
        for p in PLANNERS:
            ps, om = rows[f"passo_{p}"], rows[f"ompl_{p}"]
            ratio = ps["median_time_s"] / om["median_time_s"]
            ratios.append(ratio)
            print(f"{e.name:15s} {p:11s} {ps['median_time_s']:10.4f} {om['median_time_s']:10.4f} "
                  f"{ratio:7.2f} {ps['success']:8.0%} {om['success']:8.0%}")
    print(f"median ratio passo/OMPL over all: {np.median(ratios):.2f} (target <= 1.0); "
          f"anchor: OMPL 2.0.1 measured in this run")


if __name__ == "__main__":
    main()
