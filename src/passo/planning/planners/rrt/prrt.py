"""pRRT: RRT run in parallel worker processes (OR-parallel RRT, Carpin & Pagello, IROS 2002).

What is parallel: ``thread_count`` (OMPL's default 2) forked worker processes each grow an
independent RRT from the start with their own random stream; real parallelism, no GIL. OMPL's
pRRT instead shares one tree between threads; a shared tree across processes would cost a
round trip per node, so passo parallelizes the search instead. The answer is deterministic for
a seed: the winner is the worker that needed the fewest iterations (ties: lowest index), and a
worker stops as soon as it can no longer beat the best finished one. Without ``fork`` (or with
``thread_count = 1``) the workers run one after another in this process.
"""

from __future__ import annotations

import multiprocessing as mp
import time
from dataclasses import dataclass
from multiprocessing.connection import Connection
from typing import Any

import numpy as np

from passo.errors import InvalidArgument
from passo.planning.planner import Outcome, Planner, SolveContext, register_planner
from passo.planning.planners.rrt.rrt import RRTOptions, grow_rrt
from passo.planning.problem import Termination
from passo.planning.validity import MotionValidator


@dataclass(frozen=True)
class pRRTOptions(RRTOptions):
    """OMPL's pRRT defaults (range 0.2 × extent, goal bias 0.05, 2 threads)."""

    thread_count: int = 2

    def __post_init__(self) -> None:
        super().__post_init__()
        if self.thread_count < 1:
            raise InvalidArgument(f"thread_count must be >= 1, got {self.thread_count}")


def _worker(
    ctx: SolveContext, o: pRRTOptions, best_iter: Any, conn: Connection | None
) -> tuple[np.ndarray | None, int, int, int, int]:
    def stop() -> bool:
        return best_iter is not None and ctx.iterations > best_iter.value

    out = grow_rrt(ctx, o.goal_bias, o.batch, stop)
    if out.path is not None and best_iter is not None:
        with best_iter.get_lock():
            best_iter.value = min(best_iter.value, ctx.iterations)
    res = (out.path, ctx.iterations, ctx.validator.state_checks, ctx.graph_states,
           ctx.validator.calls)
    if conn is not None:
        conn.send(res)
        conn.close()
    return res


@register_planner
class pRRT(Planner):
    """Parallel RRT over worker processes."""

    name = "pRRT"
    Options = pRRTOptions

    def _contexts(self, ctx: SolveContext) -> list[SolveContext]:
        o = self.options
        assert isinstance(o, pRRTOptions)
        seeds = ctx.rng.integers(0, 2**63 - 1, size=o.thread_count)
        left = None
        if ctx.termination.time_limit is not None:
            left = max(1e-3, ctx.termination.time_limit - ctx.termination.elapsed())
        out = []
        for s in seeds:
            term = Termination(left, ctx.termination.max_iterations).start()
            p = ctx.problem
            v = MotionValidator(p.space, p.is_valid, resolution=p.resolution,
                                first_chunk=p.first_chunk, chunk_growth=p.chunk_growth)
            out.append(SolveContext(p, v, term, np.random.default_rng(int(s)), ctx.range))
        return out

    def _solve(self, ctx: SolveContext) -> Outcome:
        o = self.options
        assert isinstance(o, pRRTOptions)
        ctxs = self._contexts(ctx)
        try:
            fork = mp.get_context("fork")
        except ValueError:
            fork = None
        results: list[tuple[np.ndarray | None, int, int, int, int] | None]
        if fork is None or o.thread_count == 1:
            results = [_worker(c, o, None, None) for c in ctxs]
        else:
            best = fork.Value("q", 2**62)
            procs, pipes = [], []
            for c in ctxs:
                recv, send = fork.Pipe(duplex=False)
                p = fork.Process(target=_worker, args=(c, o, best, send), daemon=True)
                p.start()
                send.close()
                procs.append(p)
                pipes.append(recv)
            results = []
            limit = ctxs[0].termination.time_limit
            deadline = time.perf_counter() + (limit if limit is not None else 1e9) + 5.0
            for r in pipes:
                wait = max(0.0, deadline - time.perf_counter())
                results.append(r.recv() if r.poll(wait) else None)
                r.close()
            for p in procs:
                p.join(timeout=1.0)
                if p.is_alive():
                    p.terminate()
                    p.join()
        ctx.extra["workers"] = float(len(ctxs))
        done = [(res[1], i, res) for i, res in enumerate(results) if res is not None]
        for _, _, res in done:
            ctx.iterations += res[1]
            ctx.validator.state_checks += res[2]
            ctx.graph_states += res[3]
            ctx.validator.calls += res[4]
        solved = sorted((it, i, res) for it, i, res in done if res[0] is not None)
        if solved:
            return Outcome(path=solved[0][2][0])
        return Outcome(approximate=np.stack([ctx.start]))
