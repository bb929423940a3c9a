"""EST, expansive space trees (Hsu, Latombe & Motwani, ICRA 1997), as OMPL's current EST.

A motion is selected with probability proportional to ``1 / (1 + n)``, ``n`` the number of tree
states within ``range`` of it (sparse regions expand first); a state within ``range`` of it
(or the goal, with probability ``goal_bias``) is added when the motion to it is valid. The
neighbour counts are updated with one vectorized distance call per new state; ``batch``
selections are expanded per iteration with their motions checked together.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from passo.planning.planner import Outcome, Planner, SolveContext, register_planner
from passo.planning.planners.rrt.rrt import RRTOptions
from passo.planning.tree import Tree


@dataclass(frozen=True)
class ESTOptions(RRTOptions):
    """OMPL's EST defaults: range 0.2 × extent, goal bias 0.05."""

    batch: int = 4


@register_planner
class EST(Planner):
    """Expansive space tree with density-weighted selection."""

    name = "EST"
    Options = ESTOptions

    def _solve(self, ctx: SolveContext) -> Outcome:
        o = self.options
        assert isinstance(o, ESTOptions)
        sp, v = ctx.space, ctx.validator
        tree = Tree(sp, ctx.start)
        counts = np.zeros(1024)
        best_i, best_d = 0, float(ctx.goal_distance(ctx.start)[0])
        while not ctx.done():
            ctx.iterations += o.batch
            n = len(tree)
            cw = np.cumsum(1.0 / (1.0 + counts[:n]))
            sel = np.minimum(np.searchsorted(cw, ctx.rng.random(o.batch) * cw[-1]), n - 1)
            x = sp.sample_uniform_near(ctx.rng, tree.x[sel], ctx.range)
            goal = ctx.rng.random(o.batch) < o.goal_bias
            x[goal] = ctx.goal
            x = ctx.steer(tree.x[sel], x, ctx.range)
            moved = sp.distance(tree.x[sel], x) > 0
            ok = np.zeros(o.batch, bool)
            if moved.any():
                ok[moved] = v.motions_valid(tree.x[sel[moved]], x[moved])
            for s, xi in zip(sel[ok], x[ok]):
                i = int(tree.add(xi[None], np.array([s]))[0])
                if len(counts) <= i:
                    counts = np.concatenate([counts, np.zeros(len(counts))])
                near = sp.distance(tree.x[:i], xi) <= ctx.range
                counts[:i][near] += 1
                counts[i] = near.sum()
                d = float(ctx.goal_distance(xi)[0])
                if d < best_d:
                    best_i, best_d = i, d
            ctx.graph_states = len(tree)
            if best_d <= ctx.goal_tolerance:
                return Outcome(path=tree.path(best_i))
        return Outcome(approximate=tree.path(best_i))
