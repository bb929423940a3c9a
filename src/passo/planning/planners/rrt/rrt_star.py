"""RRT* (Karaman & Frazzoli, IJRR 2011) with OMPL's defaults.

k-nearest rewiring with ``k = ceil(rewire_factor · e · (1 + 1/d) · ln(n + 1))``
(rewire factor 1.1, OMPL's ``use_k_nearest``), and OMPL's ``delay_cc``: neighbours are tried as
parent in order of the cost through them, in small batched calls, until one is valid; the
rewiring candidates that would lower a neighbour's cost are checked in one batched call. It
keeps improving until the termination condition or until the best path length is at most the
problem's ``cost_threshold``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from passo.errors import InvalidArgument
from passo.planning.planner import Outcome, Planner, PlannerOptions, SolveContext, register_planner
from passo.planning.tree import Tree


@dataclass(frozen=True)
class RRTstarOptions(PlannerOptions):
    """OMPL's RRT* defaults: range 0.2 × extent, goal bias 0.05, rewire factor 1.1."""

    rewire_factor: float = 1.1

    def __post_init__(self) -> None:
        super().__post_init__()
        if self.rewire_factor <= 0:
            raise InvalidArgument("rewire factor must be positive")


@register_planner
class RRTstar(Planner):
    """Asymptotically optimal RRT (path length)."""

    name = "RRTstar"
    Options = RRTstarOptions
    optimizing = True

    def _solve(self, ctx: SolveContext) -> Outcome:
        o = self.options
        assert isinstance(o, RRTstarOptions)
        sp, v = ctx.space, ctx.validator
        tree = Tree(sp, ctx.start)
        k_rrg = o.rewire_factor * np.e * (1.0 + 1.0 / sp.dim)
        goal_nodes: list[int] = []
        best_cost = np.inf
        while not ctx.done():
            ctx.iterations += 1
            target = ctx.sample_targets(1, o.goal_bias)
            near = int(tree.nearest(target)[0])
            new = ctx.steer(tree.x[near][None], target, ctx.range)[0]
            if sp.distance(tree.x[near], new) <= 0:
                continue
            if not v.motion_valid(tree.x[near], new):
                continue
            k = int(np.ceil(k_rrg * np.log(len(tree) + 1)))
            nbrs = tree.k_nearest(new[None], k)[0]
            d_nb = sp.distance(tree.x[nbrs], new)
            through = tree.cost[nbrs] + d_nb
            order = np.argsort(through, kind="stable")
            parent = near
            for chunk in np.array_split(order, max(1, len(order) // 4)):
                cand = nbrs[chunk]
                ok = np.ones(len(cand), bool)
                others = cand != near
                if others.any():
                    ok[others] = v.motions_valid(tree.x[cand[others]], np.repeat(new[None], others.sum(), 0))
                if ok.any():
                    parent = int(cand[np.argmax(ok)])
                    break
            i = int(tree.add(new[None], np.array([parent]))[0])
            improve = (tree.cost[i] + d_nb < tree.cost[nbrs]) & (nbrs != parent)
            if improve.any():
                cand = nbrs[improve]
                ok = v.motions_valid(np.repeat(new[None], len(cand), 0), tree.x[cand])
                for j, good in zip(cand, ok):
                    if good and tree.cost[i] + sp.distance(tree.x[i], tree.x[j]) < tree.cost[j]:
                        tree.reparent(int(j), i)
            if ctx.reaches_goal(new[None])[0]:
                goal_nodes.append(i)
            ctx.graph_states = len(tree)
            if goal_nodes:
                best_cost = float(np.min(tree.cost[goal_nodes]))
                if best_cost <= ctx.problem.cost_threshold:
                    break
        ctx.extra["best_cost"] = best_cost
        if goal_nodes:
            g = goal_nodes[int(np.argmin(tree.cost[goal_nodes]))]
            return Outcome(path=tree.path(g))
        best = int(np.argmin(ctx.goal_distance(tree.x)))
        return Outcome(approximate=tree.path(best))
