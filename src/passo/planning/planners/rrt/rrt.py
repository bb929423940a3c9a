"""RRT (LaValle, "Rapidly-exploring random trees", TR 98-11, 1998), batched.

Each iteration draws ``batch`` targets (each the goal with probability ``goal_bias``), extends
the nearest tree node towards each by at most ``range`` and checks the ``batch`` motions in
one batched call. ``batch = 1`` is OMPL's RRT exactly; larger batches grow the same tree with
the nearest neighbours of up to ``batch - 1`` samples taken one step stale.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from passo.errors import InvalidArgument
from passo.planning.planner import (
    Outcome,
    Planner,
    PlannerOptions,
    SolveContext,
    register_planner,
)
from passo.planning.tree import Tree


@dataclass(frozen=True)
class RRTOptions(PlannerOptions):
    """OMPL's RRT defaults (range 0.2 × extent, goal bias 0.05) plus the batch size."""

    batch: int = 4

    def __post_init__(self) -> None:
        super().__post_init__()
        if self.batch < 1:
            raise InvalidArgument(f"batch must be >= 1, got {self.batch}")


def grow_rrt(
    ctx: SolveContext,
    goal_bias: float,
    batch: int,
    stop: Callable[[], bool] | None = None,
) -> Outcome:
    """The RRT loop on ``ctx`` (also run by each pRRT worker)."""
    tree = Tree(ctx.space, ctx.start)
    best_i, best_d = 0, float(ctx.goal_distance(ctx.start)[0])
    v = ctx.validator
    while not ctx.done() and not (stop is not None and stop()):
        ctx.iterations += batch
        targets = ctx.sample_targets(batch, goal_bias)
        near = tree.nearest(targets)
        new = ctx.steer(tree.x[near], targets, ctx.range)
        moved = ctx.space.distance(tree.x[near], new) > 0
        ok = np.zeros(batch, bool)
        if moved.any():
            ok[moved] = v.motions_valid(tree.x[near[moved]], new[moved])
        if not ok.any():
            continue
        idx = tree.add(new[ok], near[ok])
        d = ctx.goal_distance(new[ok])
        j = int(np.argmin(d))
        if d[j] < best_d:
            best_i, best_d = int(idx[j]), float(d[j])
        ctx.graph_states = len(tree)
        if best_d <= ctx.goal_tolerance:
            return Outcome(path=tree.path(best_i))
    ctx.graph_states = len(tree)
    return Outcome(approximate=tree.path(best_i))


@register_planner
class RRT(Planner):
    """Rapidly-exploring random tree from the start, biased towards the goal."""

    name = "RRT"
    Options = RRTOptions

    def _solve(self, ctx: SolveContext) -> Outcome:
        o = self.options
        assert isinstance(o, RRTOptions)
        return grow_rrt(ctx, o.goal_bias, o.batch)
