"""LazyRRT (OMPL's; after Bohlin & Kavraki's lazy evaluation, ICRA 2000).

The tree grows without any validity check. When a node reaches the goal, the unchecked edges
of its root path are validated from the root outwards, 1, 2, 4, … edges per batched call
(OMPL checks them one by one), and an invalid edge is removed with the subtree below it; the search goes
on until a root-to-goal chain is valid.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from passo.planning.planner import Outcome, Planner, SolveContext, register_planner
from passo.planning.planners.rrt.rrt import RRTOptions
from passo.planning.tree import Tree, check_chain


@dataclass(frozen=True)
class LazyRRTOptions(RRTOptions):
    """OMPL's LazyRRT defaults: range 0.2 × extent, goal bias 0.05."""


def validate_chain(ctx: SolveContext, tree: Tree, ids: list[int]) -> bool:
    """Check the unchecked edges along ``ids``; remove the invalid ones' subtrees."""
    bad = check_chain(ctx.validator, tree, tree.unchecked_edges(ids))
    for i in bad:
        if tree.alive[i]:
            tree.remove_subtree(i)
    return not bad


@register_planner
class LazyRRT(Planner):
    """RRT that checks edges only on a candidate solution path."""

    name = "LazyRRT"
    Options = LazyRRTOptions

    def _solve(self, ctx: SolveContext) -> Outcome:
        o = self.options
        assert isinstance(o, RRTOptions)
        tree = Tree(ctx.space, ctx.start)
        while not ctx.done():
            ctx.iterations += o.batch
            targets = ctx.sample_targets(o.batch, o.goal_bias)
            near = tree.nearest(targets)
            new = ctx.steer(tree.x[near], targets, ctx.range)
            moved = ctx.space.distance(tree.x[near], new) > 0
            if not moved.any():
                continue
            idx = tree.add(new[moved], near[moved], checked=False)
            ctx.graph_states = tree.n_alive
            hit = idx[ctx.reaches_goal(new[moved])]
            for g in hit:
                if tree.alive[g]:
                    chain = tree.path_ids(int(g))
                    if validate_chain(ctx, tree, chain):
                        return Outcome(path=tree.x[chain].copy())
        # nodes whose whole root path is checked (parents always have smaller ids here)
        n = len(tree)
        sound = np.zeros(n, bool)
        sound[0] = True
        for i in range(1, n):
            sound[i] = tree.alive[i] and tree.checked[i] and sound[tree.parent[i]]
        ids = np.nonzero(sound)[0]
        best = int(ids[np.argmin(ctx.goal_distance(tree.x[ids]))])
        return Outcome(approximate=tree.path(best))
