"""``passo bench --ray local`` goes through the sweep's runner on a real local Ray cluster."""

from __future__ import annotations

from pathlib import Path

import pytest

from passo.planning.benchmark import benchmark


def test_bench_on_ray_matches_the_local_runs(tmp_path: Path) -> None:
    ray = pytest.importorskip("ray")
    from passo.cli import main

    kw = {"runs": 3, "time_limit": 5.0, "seed": 4}
    local = benchmark(["narrow_passage"], ["RRTConnect"], workers=1, **kw)
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    try:
        on_ray = benchmark(["narrow_passage"], ["RRTConnect"], ray_address="local", **kw)
        out = tmp_path / "b.log"
        assert main(["bench", "--problem", "narrow_passage", "--planners", "RRTConnect", "--runs", "2",
                     "--ray", "local", "-o", str(out)]) == 0
    finally:
        ray.shutdown()
    assert out.read_text().startswith("passo version")
    keys = ("solved BOOLEAN", "solution length REAL", "valid state checks INTEGER", "iterations INTEGER")
    runs = lambda exps: [[r[k] for k in keys] for p in exps[0].planners for r in p.runs]  # noqa: E731
    assert runs(on_ray) == runs(local)
    assert all(r[0] for r in runs(on_ray))
