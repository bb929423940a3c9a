"""SST, stable sparse RRT (Li, Littlefield & Bekris, "Asymptotically optimal sampling-based
kinodynamic planning", IJRR 2016), as OMPL's ``control::SST``.

Each iteration draws a state (a goal sample with probability ``goal_bias``), selects the
active node of least cost within ``selection_radius`` of it (the nearest when none), and
propagates a random control for a random duration from it (Monte-Carlo propagation). The new
state is kept only if the witness nearest it — a sparse set of states at least
``pruning_radius`` apart — has no representative yet or a costlier one; the old
representative then becomes inactive, and inactive leaves are pruned up the tree. The cost is
the plan's duration [s]. SST keeps improving the best plan until the termination condition
(or until a plan is at most ``cost_threshold`` long); each better plan is recorded in
``ControlPlanResult.solutions``. OMPL's defaults: selection radius 0.2, pruning radius 0.1.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from passo.errors import InvalidArgument
from passo.planning.control.planner import (
    ControlContext,
    ControlOutcome,
    ControlPlanner,
    ControlPlannerOptions,
    register_control_planner,
)
from passo.planning.control.tree import ControlTree
from passo.planning.nearest import StateArray


@dataclass(frozen=True)
class SSTOptions(ControlPlannerOptions):
    """OMPL's SST defaults."""

    selection_radius: float = 0.2
    pruning_radius: float = 0.1

    def __post_init__(self) -> None:
        super().__post_init__()
        if not (self.selection_radius > 0 and self.pruning_radius > 0):
            raise InvalidArgument("SST's selection and pruning radii must be > 0")


@register_control_planner
class SST(ControlPlanner):
    """Stable sparse RRT, asymptotically near-optimal in the plan's duration."""

    name = "SST"
    Options = SSTOptions
    optimizing = True

    def _solve(self, ctx: ControlContext) -> tuple[ControlOutcome, ControlTree]:  # type: ignore[override]
        o = self.options
        assert isinstance(o, SSTOptions)
        sp = ctx.space
        tree = ctx.new_tree()
        active = np.ones(256, bool)
        witnesses = StateArray(sp)
        witnesses.add(ctx.problem.start[None])
        rep = [0]
        best: int | None = None
        threshold = ctx.problem.cost_threshold
        while not ctx.done():
            ctx.iterations += o.batch
            targets = ctx.sample_states(o.batch, o.goal_bias)
            n = len(tree)
            ok = tree.alive[:n] & active[:n]
            d = tree.nodes.distances(targets, ok)
            cost = np.where(d <= o.selection_radius, tree.cost[:n][None, :], np.inf)
            sel = np.where(np.isfinite(cost.min(axis=1)), np.argmin(cost, axis=1), np.argmin(d, axis=1))
            m = ctx.sample_to(tree, sel, targets)
            for i in range(len(sel)):
                if m.steps[i] < ctx.problem.min_steps and not (m.in_goal[i] and m.steps[i] >= 1):
                    continue
                c_new = tree.cost[m.parent[i]] + m.steps[i] * tree.dt
                if best is not None and c_new >= tree.cost[best]:
                    continue  # cannot lead to a better plan (branch-and-bound on duration)
                w = int(witnesses.nearest(m.end[i][None])[0])
                if float(sp.distance(witnesses.states[w], m.end[i])) > o.pruning_radius:
                    w = int(witnesses.add(m.end[i][None])[0])
                    rep.append(-1)
                old = rep[w]
                if old >= 0 and tree.alive[old] and tree.cost[old] <= c_new:
                    continue
                j = ctx.add(tree, m, i)
                if j is None:
                    continue
                if j >= len(active):
                    active = np.concatenate([active, np.ones(len(active), bool)])
                active[j] = True
                rep[w] = j
                if old >= 0 and tree.alive[old]:
                    active[old] = False
                    self._prune(tree, active, old, best)
                if m.in_goal[i] and (best is None or tree.cost[j] < tree.cost[best]):
                    best = j
                    ctx.solutions.append((ctx.termination.elapsed(), float(tree.cost[j])))
                    if threshold > 0 and tree.cost[j] <= threshold:
                        return ControlOutcome(node=best), tree
        return ControlOutcome(node=best, approximate=ctx.best[0]), tree

    @staticmethod
    def _prune(tree: ControlTree, active: np.ndarray, i: int, best: int | None) -> None:
        """Remove inactive leaves from ``i`` upwards (never the best plan's nodes)."""
        while i > 0 and tree.n_children[i] == 0 and not active[i] and i != best:
            p = int(tree.parent[i])
            tree.remove(i)
            i = p
