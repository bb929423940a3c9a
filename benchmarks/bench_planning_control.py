"""Kinodynamic planning: passo's control planners against OMPL's on problem (a), the same
propagator and goal.

Problem ``kino_car`` (:mod:`passo.planning.control.car`): a second-order car (SE(2) pose,
forward speed and turn rate; accelerations as controls; RK4 at 0.1 s; durations 1-10 steps,
OMPL's defaults) around a wall. OMPL's control planners (``ompl.control``: RRT, KPIECE1 and
EST; its Python package cannot construct PDST and SST) get passo's propagator as their Python
callback (one state per call), passo's validity (limits and the wall) and passo's goal region
(distance, threshold, goal samples); passo's planners propagate their batches in one call.
passo's SST stops at its first plan.
Prints median solve times (unsolved runs count with the time limit), passo/OMPL (target
≤ 1.0) and both success rates (target: equal within noise); PDST and SST are passo's alone.

Run: ``.venv/bin/python benchmarks/bench_planning_control.py [--runs N] [--time-limit S]``
"""

from __future__ import annotations

import argparse

import numpy as np

from passo.planning.control.bench import benchmark_control

PLANNERS = ["RRT", "KPIECE1", "EST", "SST", "PDST"]


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--runs", type=int, default=10)
    ap.add_argument("--time-limit", type=float, default=20.0)
    ap.add_argument("--problem", default="kino_car")
    a = ap.parse_args()
    (exp,) = benchmark_control([a.problem], PLANNERS, runs=a.runs, time_limit=a.time_limit,
                               ompl=True)
    rows = {p.name: p.runs for p in exp.planners}

    def stats(name: str) -> tuple[float, float, float]:
        runs = rows[name]
        t = np.array([float(r["time REAL"]) for r in runs])  # type: ignore[arg-type]
        ok = np.array([bool(r["solved BOOLEAN"]) for r in runs])
        d = np.array([float(r["control duration REAL"]) for r in runs])  # type: ignore[arg-type]
        return float(np.median(t)), float(ok.mean()), float(np.nanmedian(d)) if ok.any() else float("nan")

    print(f"{a.problem}: {a.runs} runs, time limit {a.time_limit} s")
    print(f"{'planner':8s} {'passo [s]':>10s} {'OMPL [s]':>10s} {'ratio':>7s} {'passo ok':>8s} "
          f"{'OMPL ok':>8s} {'passo plan [s]':>15s} {'OMPL plan [s]':>14s}  (target ratio <= 1.0)")
    ratios = []
    for p in PLANNERS:
        tp, sp, dp = stats(f"control_{p}")
        if f"ompl_control_{p}" not in rows:
            print(f"{p:8s} {tp:10.3f} {'-':>10s} {'-':>7s} {sp:8.0%} {'-':>8s} {dp:15.1f} {'-':>14s}")
            continue
        to, so, do = stats(f"ompl_control_{p}")
        ratios.append(tp / to)
        print(f"{p:8s} {tp:10.3f} {to:10.3f} {tp / to:7.2f} {sp:8.0%} {so:8.0%} {dp:15.1f} {do:14.1f}")
    print(f"median ratio passo/OMPL: {np.median(ratios):.2f} (target <= 1.0); anchor: OMPL's "
          "control planners measured in this run")


if __name__ == "__main__":
    main()
