"""PDST, path-directed subdivision trees (Ladd & Kavraki, "Fast tree-based exploration of
state space for robots with dynamics", WAFR 2004), as OMPL's ``control::PDST``.

The projection of the state space is cut by a binary space partition (a cell splits at its
middle along its next axis). Each motion (tree edge) belongs to the cell of its end state and
has a priority ``2^(selections + depth of its cell)`` — halving a cell doubles the priority of
what lies in it, as the volume term of the paper does, and each selection doubles it again, as
OMPL's ``updatePriority``. Each iteration takes the motion of lowest priority (the oldest among
equals), starts from a random one of its propagated states (the motion is split there, so the
tree stays a tree), applies a random control for a random duration — or, with probability
``goal_bias``, the directed control sampler towards a goal sample — and subdivides the cell of
the selected motion.
"""

from __future__ import annotations

import numpy as np

from passo.planning.control.planner import (
    ControlContext,
    ControlOutcome,
    ControlPlanner,
    ControlPlannerOptions,
    register_control_planner,
)
from passo.planning.control.tree import ControlTree


class Subdivision:
    """The binary space partition of the projection; leaves hold motions (node ids)."""

    def __init__(self, lo: np.ndarray, hi: np.ndarray) -> None:
        self.lo, self.hi = [lo.copy()], [hi.copy()]
        self.depth = [0]
        self.children: list[tuple[int, int] | None] = [None]
        self.axis: list[int] = [0]
        self.mid: list[float] = [0.0]
        self.members: list[list[int]] = [[]]
        self.k = len(lo)

    @property
    def n_leaves(self) -> int:
        return sum(c is None for c in self.children)

    def locate(self, p: np.ndarray) -> int:
        """The leaf holding projected point ``p`` (points outside go to the nearest side)."""
        c = 0
        while (ch := self.children[c]) is not None:
            c = ch[0] if p[self.axis[c]] < self.mid[c] else ch[1]
        return c

    def split(self, c: int) -> list[int]:
        """Halve leaf ``c`` along axis ``depth mod k``; return the motions it held."""
        ax = self.depth[c] % self.k
        mid = 0.5 * (self.lo[c][ax] + self.hi[c][ax])
        self.axis[c], self.mid[c] = ax, mid
        kids = []
        for lo_v, hi_v in ((self.lo[c][ax], mid), (mid, self.hi[c][ax])):
            lo, hi = self.lo[c].copy(), self.hi[c].copy()
            lo[ax], hi[ax] = lo_v, hi_v
            self.lo.append(lo)
            self.hi.append(hi)
            self.depth.append(self.depth[c] + 1)
            self.children.append(None)
            self.axis.append(0)
            self.mid.append(0.0)
            self.members.append([])
            kids.append(len(self.depth) - 1)
        self.children[c] = (kids[0], kids[1])
        moved, self.members[c] = self.members[c], []
        return moved


@register_control_planner
class PDST(ControlPlanner):
    """Path-directed subdivision tree."""

    name = "PDST"

    def _solve(self, ctx: ControlContext) -> tuple[ControlOutcome, ControlTree]:  # type: ignore[override]
        o = self.options
        assert isinstance(o, ControlPlannerOptions)
        sp = ctx.space
        tree = ctx.new_tree()
        p = sp.project(sp.sample_uniform(np.random.default_rng(0), 2000))
        pad = 1e-6 + 0.01 * (p.max(axis=0) - p.min(axis=0))
        self.bsp = bsp = Subdivision(p.min(axis=0) - pad, p.max(axis=0) + pad)
        self.cell = np.zeros(256, int)
        self.expo = np.zeros(256)
        self.tree = tree
        self._place(0)
        while not ctx.done():
            n = len(tree)
            e = self.expo[:n] + np.asarray(bsp.depth)[self.cell[:n]]
            sel = np.argsort(e, kind="stable")[: o.batch]
            self.expo[sel] += 1.0
            starts = np.array([self._split_at(ctx, int(s)) for s in sel])
            ctx.iterations += len(starts)
            targets = ctx.sample_states(len(starts), 1.0)
            directed = ctx.rng.random(len(starts)) < o.goal_bias
            m = ctx.sample_to(tree, starts, np.where(directed[:, None], targets, tree.x[starts]))
            for i in range(len(starts)):
                j = ctx.add(tree, m, i)
                if j is None:
                    continue
                self._place(j)
                if m.in_goal[i]:
                    ctx.extra["cells"] = float(bsp.n_leaves)
                    return ControlOutcome(node=j), tree
            for c in sorted({int(self.cell[s]) for s in sel}):
                if bsp.children[c] is None:
                    for j in bsp.split(c):
                        self._place(j)
        ctx.extra["cells"] = float(bsp.n_leaves)
        return ControlOutcome(approximate=ctx.best[0]), tree

    def _place(self, j: int) -> None:
        """Put node ``j``'s motion in the leaf of its end state."""
        if j >= len(self.cell):
            self.cell = np.concatenate([self.cell, np.zeros(len(self.cell), int)])
            self.expo = np.concatenate([self.expo, np.zeros(len(self.expo))])
        c = self.bsp.locate(self.tree.space.project(self.tree.x[j]))
        self.bsp.members[c].append(j)
        self.cell[j] = c

    def _split_at(self, ctx: ControlContext, s: int) -> int:
        """A random propagated state of motion ``s`` as a node: ``s`` itself (its end), or a
        new node inserted between ``s`` and its parent (the motion split in two)."""
        tree = self.tree
        steps = int(tree.steps[s])
        if tree.parent[s] < 0 or steps <= 1:
            return s
        k = int(ctx.rng.integers(1, steps + 1))
        if k == steps:
            return s
        seg = tree.segment[s]
        parent = int(tree.parent[s])
        j = tree.add(seg[k - 1], parent, tree.control[s], k, seg[:k])
        tree.n_children[parent] -= 1  # s moves below j
        tree.parent[s] = j
        tree.n_children[j] += 1
        tree.steps[s] = steps - k
        tree.segment[s] = seg[k:]
        tree.cost[j] = tree.cost[parent] + k * tree.dt
        self._place(j)
        self.expo[j] = self.expo[s]
        return j
