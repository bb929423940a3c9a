"""Example 6: footstep planning — ARA* on a footstep lattice, anytime solutions, replanning.

Run: ``.venv/bin/python examples/06_footsteps.py [WORLD] [ROBOT] [-o OUT_DIR]`` (defaults
``room`` and ``passo-mini``, the world's demo route). Writes ``footsteps.json`` (the file
``passo footsteps`` writes) and ``footsteps.png`` into OUT_DIR, then drops a box on the plan,
replans around it and writes ``replanned.json`` / ``replanned.png``.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from passo.footsteps import FootSpec, FootstepPlanner, FootstepPlannerParams
from passo.footsteps.plot import plot_footstep_plan
from passo.robot import load_robot
from passo.world import FloorMap, builtin_world_route, load_world


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("world", nargs="?", default="room", help="built-in world name")
    ap.add_argument("robot", nargs="?", default="passo-mini", help="URDF/xacro file or built-in name")
    ap.add_argument("-o", "--out", default="example-footsteps", help="output folder")
    args = ap.parse_args()
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)

    floor = load_world(args.world).floor_map(resolution=0.02)
    robot = load_robot(args.robot)
    spec = FootSpec.from_humanoid(robot.humanoid, name=robot.name)
    start, goal = builtin_world_route(args.world)

    # The anchor's defaults (ε₀ = 8, backward search, path-cost heuristic); a 2 s budget here.
    planner = FootstepPlanner(floor, spec, FootstepPlannerParams(time_limit=2.0))
    print(f"{robot.name} on {args.world}: {len(planner.footstep_set)} footsteps in the set, "
          f"sole {spec.sole_length:.3f} × {spec.sole_width:.3f} m")
    plan = planner.plan(start, goal, on_solution=lambda s: print(
        f"  solution ε = {s.epsilon:.1f}: cost {s.cost:.3f} after {s.expansions} expansions"))
    print(f"{plan.status}: {plan.steps} steps, cost {plan.cost:.3f}, ε {plan.epsilon:g}, "
          f"{plan.planning_time_s:.2f} s")
    plan.to_json(out / "footsteps.json")
    plot_footstep_plan(plan, floor, out / "footsteps.png", start=start, goal=goal, title="plan")
    if not plan.found:
        return

    # An obstacle appears on the path: a 0.2 m box centred on a footstep halfway along.
    mid = plan.footsteps[len(plan.footsteps) // 2]
    occ = floor.occupancy.copy()
    (iy, ix) = floor.world_to_cell([mid.x, mid.y])
    k = round(0.1 / floor.resolution)
    occ[max(0, iy - k):iy + k, max(0, ix - k):ix + k] = 1
    changed = FloorMap.from_occupancy(occ, floor.resolution, floor.origin, height=floor.height)
    again = planner.replan(floor_map=changed)
    print(f"after the map change: {again.status}, {again.steps} steps, cost {again.cost:.3f}")
    again.to_json(out / "replanned.json")
    plot_footstep_plan(again, changed, out / "replanned.png", start=start, goal=goal, title="replanned")
    print(f"wrote {', '.join(str(p) for p in sorted(out.glob('*')))}")
    assert np.isfinite(again.cost) or again.status != "exact"


if __name__ == "__main__":
    main()
