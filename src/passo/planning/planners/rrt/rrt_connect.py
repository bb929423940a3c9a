"""RRTConnect (Kuffner & LaValle, ICRA 2000): two trees, extend one, connect the other.

The connect step — repeated extensions of the other tree by ``range`` towards the new state
until it is reached or an obstacle stops it — checks its steps in rounds of 1, 2, 4, … steps
per batched call (OMPL checks them one extension at a time); the tree gets one node per valid
``range`` step, as OMPL's would.
"""

from __future__ import annotations

import numpy as np

from passo.planning.planner import Outcome, Planner, PlannerOptions, SolveContext, register_planner
from passo.planning.tree import Tree, join_paths


def connect(ctx: SolveContext, tree: Tree, target: np.ndarray) -> tuple[bool, int]:
    """Grow ``tree`` from its nearest node towards ``target`` by ``range`` steps.

    The steps are checked as motions in rounds of 1, 2, 4, … steps per batched call (each in
    bisection order, so a blocked step is found early); nodes are added up to the first
    invalid step. Returns ``(reached, id of the last node added or the nearest)``.
    """
    near = int(tree.nearest(target[None])[0])
    a = tree.x[near].copy()
    d = float(ctx.space.distance(a, target))
    if d <= 0:
        return True, near
    n = int(np.ceil(d / ctx.range - 1e-12))
    t = np.minimum(np.arange(n + 1) * ctx.range / d, 1.0)
    pts = ctx.space.interpolate(a, target, t)
    last, k, width = near, 0, 1
    while k < n:
        hi = min(n, k + width)
        ok = ctx.validator.motions_valid(pts[k:hi], pts[k + 1 : hi + 1])
        good = int(np.argmin(ok)) if not ok.all() else len(ok)
        for p in pts[k + 1 : k + 1 + good]:
            last = int(tree.add(p[None], np.array([last]))[0])
        if good < len(ok):
            return False, last
        k, width = hi, width * 2
    return True, last


@register_planner
class RRTConnect(Planner):
    """Bidirectional RRT with the greedy connect heuristic (OMPL defaults: range 0.2 × extent)."""

    name = "RRTConnect"
    Options = PlannerOptions

    def _solve(self, ctx: SolveContext) -> Outcome:
        ta, tb = Tree(ctx.space, ctx.start), Tree(ctx.space, ctx.goal)
        a_is_start = True
        v = ctx.validator
        while not ctx.done():
            ctx.iterations += 1
            target = ctx.space.sample_uniform(ctx.rng, 1)[0]
            near = int(ta.nearest(target[None])[0])
            new = ctx.steer(ta.x[near][None], target[None], ctx.range)[0]
            if ctx.space.distance(ta.x[near], new) > 0 and v.motion_valid(ta.x[near], new):
                i = int(ta.add(new[None], np.array([near]))[0])
                reached, j = connect(ctx, tb, new)
                ctx.graph_states = len(ta) + len(tb)
                if reached:
                    pa, pb = ta.path(i), tb.path(j)
                    path = join_paths(pa, pb[:-1]) if a_is_start else join_paths(pb, pa[:-1])
                    return Outcome(path=path)
            ta, tb = tb, ta
            a_is_start = not a_is_start
        ctx.graph_states = len(ta) + len(tb)
        st = ta if a_is_start else tb
        best = int(np.argmin(ctx.goal_distance(st.x)))
        return Outcome(approximate=st.path(best))
