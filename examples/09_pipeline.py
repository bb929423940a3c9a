"""Example 9: the whole pipeline — a scenario (the thesis' launch file) run end to end.

Run: ``.venv/bin/python examples/09_pipeline.py [-o OUT_DIR] [--simulate]``. Writes a scenario
TOML for the built-in room (its demo route turns through a 0.45 m doorway) and the 6-DoF
humanoid, runs it — world, start/goal checks, footsteps, LIPM walk, whole body, checks,
report — and prints what ``summary.json`` says. The same as ``passo walk SCENARIO.toml -o DIR``.
"""

from __future__ import annotations

import argparse
import os
from pathlib import Path

from passo.pipeline import run_scenario
from passo.scenario import load_scenario
from passo.world import builtin_world_route

SCENARIO = """# passo scenario: the built-in room, walked by passo-mini
start = {start}
goal  = {goal}

[world]
source = "room"

[robot]
source = "passo-mini"

[footsteps]
until_first_solution = true     # ARA*'s first solution: the same plan on any machine
time_limit = 20.0

[walking]
generator = "lipm"              # or "preview"
single_support = 0.5
double_support = 0.1
{simulation}
"""


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("-o", "--output", default="pipeline-example")
    ap.add_argument("--simulate", action="store_true", help="add a [simulation] table (MuJoCo)")
    args = ap.parse_args()
    os.environ.setdefault("MPLBACKEND", "Agg")
    out = Path(args.output)
    out.parent.mkdir(parents=True, exist_ok=True)
    start, goal = builtin_world_route("room")
    path = out.with_suffix(".toml")
    path.write_text(SCENARIO.format(start=list(start), goal=list(goal),
                                    simulation="\n[simulation]\nstabilizer = \"dcm\"\n" if args.simulate else ""))
    outcome = run_scenario(load_scenario(path), out)
    s = outcome.summary
    print(f"scenario {path} → {outcome.out_dir}/")
    print(f"{s['steps']} steps ({s['footstep_status']}), {s['duration_s']:.1f} s of walking with {s['generator']}")
    print(f"multibody ZMP margin ≥ {1000 * s['zmp_margin_min_m']:.1f} mm; collision-free: {s['collision_free']} "
          f"{s['checks']['collision_pairs'] or ''}; joint limits: {s['checks']['joint_limits_ok']}")
    for stage, t in s["timings_s"].items():
        print(f"  {stage:28s} {t:7.3f} s")
    if "simulation" in s:
        print(f"simulation: {'fell' if s['simulation']['fell'] else 'stayed up'}")
    print(f"open {outcome.out_dir}/report.html")


if __name__ == "__main__":
    main()
