"""Footstep planning on the built-in world: first solution ≤ 50 ms, ε = 1 within 1 s.

The built-in ``room`` (a partition with a 0.45 m doorway, a table, boxes) from
:func:`passo.world.load_world`, its floor map at 0.02 m, the built-in ``passo-mini`` robot, the
world's demo route (through the doorway). Planner: the anchor's configuration (Hornung's
``footstep_planner`` planning_params.yaml: ARA*, ε₀ = 8, backward search, path-cost heuristic,
recursive sole check, 0.01 m cells, 64 angle bins, 7 s budget), which are passo's defaults,
and the same with passo's admissible ``heading_lattice`` heuristic (see
:mod:`passo.footsteps.heading_lattice`). Measured: time of
the first solution (heuristic set-up included), the smallest ε reached within 1 s and the
time at which ε = 1 is reached (if it is, within the 7 s budget), expansions per second.
Also in the same run: passo's stance-centre bounds (heuristics ``stance_path``, the
default's 2D path seen from the stance centre and scaled by the step table's exact
cost-per-advance ``α``, and ``stance``, its Euclidean, provably consistent version; and
``stance_heading``, the ``stance_path`` bound raised by the step table's trade-off between
advancing and turning towards the target heading). Both built-in robots (``ROBOTS`` env var:
a comma-separated subset).
Anchor in the same run: the anchor's *code* defaults (Euclidean heuristic, ε₀ = 3), emulated
with passo's planner; the anchor's own figure is its 7 s default budget.

The machine is shared: wall-clock timings are noisy, so the process CPU time at each solution
is printed too and the targets are compared on it (the search is single-threaded; the slack
field of the stance bounds runs in a second thread while the first iterations run, and its CPU
time is counted too); the median of ``RUNS`` runs, each with a new planner in the same process,
is printed (the first run of a process also pays the page faults of fresh search buffers,
which the later runs reuse). The time limit itself is wall-clock (the work budget, passo's
default stop, is lifted here so that the figures measure the same 7 s as the anchor).

Run: ``.venv/bin/python benchmarks/bench_footsteps_builtin.py``
"""

from __future__ import annotations

import os
import statistics
import time

from passo.footsteps import FootSpec, FootstepPlanner, FootstepPlannerParams
from passo.robot import BUILTIN_ROBOTS, load_robot
from passo.world import builtin_world_route, load_world

RUNS = 3
FIRST_TARGET_S = 0.050
EPS1_TARGET_S = 1.0
ANCHOR_BUDGET_S = 7.0


def run(fm, spec, start, goal, params):
    """One plan; solution times in wall-clock and in process CPU time [s] from the call."""
    planner = FootstepPlanner(fm, spec, params)
    cpu = []
    c0 = time.process_time()
    plan = planner.plan(start, goal, on_solution=lambda s: cpu.append(time.process_time() - c0))
    c_total = time.process_time() - c0
    sols = plan.solutions
    first = (sols[0].time_s, cpu[0]) if sols else (float("inf"), float("inf"))
    within_1s = [s.epsilon for s, c in zip(sols, cpu) if c <= 1.0]
    eps1 = next((c for s, c in zip(sols, cpu) if s.epsilon <= 1.0), float("inf"))
    eps1_wall = next((s.time_s for s in sols if s.epsilon <= 1.0), float("inf"))
    rate = plan.expansions / max(c_total, 1e-9)
    return first, min(within_1s, default=float("inf")), eps1, rate, plan, eps1_wall


def main() -> None:
    os.environ.setdefault("PASSO_QUIET", "1")
    world = load_world("room")
    fm = world.floor_map(resolution=0.02)
    names = [n for n in os.environ.get("ROBOTS", ",".join(BUILTIN_ROBOTS)).split(",") if n]
    start, goal = builtin_world_route("room")
    for name in names:
        robot = load_robot(name)
        bench_robot(fm, FootSpec.from_humanoid(robot.humanoid, name=robot.name), robot.name, start, goal)


def bench_robot(fm, spec, name, start, goal) -> None:
    """The table of one robot."""
    robot_name = name
    print(f"room floor map {fm.shape[1]}×{fm.shape[0]} cells at 0.02 m; {robot_name}; {start} → {goal}")
    rows = {}
    for label, params in (
        ("passo (anchor config defaults: heuristic path_cost)",
         FootstepPlannerParams(time_limit=ANCHOR_BUDGET_S, max_expansions=None, heuristic="path_cost")),
        ("passo, heading lattice bound (heuristic heading_lattice, admissible)",
         FootstepPlannerParams(time_limit=ANCHOR_BUDGET_S, max_expansions=None, heuristic="heading_lattice")),
        ("passo, stance-centre bound (heuristic stance_path)",
         FootstepPlannerParams(time_limit=ANCHOR_BUDGET_S, max_expansions=None, heuristic="stance_path")),
        ("passo, stance + heading bound (heuristic stance_heading)",
         FootstepPlannerParams(time_limit=ANCHOR_BUDGET_S, max_expansions=None, heuristic="stance_heading")),
        ("passo, stance-centre bound, Euclidean (heuristic stance, admissible)",
         FootstepPlannerParams(time_limit=ANCHOR_BUDGET_S, max_expansions=None, heuristic="stance")),
        ("anchor code defaults (euclidean, ε₀=3)",
         FootstepPlannerParams(time_limit=ANCHOR_BUDGET_S, max_expansions=None, heuristic="euclidean", initial_epsilon=3.0)),
    ):
        res = [run(fm, spec, start, goal, params) for _ in range(RUNS)]
        first = statistics.median(r[0][0] for r in res)
        first_cpu = statistics.median(r[0][1] for r in res)
        eps_1s = statistics.median(r[1] for r in res)
        eps1 = statistics.median(r[2] for r in res)
        rate = statistics.median(r[3] for r in res)
        rate_wall = statistics.median(r[4].expansions / max(r[4].planning_time_s, 1e-9) for r in res)
        eps1_wall = statistics.median(r[5] for r in res)
        p = res[-1][4]
        rows[label] = first_cpu
        print(f"{label}: first solution {first * 1e3:.1f} ms wall / {first_cpu * 1e3:.1f} ms CPU, "
              f"smallest ε within 1 s CPU {eps_1s:g}, ε = 1 at {eps1:.2f} s CPU / {eps1_wall:.2f} s wall, "
              f"{rate:,.0f} expansions per CPU second ({rate_wall:,.0f} per wall second), final: {p.status} ε {p.epsilon:g} "
              f"cost {p.cost:.3f} ({p.steps} steps, {p.expansions} expansions)")
    first = rows["passo (anchor config defaults: heuristic path_cost)"]
    new = rows["passo, heading lattice bound (heuristic heading_lattice, admissible)"]
    print(f"target first solution ≤ {FIRST_TARGET_S * 1e3:.0f} ms: {new * 1e3:.1f} ms CPU with "
          f"heading_lattice (ratio {new / FIRST_TARGET_S:.2f}), {first * 1e3:.1f} ms CPU with the anchor's "
          f"path_cost (ratio {first / FIRST_TARGET_S:.2f}); target ε = 1 ≤ {EPS1_TARGET_S:g} s (see above)")
    print(f"ratio first solution / anchor default budget {ANCHOR_BUDGET_S:g} s: {first / ANCHOR_BUDGET_S:.4f}; "
          f"vs anchor code defaults (same run): "
          + (f"{first / rows['anchor code defaults (euclidean, ε₀=3)']:.2f}"
             if rows["anchor code defaults (euclidean, ε₀=3)"] < float("inf") else "those find no solution in 7 s"))


if __name__ == "__main__":
    main()
