"""The same inputs give the same files whatever the machine's load: the anytime footstep search
stops on its work budget (expansions) by default, not on the clock (DESIGN.md: same inputs,
same seed, same result)."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

WALK = ["walk", "--world", "corridor", "--robot", "passo-mini", "--start", "1.4,0.4,0", "--goal", "2.9,0.4,0"]
TIMING_KEYS = {"planning_time_s", "time_s", "timings", "wall_s", "cpu_s", "realtime_factor", "created", "duration_wall_s"}


def _without_timings(obj):
    if isinstance(obj, dict):
        return {k: _without_timings(v) for k, v in obj.items() if k not in TIMING_KEYS and "time_s" not in k}
    if isinstance(obj, list):
        return [_without_timings(v) for v in obj]
    return obj


def _walk(d: Path) -> subprocess.CompletedProcess:
    env = {**os.environ, "PASSO_QUIET": "1", "MPLBACKEND": "Agg"}
    return subprocess.run([sys.executable, "-m", "passo", *WALK, "-o", str(d)], capture_output=True, text=True,
                          env=env, timeout=900)


@pytest.mark.slow
def test_the_same_walk_under_cpu_load_gives_the_same_files(tmp_path):
    quiet = _walk(tmp_path / "quiet")
    assert quiet.returncode in (0, 1), quiet.stderr
    burn = "import time\nt = time.time()\nwhile time.time() - t < 900: pass\n"
    burners = [subprocess.Popen([sys.executable, "-c", burn]) for _ in range(max(2, os.cpu_count() or 2))]
    try:
        loaded = _walk(tmp_path / "loaded")
    finally:
        for b in burners:
            b.kill()
            b.wait()
    assert loaded.returncode == quiet.returncode, loaded.stderr
    a, b = tmp_path / "quiet", tmp_path / "loaded"
    plan_a, plan_b = (json.loads((d / "footsteps.json").read_text()) for d in (a, b))
    assert plan_a["stopped_by"] in ("final_epsilon", "max_expansions") and plan_a["budget"]["time_limit_s"] is None
    assert _without_timings(plan_a) == _without_timings(plan_b)
    for name in ("trajectory.csv", "com_zmp.csv"):
        assert (a / name).read_bytes() == (b / name).read_bytes(), name
    sa, sb = (json.loads((d / "summary.json").read_text()) for d in (a, b))
    for key in ("steps", "duration_s", "zmp_margin_min_m", "collision_free", "status", "checks"):
        assert sa[key] == sb[key], key
