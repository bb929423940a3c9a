"""Footstep planning across Willow Garage: first solution ≤ 2 s (the anchor's budget is 7 s).

The thesis' building: ``../shared/worlds/willowgarage/meshes/willowgarage_collision.dae``
through :func:`passo.world.load_world` (voxels and floor map at 0.02 m), the anchor's NAO
(sole 0.16 × 0.088 m, the NAO footstep set of ``footstep_planner/config/footsteps_nao.yaml``)
and the anchor's planning_params.yaml (ARA*, ε₀ = 8, backward search, path-cost heuristic,
recursive sole check, 0.01 m lattice, 64 angle bins, 7 s budget), which are passo's defaults;
also with passo's admissible ``heading_lattice`` heuristic.
Route: from an office in the south row (13.8, 1.5) to an office in the east block (39.5, 10.0),
27 m apart as the crow flies, about 30 m of corridor walking.

Measured: first solution (heuristic set-up included), the smallest ε within 1 s CPU, the time
to ε = 1 (if within the budget), the ε and cost reached within the 7 s budget, expansions per
second. The anchor's own figure is its default 7 s budget (it does
not run here: ROS Electric); the same-run reference is the anchor's *code* defaults
(Euclidean heuristic, ε₀ = 3) emulated with passo's planner. The machine is shared: wall-clock
and process CPU times are both printed, targets are compared on CPU time.

Also in the same run: passo's stance-centre bounds (heuristics ``stance_path``, the
default's 2D path seen from the stance centre and scaled by the step table's exact
cost-per-advance ``α``, and ``stance``, its Euclidean, provably consistent version).

The floor map is cached in the temporary directory (keyed by the mesh's size and mtime)
because voxelizing the building takes most of a minute.

Run: ``.venv/bin/python benchmarks/bench_footsteps_willow.py``
"""

from __future__ import annotations

import os
import statistics
import sys
import tempfile
import time
from pathlib import Path

from passo.footsteps import FootSpec, FootstepPlanner, FootstepPlannerParams, nao_footstep_set
from passo.world import FloorMap, load_world

MESH = Path(__file__).resolve().parents[1].parent / "shared/worlds/willowgarage/meshes/willowgarage_collision.dae"
START, GOAL = (13.8, 1.5, 0.0), (39.5, 10.0, 0.0)
RUNS = 3
TARGET_S = 2.0
ANCHOR_BUDGET_S = 7.0


def floor_map() -> FloorMap:
    st = MESH.stat()
    cache = Path(tempfile.gettempdir()) / f"passo_willow_fm_{st.st_size}_{int(st.st_mtime)}.npz"
    if cache.exists():
        return FloorMap.load(cache)
    t = time.perf_counter()
    fm = load_world(MESH, resolution=0.02).floor_map(resolution=0.02)
    print(f"floor map built in {time.perf_counter() - t:.1f} s (cached at {cache})")
    fm.save(cache)
    return fm


def run(fm, params):
    planner = FootstepPlanner(fm, FootSpec.nao(), params, footstep_set=nao_footstep_set())
    cpu = []
    c0 = time.process_time()
    plan = planner.plan(START, GOAL, on_solution=lambda s: cpu.append(time.process_time() - c0))
    c_total = time.process_time() - c0
    first = (plan.solutions[0].time_s, cpu[0]) if plan.solutions else (float("inf"), float("inf"))
    eps_1s = min((s.epsilon for s, c in zip(plan.solutions, cpu) if c <= 1.0), default=float("inf"))
    eps1 = next((c for s, c in zip(plan.solutions, cpu) if s.epsilon <= 1.0), float("inf"))
    return first, plan.expansions / max(c_total, 1e-9), plan, planner.last_build_time_s, eps_1s, eps1


def main() -> None:
    os.environ.setdefault("PASSO_QUIET", "1")
    if not MESH.is_file():
        sys.exit(f"Willow Garage mesh not found at {MESH}")
    fm = floor_map()
    print(f"Willow Garage floor map {fm.shape[1]}×{fm.shape[0]} cells at {fm.resolution} m; NAO; "
          f"{START} → {GOAL}")
    rows = {}
    for label, params in (
        ("passo (anchor config defaults: heuristic path_cost)", FootstepPlannerParams(time_limit=ANCHOR_BUDGET_S)),
        ("passo, heading lattice bound (heuristic heading_lattice, admissible)",
         FootstepPlannerParams(time_limit=ANCHOR_BUDGET_S, heuristic="heading_lattice")),
        ("passo, stance-centre bound (heuristic stance_path)",
         FootstepPlannerParams(time_limit=ANCHOR_BUDGET_S, heuristic="stance_path")),
        ("passo, stance-centre bound, Euclidean (heuristic stance, admissible)",
         FootstepPlannerParams(time_limit=ANCHOR_BUDGET_S, heuristic="stance")),
        ("anchor code defaults (euclidean, ε₀=3)",
         FootstepPlannerParams(time_limit=ANCHOR_BUDGET_S, heuristic="euclidean", initial_epsilon=3.0)),
    ):
        res = [run(fm, params) for _ in range(RUNS)]
        first = statistics.median(r[0][0] for r in res)
        first_cpu = statistics.median(r[0][1] for r in res)
        rate = statistics.median(r[1] for r in res)
        build = statistics.median(r[3] for r in res)
        eps_1s = statistics.median(r[4] for r in res)
        eps1 = statistics.median(r[5] for r in res)
        p = res[-1][2]
        rows[label] = first_cpu
        print(f"{label}: first solution {first:.2f} s wall / {first_cpu:.2f} s CPU "
              f"(set-up {build:.2f} s wall), smallest ε within 1 s CPU {eps_1s:g}, ε = 1 at "
              f"{eps1:.2f} s CPU, {rate:,.0f} expansions per CPU second; after the "
              f"{ANCHOR_BUDGET_S:g} s budget: {p.status}, ε {p.epsilon:g}, cost {p.cost:.2f}, "
              f"{p.steps} steps, {p.expansions} expansions")
    # Replanning after the start moved 1.5 m along the plan: resumed tree vs a fresh search.
    planner = FootstepPlanner(fm, FootSpec.nao(), FootstepPlannerParams(until_first_solution=True),
                              footstep_set=nao_footstep_set())
    plan = planner.plan(START, GOAL)
    if plan.found:
        k = next(i for i, f in enumerate(plan.footsteps)
                 if (f.x - START[0]) ** 2 + (f.y - START[1]) ** 2 > 1.5**2)
        a, b = plan.footsteps[k], plan.footsteps[k + 1]
        moved = (0.5 * (a.x + b.x), 0.5 * (a.y + b.y), a.yaw)
        c0 = time.process_time()
        again = planner.replan(start_pose=moved)
        c_resumed = time.process_time() - c0
        fresh = FootstepPlanner(fm, FootSpec.nao(), FootstepPlannerParams(until_first_solution=True),
                                footstep_set=nao_footstep_set())
        c0 = time.process_time()
        ref = fresh.plan(moved, GOAL)
        c_fresh = time.process_time() - c0
        print(f"start moved 1.5 m along the plan: resumed search {c_resumed:.2f} s CPU, "
              f"{again.expansions} expansions, cost {again.cost:.2f} (resumed: {planner.last_resumed}); "
              f"fresh search {c_fresh:.2f} s CPU, {ref.expansions} expansions, cost {ref.cost:.2f}")
    first = rows["passo (anchor config defaults: heuristic path_cost)"]
    hl = rows["passo, heading lattice bound (heuristic heading_lattice, admissible)"]
    print(f"target first solution ≤ {TARGET_S:g} s: {first:.2f} s CPU with the defaults (ratio "
          f"{first / TARGET_S:.2f}), {hl:.2f} s CPU with heading_lattice; "
          f"ratio to the anchor's default budget {ANCHOR_BUDGET_S:g} s: {first / ANCHOR_BUDGET_S:.3f}; "
          f"anchor code defaults (same run): "
          + (f"{rows['anchor code defaults (euclidean, ε₀=3)']:.2f} s CPU"
             if rows['anchor code defaults (euclidean, ε₀=3)'] < float('inf') else "no solution in 7 s"))


if __name__ == "__main__":
    main()
