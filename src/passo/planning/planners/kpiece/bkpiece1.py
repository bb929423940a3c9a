"""BKPIECE1: bidirectional KPIECE (OMPL; Şucan & Kavraki, WAFR 2008).

Two trees, from the start and from the goal, take turns. The chosen tree extends as KPIECE1
does (partial motions kept above ``min_valid_path_fraction``, OMPL's 0.5 here); a new state
whose projection cell is also occupied by the other tree is connected to a random motion of
that cell by one batched motion check.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from passo.planning.planner import Outcome, Planner, SolveContext, register_planner
from passo.planning.planners.kpiece.grid import ProjectionGrid, start_goal_trees
from passo.planning.planners.kpiece.kpiece1 import KPIECEOptions
from passo.planning.tree import Tree, check_chain, join_paths


@dataclass(frozen=True)
class BKPIECEOptions(KPIECEOptions):
    """OMPL's BKPIECE1/LBKPIECE1 defaults (min valid path fraction 0.5)."""

    min_valid_path_fraction: float = 0.5


class BidirectionalKPIECE(Planner):
    """Shared loop of BKPIECE1 and LBKPIECE1; ``lazy`` defers edge checks to connections."""

    lazy = False
    Options = BKPIECEOptions

    def _solve(self, ctx: SolveContext) -> Outcome:
        o = self.options
        assert isinstance(o, KPIECEOptions)
        sp, v = ctx.space, ctx.validator
        trees, grids, cells = start_goal_trees(ctx)
        side = 0
        while not ctx.done():
            ctx.iterations += 1
            t, g, _other, og = trees[side], grids[side], trees[1 - side], grids[1 - side]
            g.iteration += 1
            cid = g.select_cell(ctx.rng, o.border_fraction)
            e = g.select_motion(ctx.rng, cid)
            x = sp.sample_uniform_near(ctx.rng, t.x[e][None], ctx.range)[0]
            if sp.distance(t.x[e], x) <= 0:
                continue
            if self.lazy:
                keep = bool(v.states_valid(x[None])[0])
            else:
                valid, last, frac = v.last_valid(t.x[e], x)
                keep = valid or frac > o.min_valid_path_fraction
                if keep and not valid:
                    x = last
            if not keep:
                g.score[cid] *= o.failed_expansion_score_factor
                side = 1 - side
                continue
            i = int(t.add(x[None], np.array([e]), checked=not self.lazy)[0])
            cells[side].append(g.add(i, x))
            ctx.graph_states = trees[0].n_alive + trees[1].n_alive
            oc = og.cell_of(x)
            if oc is not None and og.motions[oc]:
                j = og.motions[oc][int(ctx.rng.integers(len(og.motions[oc])))]
                path = self._connect(ctx, side, i, j, trees, grids, cells)
                if path is not None:
                    return Outcome(path=path)
            side = 1 - side
        a = trees[0]
        ids = np.nonzero(a.alive[: len(a)] & self._sound(a))[0]
        best = int(ids[np.argmin(ctx.goal_distance(a.x[ids]))])
        return Outcome(approximate=a.path(best))

    @staticmethod
    def _sound(tree: Tree) -> np.ndarray:
        n = len(tree)
        ok = np.zeros(n, bool)
        ok[0] = True
        for k in range(1, n):
            p = tree.parent[k]
            ok[k] = tree.alive[k] and tree.checked[k] and ok[p]
        return ok

    def _connect(
        self,
        ctx: SolveContext,
        side: int,
        i: int,
        j: int,
        trees: list[Tree],
        grids: list[ProjectionGrid],
        cells: list[list[int]],
    ) -> np.ndarray | None:
        t, other = trees[side], trees[1 - side]
        if not ctx.validator.motion_valid(t.x[i], other.x[j]):
            return None
        if self.lazy:
            for s, node in ((side, i), (1 - side, j)):
                if not self._validate(ctx, trees[s], grids[s], cells[s], node):
                    return None
        pa, pb = t.path(i), other.path(j)
        return join_paths(pa, pb) if side == 0 else join_paths(pb, pa)

    @staticmethod
    def _validate(
        ctx: SolveContext, tree: Tree, grid: ProjectionGrid, cells: list[int], node: int
    ) -> bool:
        bad = check_chain(ctx.validator, tree, tree.unchecked_edges(tree.path_ids(node)))
        for k in bad:
            if tree.alive[k]:
                for r in tree.remove_subtree(k):
                    grid.remove(r, cells[r])
        return not bad


@register_planner
class BKPIECE1(BidirectionalKPIECE):
    """Bidirectional KPIECE with full motion checks while growing."""

    name = "BKPIECE1"
