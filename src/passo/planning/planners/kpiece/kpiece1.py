"""KPIECE1 (Şucan & Kavraki, "Kinodynamic motion planning by interior-exterior cell
exploration", WAFR 2008), geometric version as in OMPL.

Each iteration picks the most important cell (exterior with probability 0.9), a motion in it
(half-normal towards the newest), samples a state within ``range`` of it (or the goal, with
probability ``goal_bias``), and checks the motion up to its first invalid state in batched
chunks; the part before it is kept if it is at least ``min_valid_path_fraction`` of the
motion, else the cell's score is multiplied by ``failed_expansion_score_factor``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from passo.errors import InvalidArgument
from passo.planning.planner import Outcome, Planner, PlannerOptions, SolveContext, register_planner
from passo.planning.planners.kpiece.grid import ProjectionGrid
from passo.planning.tree import Tree


@dataclass(frozen=True)
class KPIECEOptions(PlannerOptions):
    """OMPL's KPIECE1 defaults."""

    border_fraction: float = 0.9
    failed_expansion_score_factor: float = 0.5
    min_valid_path_fraction: float = 0.2

    def __post_init__(self) -> None:
        super().__post_init__()
        for name in ("border_fraction", "failed_expansion_score_factor", "min_valid_path_fraction"):
            v = getattr(self, name)
            if not 0.0 <= v <= 1.0:
                raise InvalidArgument(f"{name} must be in [0, 1], got {v}")


@register_planner
class KPIECE1(Planner):
    """Single-tree KPIECE on the space's default projection."""

    name = "KPIECE1"
    Options = KPIECEOptions

    def _solve(self, ctx: SolveContext) -> Outcome:
        o = self.options
        assert isinstance(o, KPIECEOptions)
        sp, v = ctx.space, ctx.validator
        tree = Tree(sp, ctx.start)
        grid = ProjectionGrid(sp)
        grid.add(0, ctx.start, float(ctx.goal_distance(ctx.start)[0]))
        best_i, best_d = 0, float(ctx.goal_distance(ctx.start)[0])
        while not ctx.done():
            ctx.iterations += 1
            grid.iteration += 1
            cid = grid.select_cell(ctx.rng, o.border_fraction)
            e = grid.select_motion(ctx.rng, cid)
            if ctx.rng.random() < o.goal_bias:
                x = ctx.goal.copy()
            else:
                x = sp.sample_uniform_near(ctx.rng, tree.x[e][None], ctx.range)[0]
            if sp.distance(tree.x[e], x) <= 0:
                continue
            valid, last, frac = v.last_valid(tree.x[e], x)
            if valid or frac > o.min_valid_path_fraction:
                if not valid:
                    x = last
                i = int(tree.add(x[None], np.array([e]))[0])
                d = float(ctx.goal_distance(x)[0])
                grid.add(i, x, d)
                if d < best_d:
                    best_i, best_d = i, d
                if d <= ctx.goal_tolerance:
                    ctx.graph_states = len(tree)
                    ctx.extra["cells"] = float(len(grid))
                    return Outcome(path=tree.path(i))
            else:
                grid.score[cid] *= o.failed_expansion_score_factor
        ctx.graph_states = len(tree)
        ctx.extra["cells"] = float(len(grid))
        return Outcome(approximate=tree.path(best_i))
