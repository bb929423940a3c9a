"""Run many independent jobs: in this process, in a process pool, or as Ray tasks.

:func:`map_jobs` calls ``fn(job)`` for every job and hands each result to ``on_result(k,
result)`` as soon as it is there (in completion order), so a caller can write it down at once
and a killed run loses only the jobs in flight. The three back ends give the same results for
the same jobs (a job's result depends on the job alone).

A worker process that dies (a segfault in a native library, the out-of-memory killer) takes
the jobs it was running with it: the pool reports them, and each is run again once, alone in a
fresh process, so an innocent job that shared the pool is not blamed; a job that kills its
worker a second time comes back as :class:`Crashed`. Ray retries a task whose worker died
once (``max_retries=1``) and the same :class:`Crashed` comes back after that.

The pool forks (Linux): workers inherit what the parent loaded (models, compiled kernels).
"""

from __future__ import annotations

import multiprocessing as mp
import os
from collections.abc import Callable, Sequence
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass
from typing import Any

from passo.errors import InvalidArgument


@dataclass(frozen=True)
class Crashed:
    """A job whose worker process died twice: ``message`` says how."""

    message: str


def default_workers() -> int:
    """One worker per core this process may use."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # pragma: no cover - not Linux
        return max(1, os.cpu_count() or 1)


def map_jobs(fn: Callable[[Any], Any], jobs: Sequence[Any], *, workers: int | None = None,
             ray_address: str | None = None, on_result: Callable[[int, Any], None] | None = None) -> list[Any]:
    """``[fn(job) for job in jobs]``, spread out (module docstring); results in job order.

    Args:
        workers: processes (default one per core; 1 runs in this process); with Ray, the CPUs
            of a local cluster it starts.
        ray_address: ``"local"`` (a Ray instance on this machine; an already running one in
            this process is used as it is) or a cluster's address (``"auto"``, ``"ray://…"``).
        on_result: called in this process with ``(index, result)`` as each job finishes.
    """
    jobs = list(jobs)
    out: list[Any] = [None] * len(jobs)

    def done(k: int, r: Any) -> None:
        out[k] = r
        if on_result is not None:
            on_result(k, r)

    if not jobs:
        return out
    if ray_address is not None:
        _run_ray(fn, jobs, ray_address, workers, done)
        return out
    n = default_workers() if workers is None else int(workers)
    if n < 1:
        raise InvalidArgument(f"--workers must be >= 1, got {workers}")
    if n == 1 or len(jobs) == 1:
        for k, job in enumerate(jobs):
            done(k, fn(job))
        return out
    _run_pool(fn, jobs, min(n, len(jobs)), done)
    return out


def _run_pool(fn: Callable[[Any], Any], jobs: list[Any], n: int, done: Callable[[int, Any], None]) -> None:
    ctx = mp.get_context("fork")
    pending = list(range(len(jobs)))[::-1]  # a stack: pop() takes the next job in order
    while pending:
        suspects: list[int] = []
        with ProcessPoolExecutor(n, mp_context=ctx) as pool:
            running: dict[Future[Any], int] = {}
            broken = False
            while (pending and not broken) or running:
                while pending and not broken and len(running) < n:
                    k = pending.pop()
                    running[pool.submit(fn, jobs[k])] = k
                finished, _ = wait(running, return_when=FIRST_COMPLETED)
                for f in finished:
                    k = running.pop(f)
                    try:
                        r = f.result()
                    except BrokenProcessPool:
                        broken = True
                        suspects.append(k)
                        continue
                    done(k, r)
        for k in sorted(suspects):  # each alone: the job that kills its worker again is the culprit
            done(k, _run_alone(fn, jobs[k], ctx))


def _run_alone(fn: Callable[[Any], Any], job: Any, ctx: Any) -> Any:
    with ProcessPoolExecutor(1, mp_context=ctx) as pool:
        try:
            return pool.submit(fn, job).result()
        except BrokenProcessPool as e:
            return Crashed(f"the worker process died twice running this job ({e})")


def _run_ray(fn: Callable[[Any], Any], jobs: list[Any], address: str, workers: int | None,
             done: Callable[[int, Any], None]) -> None:
    try:
        import ray
    except ImportError as e:
        raise InvalidArgument("--ray needs the optional Ray extra, which is not installed: "
                              "pip install 'passo[ray]' (or pip install ray)") from e
    if not ray.is_initialized():
        try:
            if address == "local":
                ray.init(num_cpus=workers, log_to_driver=False, include_dashboard=False)
            else:
                ray.init(address=address, log_to_driver=False)
        except (ConnectionError, RuntimeError, ValueError) as e:
            raise InvalidArgument(f"--ray {address}: no Ray cluster to join there ({' '.join(str(e).split())[:160]}); "
                                  "start one (ray start --head) or use --ray local") from e
    task = ray.remote(fn).options(max_retries=1, num_cpus=1)
    refs = {task.remote(job): k for k, job in enumerate(jobs)}
    while refs:
        ready, _ = ray.wait(list(refs), num_returns=1)
        for ref in ready:
            k = refs.pop(ref)
            try:
                r = ray.get(ref)
            except (ray.exceptions.WorkerCrashedError, ray.exceptions.NodeDiedError,
                    ray.exceptions.LocalRayletDiedError) as e:
                r = Crashed(f"the Ray worker died twice running this job ({type(e).__name__})")
            done(k, r)
