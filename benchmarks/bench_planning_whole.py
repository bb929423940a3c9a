"""The whole thing: passo's default limb set-up against OMPL with the exact check.

passo's default: batched sphere checks while planning on the robot reduced to the group
(pinocchio's buildReducedModel; the fixed part tested once; coal settles the pairs and world
contacts whose spheres overlap; the full exact check, with a 5 mm margin, only for flagged
states coal has not found touching), only the link pairs that can change while the group
moves, those whose relative pose depends on at most three group joints through distance
certificates tabulated at set-up (passo.planning.pair_grid; coal where they fall short), then the re-check of the final path at 2× finer resolution (the exact check's answer
for every state: spheres first, the exact check on what they flag) — timed to the re-checked
path (``LimbPlan.path_time_s``: the ~1 ms time parameterization left out, as OMPL's solve has
none). The set-up (robot reduced to the group, sphere model, distance field, pair certificates)
is printed apart: a one-off query pays it. OMPL: its planner with the
plain exact pinocchio + coal check of the whole robot written in Python, one state at a time
(every pair of the self-collision matrix and the world).

Problems: ``talos_arm_box`` (default when the PyPI package example-robot-data is installed):
PAL's Talos, 32 joints with mesh collision geometry, its left arm's first 4 joints around a box
— the anchor's kind of problem; ``arm_box_mesh`` (the default otherwise): the built-in
passo-mini's left arm (3 DoF), its boxes turned into triangle meshes; ``arm_box``: primitive
boxes. Prints, per planner, the median times, OMPL/passo (target ≥ 10 at equal success), both
success rates, the exact check's cost per state measured here, and the issue's anchor (OMPL
2.0.1, 0.53 ms per state on a 29-DoF mesh humanoid, 4-DoF arm around a box).

Run: ``.venv/bin/python benchmarks/bench_planning_whole.py [--runs N]``
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from passo.planning.benchmark import benchmark, load_problem, summarize
from passo.planning.benchmark.problems import TALOS_URDF, example_robot_data_dir

ANCHOR_S = {"RRTConnect": 0.09, "KPIECE1": 0.12, "LBKPIECE1": 0.40, "BKPIECE1": 0.49,
            "RRT": 0.15, "PRM": 0.05}


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--runs", type=int, default=20)
    ap.add_argument("--time-limit", type=float, default=5.0)
    erd = example_robot_data_dir()
    dflt = "talos_arm_box" if erd is not None and (erd / TALOS_URDF).is_file() else "arm_box_mesh"
    ap.add_argument("--problem", default=dflt,
                    help=f"talos_arm_box, arm_box_mesh or arm_box (default here: {dflt})")
    ap.add_argument("--planners", default=",".join(ANCHOR_S))
    a = ap.parse_args()
    t0, c0 = time.perf_counter(), time.process_time()
    bp = load_problem(a.problem)
    load_wall, load_cpu = time.perf_counter() - t0, time.process_time() - c0
    st = bp.info.get("setup_time", {})
    x = bp.problem.space.sample_uniform(np.random.default_rng(0), 400)
    t0 = time.perf_counter()
    for s in x:
        bp.one_full(s)
    per_state = (time.perf_counter() - t0) / len(x)
    planners = a.planners.split(",")
    exps = benchmark([a.problem], planners, runs=a.runs, time_limit=a.time_limit,
                     ompl_full=True, default=True, workers=1)
    rows = {r["planner"]: r for r in summarize(exps[0])}
    print(f"problem {a.problem}, {a.runs} runs per planner, time limit {a.time_limit} s")
    print(f"exact check here: {per_state * 1e3:.3f} ms per state (anchor: 0.53 ms)")
    print(f"set-up, not in the solve times (a one-off query pays it): loading the problem "
          f"{load_wall:.1f} s wall / {load_cpu:.1f} s CPU, of which passo's LimbSetup "
          f"{st.get('wall_s', float('nan')):.1f} s wall / {st.get('cpu_s', float('nan')):.1f} s CPU "
          f"(pair certificates {st.get('certificates_s', float('nan')):.1f} s"
          f"{', read from the cache' if st.get('certificates_from_cache') else ', tabulated'}); OMPL's exact "
          "check needs the robot and its collision matrix only")
    print(f"{'planner':11s} {'passo dflt [s]':>14s} {'OMPL exact [s]':>14s} {'OMPL/passo':>10s} "
          f"{'ok passo':>8s} {'ok OMPL':>8s} {'checks passo/OMPL':>17s} {'anchor OMPL [s]':>15s}"
          "  (target >= 10x)")
    for p in planners:
        d, o = rows[f"passo_default_{p}"], rows[f"ompl_fullcheck_{p}"]
        print(f"{p:11s} {d['median_time_s']:14.4f} {o['median_time_s']:14.4f} "
              f"{o['median_time_s'] / d['median_time_s']:10.2f} {d['success']:8.0%} "
              f"{o['success']:8.0%} {d['median_checks']:8.0f}/{o['median_checks']:<8.0f} "
              f"{ANCHOR_S[p]:15.2f}")


if __name__ == "__main__":
    main()
