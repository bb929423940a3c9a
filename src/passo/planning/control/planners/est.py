"""Control-based EST (Hsu, Kindel, Latombe & Rock, "Randomized kinodynamic motion planning
with moving obstacles", IJRR 2002), as OMPL's ``control::EST``.

Motions live in the cells of the space's default projection; a cell is chosen with probability
proportional to ``1 / (1 + motions in it)`` (sparse cells first), a motion of it at random, a
state within ``range`` of it (or a goal sample, with probability ``goal_bias``) is the target of
the directed control sampler, and the motion is added when it lasts the minimum duration.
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


class CellIndex:
    """Tree nodes binned by the cells of the default projection (OMPL's Grid of motions)."""

    def __init__(self, ctx: ControlContext) -> None:
        self.space = ctx.space
        self.sizes = ctx.space.projection_cell_sizes()
        self.index: dict[tuple[int, ...], int] = {}
        self.members: list[list[int]] = []

    def key(self, x: np.ndarray) -> tuple[int, ...]:
        return tuple(np.floor(self.space.project(x) / self.sizes).astype(int).tolist())

    def add(self, node: int, x: np.ndarray) -> int:
        k = self.key(x)
        c = self.index.get(k)
        if c is None:
            c = self.index[k] = len(self.members)
            self.members.append([])
        self.members[c].append(node)
        return c


@register_control_planner
class ControlEST(ControlPlanner):
    """Expansive space tree in the space of controls."""

    name = "EST"

    def _solve(self, ctx: ControlContext) -> tuple[ControlOutcome, ControlTree]:  # type: ignore[override]
        o = self.options
        assert isinstance(o, ControlPlannerOptions)
        tree = ctx.new_tree()
        cells = CellIndex(ctx)
        cells.add(0, ctx.problem.start)
        while not ctx.done():
            ctx.iterations += o.batch
            w = 1.0 / (1.0 + np.array([len(m) for m in cells.members], float))
            pick = np.asarray(ctx.rng.choice(len(w), size=o.batch, p=w / w.sum()))
            sel = np.array([cells.members[c][int(ctx.rng.integers(len(cells.members[c])))]
                            for c in pick])
            targets = ctx.space.sample_uniform_near(ctx.rng, tree.x[sel], ctx.range)
            goal = np.asarray(ctx.rng.random(o.batch) < o.goal_bias)
            if goal.any():
                targets[goal] = ctx.goal.sample(ctx.rng, int(goal.sum()))
            m = ctx.sample_to(tree, sel, targets)
            for i in range(len(sel)):
                j = ctx.add(tree, m, i)
                if j is None:
                    continue
                cells.add(j, m.end[i])
                if m.in_goal[i]:
                    ctx.extra["cells"] = float(len(cells.members))
                    return ControlOutcome(node=j), tree
        ctx.extra["cells"] = float(len(cells.members))
        return ControlOutcome(approximate=ctx.best[0]), tree
