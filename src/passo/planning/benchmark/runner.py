"""Run planners × problems × runs, spread over the cores (or a Ray cluster).

Each run is one job ``(problem, planner, run index, time limit, seed, kind)`` where ``kind``
says ``"passo"`` (passo's planner, exact validity), ``"default"`` (passo's default limb set-up:
batched spheres while planning, exact re-check) or ``"ompl"`` (OMPL's planner, same exact
validity one state at a time) or ``"ompl_full"`` (OMPL's planner with the plain exact check of
the whole robot, as a straightforward OMPL set-up has it). Jobs go to a process pool (``fork``: problems are built once per
worker and cached) or, with ``ray_address``, to Ray tasks; Ray is an optional extra. Both go
through the sweep's runner, :func:`passo.sweep.executor.map_jobs`.
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from passo.errors import InvalidArgument, PassoError
from passo.planning.benchmark.log import Experiment, PlannerRuns
from passo.planning.benchmark.problems import BenchProblem, load_problem
from passo.planning.planner import make_planner
from passo.planning.problem import Termination
from passo.planning.result import PlannerStatus

_CACHE: dict[str, BenchProblem] = {}


@dataclass(frozen=True)
class Job:
    problem: str
    planner: str
    run: int
    time_limit: float
    seed: int
    kind: str = "passo"

    @property
    def label(self) -> str:
        kinds = {"passo": "passo", "default": "passo_default", "ompl": "ompl",
                 "ompl_full": "ompl_fullcheck"}
        return kinds[self.kind] + "_" + self.planner


def _problem(name: str) -> BenchProblem:
    if name not in _CACHE:
        _CACHE[name] = load_problem(name)
    return _CACHE[name]


def run_job(job: Job) -> dict[str, object]:
    """One run; returns its log properties (``"name TYPE" -> value``)."""
    bp = _problem(job.problem)
    seed = job.seed * 1_000_003 + job.run
    t0 = time.perf_counter()
    if job.kind in ("ompl", "ompl_full"):
        from passo.planning.ompl_bridge import solve_with_ompl

        one = bp.one_full if job.kind == "ompl_full" and bp.one_full is not None else bp.one
        r = solve_with_ompl(bp.problem, job.planner, job.time_limit, seed=seed, is_valid_one=one)
        status, checks, elapsed = r.status, r.stats.state_checks, r.stats.time_s
        length, states, iters = r.length, 0, 0
    elif job.kind == "default" and bp.default is not None:
        ok, elapsed, checks = bp.default(job.planner, job.time_limit, seed)
        status = PlannerStatus.EXACT if ok else PlannerStatus.TIMEOUT
        length, states, iters = float("nan"), 0, 0
    else:
        r = make_planner(job.planner, rng=seed).solve(bp.problem, Termination(job.time_limit))
        status, checks, elapsed = r.status, r.stats.state_checks, r.stats.time_s
        length, states, iters = r.length, r.stats.graph_states, r.stats.iterations
    solved = status is PlannerStatus.EXACT
    return {
        "time REAL": float(elapsed),
        "solved BOOLEAN": solved,
        "approximate solution BOOLEAN": status is PlannerStatus.APPROXIMATE,
        "status ENUM": status.ompl_index,
        "solution length REAL": float(length) if solved else float("nan"),
        "graph states INTEGER": int(states),
        "iterations INTEGER": int(iters),
        "valid state checks INTEGER": int(checks),
        "wall time REAL": time.perf_counter() - t0,
    }


def run_jobs(
    jobs: Sequence[Job], *, workers: int | None = None, ray_address: str | None = None
) -> list[dict[str, object]]:
    """Run ``jobs`` through the sweep's runner (:func:`passo.sweep.executor.map_jobs`): in this
    process, in forked worker processes when ``workers > 1``, or as Ray tasks with ``ray_address``."""
    from passo.sweep.executor import Crashed, default_workers, map_jobs

    jobs = list(jobs)
    if ray_address is None and (workers or default_workers()) > 1:
        for name in {j.problem for j in jobs}:
            _problem(name)  # build once in the parent: forked workers inherit it
    results = map_jobs(run_job, jobs, workers=workers, ray_address=ray_address)
    for job, r in zip(jobs, results):
        if isinstance(r, Crashed):
            raise PassoError(f"benchmark run {job.problem}/{job.label}#{job.run}: {r.message}")
    return results


def benchmark(
    problems: Sequence[str],
    planners: Sequence[str],
    *,
    runs: int = 10,
    time_limit: float = 1.0,
    seed: int = 0,
    ompl: bool = False,
    default: bool = False,
    ompl_full: bool = False,
    workers: int | None = None,
    ray_address: str | None = None,
) -> list[Experiment]:
    """Planners × problems × runs, one :class:`Experiment` per problem."""
    from passo.planning.ompl_bridge import OMPL_PLANNERS

    if runs < 1:
        raise InvalidArgument(f"--runs must be >= 1, got {runs}")
    Termination(time_limit)
    for p in planners:
        make_planner(p)
    jobs: list[Job] = []
    for prob in problems:
        _problem(prob)
        for p in planners:
            name = make_planner(p).name
            kinds = ["passo"]
            if default and _problem(prob).default is not None:
                kinds.append("default")
            if ompl and name in OMPL_PLANNERS:
                kinds.append("ompl")
            if ompl_full and name in OMPL_PLANNERS and _problem(prob).one_full is not None:
                kinds.append("ompl_full")
            for kind in kinds:
                jobs += [Job(prob, name, k, time_limit, seed, kind) for k in range(runs)]
    t0 = time.perf_counter()
    results = run_jobs(jobs, workers=workers, ray_address=ray_address)
    total = time.perf_counter() - t0
    experiments = []
    for prob in problems:
        by: dict[str, PlannerRuns] = {}
        for j, r in zip(jobs, results):
            if j.problem != prob:
                continue
            pr = by.setdefault(j.label, PlannerRuns(
                j.label, {"kind": j.kind, "longest valid segment fraction": 0.01}))
            pr.runs.append(r)
        bp = _problem(prob)
        experiments.append(Experiment(
            name=bp.name, planners=list(by.values()), seed=seed, max_time=time_limit,
            run_count=runs, total_duration=total,
            setup_info=f"problem {bp.name}; space dim {bp.problem.space.dim}; {bp.info}"))
    return experiments


def summarize(exp: Experiment) -> list[dict[str, Any]]:
    """Per planner: median solve time over all runs, success rate, median state checks."""
    import numpy as np

    rows = []
    for p in exp.planners:
        t = np.array([float(r["time REAL"]) for r in p.runs])  # type: ignore[arg-type]
        s = np.array([bool(r["solved BOOLEAN"]) for r in p.runs])
        c = np.array([int(r["valid state checks INTEGER"]) for r in p.runs])  # type: ignore[call-overload]
        rows.append({"planner": p.name, "median_time_s": float(np.median(t)),
                     "success": float(s.mean()), "median_checks": float(np.median(c))})
    return rows


__all__ = ["Job", "benchmark", "run_job", "run_jobs", "summarize"]
