"""Control-based KPIECE1 (Şucan & Kavraki, "Kinodynamic motion planning by interior-exterior
cell exploration", WAFR 2008), as OMPL's ``control::KPIECE1``.

Motions live in the cells of the default projection (the geometric KPIECE's
:class:`~passo.planning.planners.kpiece.grid.ProjectionGrid`). Each expansion picks the most
important cell (exterior with probability ``border_fraction``, 0.8), a motion in it (half-normal
towards the newest) — or, with probability ``goal_bias``, one of the ``max_close_samples``
motions nearest the goal — and applies a random control for a random duration. Every
propagated state that enters a cell of its own is added as a motion (OMPL splits a propagation
at cell boundaries the same way); the cell's score is multiplied by ``good_score_factor`` (0.9)
when the expansion reached new cells or came nearer the goal, by ``bad_score_factor`` (0.45)
otherwise.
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
from passo.planning.planners.kpiece.grid import ProjectionGrid


@dataclass(frozen=True)
class ControlKPIECEOptions(ControlPlannerOptions):
    """OMPL's control KPIECE1 defaults."""

    border_fraction: float = 0.8
    good_score_factor: float = 0.9
    bad_score_factor: float = 0.45
    max_close_samples: int = 30

    def __post_init__(self) -> None:
        super().__post_init__()
        for n in ("border_fraction", "good_score_factor", "bad_score_factor"):
            v = getattr(self, n)
            if not 0.0 <= v <= 1.0:
                raise InvalidArgument(f"{n} must be in [0, 1], got {v}")
        if self.max_close_samples < 1:
            raise InvalidArgument(f"max_close_samples must be >= 1, got {self.max_close_samples}")


@register_control_planner
class ControlKPIECE1(ControlPlanner):
    """KPIECE in the space of controls."""

    name = "KPIECE1"
    Options = ControlKPIECEOptions

    def _solve(self, ctx: ControlContext) -> tuple[ControlOutcome, ControlTree]:  # type: ignore[override]
        o = self.options
        assert isinstance(o, ControlKPIECEOptions)
        tree = ctx.new_tree()
        grid = ProjectionGrid(ctx.space)
        grid.add(0, ctx.problem.start, ctx.best[1])
        dist = [ctx.best[1]]
        while not ctx.done():
            ctx.iterations += o.batch
            grid.iteration += 1
            cells, sel = np.zeros(o.batch, int), np.zeros(o.batch, int)
            for b in range(o.batch):
                if ctx.rng.random() < o.goal_bias:
                    close = np.argsort(dist)[: o.max_close_samples]
                    sel[b] = int(close[int(ctx.rng.integers(len(close)))])
                    cells[b] = -1
                else:
                    cells[b] = grid.select_cell(ctx.rng, o.border_fraction)
                    sel[b] = grid.select_motion(ctx.rng, int(cells[b]))
            m = ctx.sample_to(tree, sel, None)
            for i in range(len(sel)):
                n_cells, d0 = len(grid), min(dist)
                j = self._add_split(ctx, tree, grid, dist, m, i)
                if j is not None and m.in_goal[i]:
                    ctx.extra["cells"] = float(len(grid))
                    return ControlOutcome(node=j), tree
                progress = j is not None and (len(grid) > n_cells or min(dist) < d0)
                if cells[i] >= 0:
                    grid.score[cells[i]] *= o.good_score_factor if progress else o.bad_score_factor
        ctx.extra["cells"] = float(len(grid))
        return ControlOutcome(approximate=ctx.best[0]), tree

    @staticmethod
    def _add_split(ctx: ControlContext, tree: ControlTree, grid: ProjectionGrid,
                   dist: list[float], m: object, i: int) -> int | None:
        """Add motion ``i``, split where its states change cell (OMPL's control KPIECE1 keeps
        one motion per cell crossed): a node at the last state of each run of states in one
        cell, each in its cell. Returns the last node, or ``None`` (too short)."""
        from passo.planning.control.planner import Motions

        assert isinstance(m, Motions)
        steps = int(m.steps[i])
        if steps < ctx.problem.min_steps and not (m.in_goal[i] and steps >= 1):
            return None
        seg = m.segment(i)
        keys = [grid.coord(s) for s in seg]
        cuts = [k for k in range(steps - 1) if keys[k] != keys[k + 1]] + [steps - 1]
        parent, prev = int(m.parent[i]), -1
        for k in cuts:
            j = tree.add(seg[k], parent, m.control[i], k - prev, seg[prev + 1 : k + 1])
            d = 0.0 if (k == steps - 1 and m.in_goal[i]) else float(ctx.goal.distance(seg[k])[0])
            grid.add(j, seg[k], d)
            dist.append(d)
            if d < ctx.best[1]:
                ctx.best = (j, d)
            parent, prev = j, k
        return parent
