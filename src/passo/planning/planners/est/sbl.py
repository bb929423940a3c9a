"""SBL, single-query bidirectional lazy planner (Sánchez & Latombe, ISRR 2001), as in OMPL.

Two trees on a projection grid; a tree picks a cell with probability ``1 / |cell|`` (sparsely
covered cells first) and a random motion in it, samples a state within ``range``, and adds it
after checking only the state. When the new state's cell is occupied by the other tree, the
bridge to a random motion there is added and both root paths are checked lazily — from the
roots outwards, 1, 2, 4, … unchecked edges per batched call; an invalid edge is removed with
its subtree.
"""

from __future__ import annotations

import numpy as np

from passo.planning.planner import Outcome, Planner, PlannerOptions, SolveContext, register_planner
from passo.planning.planners.kpiece.bkpiece1 import BidirectionalKPIECE
from passo.planning.planners.kpiece.grid import start_goal_trees
from passo.planning.tree import join_paths


@register_planner
class SBL(Planner):
    """Bidirectional lazy planner on a projection grid (OMPL defaults: range 0.2 × extent)."""

    name = "SBL"
    Options = PlannerOptions

    def _solve(self, ctx: SolveContext) -> Outcome:
        sp, v = ctx.space, ctx.validator
        trees, grids, cells = start_goal_trees(ctx)
        side = 0
        while not ctx.done():
            ctx.iterations += 1
            t, g, other, og = trees[side], grids[side], trees[1 - side], grids[1 - side]
            cov = g.coverage[: len(g)]
            w = np.where(cov > 0, 1.0 / np.maximum(cov, 1.0), 0.0)
            cid = int(ctx.rng.choice(len(g), p=w / w.sum()))
            m = g.motions[cid]
            e = m[int(ctx.rng.integers(len(m)))]
            x = sp.sample_uniform_near(ctx.rng, t.x[e][None], ctx.range)[0]
            if sp.distance(t.x[e], x) <= 0 or not v.states_valid(x[None])[0]:
                side = 1 - side
                continue
            i = int(t.add(x[None], np.array([e]), checked=False)[0])
            cells[side].append(g.add(i, x))
            ctx.graph_states = trees[0].n_alive + trees[1].n_alive
            oc = og.cell_of(x)
            if oc is not None and og.motions[oc]:
                j = og.motions[oc][int(ctx.rng.integers(len(og.motions[oc])))]
                # the bridge i -> j is an unchecked edge of this tree
                b = int(t.add(other.x[j][None], np.array([i]), checked=False)[0])
                cells[side].append(g.add(b, other.x[j]))
                ok_a = BidirectionalKPIECE._validate(ctx, t, g, cells[side], b)
                ok_b = ok_a and BidirectionalKPIECE._validate(ctx, other, og, cells[1 - side], j)
                if ok_a and ok_b:
                    pa, pb = t.path(b), other.path(j)
                    path = join_paths(pa, pb[:-1]) if side == 0 else join_paths(pb, pa[:-1])
                    return Outcome(path=path)
            side = 1 - side
        a = trees[0]
        ids = np.nonzero(a.alive[: len(a)] & BidirectionalKPIECE._sound(a))[0]
        best = int(ids[np.argmin(ctx.goal_distance(a.x[ids]))])
        return Outcome(approximate=a.path(best))
