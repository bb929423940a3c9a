"""Control-based RRT (LaValle & Kuffner, "Randomized kinodynamic planning", IJRR 2001), as
OMPL's ``control::RRT``.

Each iteration draws ``batch`` states (each a goal sample with probability ``goal_bias``),
takes the nearest tree node of each, and extends it by OMPL's directed control sampler (a
random control for a random duration, propagated while valid); a motion of at least the
minimum duration is added. ``batch = 1`` is OMPL's loop; larger batches propagate together
(one MuJoCo rollout) with nearest neighbours up to ``batch - 1`` samples stale.
"""

from __future__ import annotations

from passo.planning.control.planner import (
    ControlContext,
    ControlOutcome,
    ControlPlanner,
    ControlPlannerOptions,
    register_control_planner,
)
from passo.planning.control.tree import ControlTree


@register_control_planner
class ControlRRT(ControlPlanner):
    """RRT in the space of controls."""

    name = "RRT"

    def _solve(self, ctx: ControlContext) -> tuple[ControlOutcome, ControlTree]:  # type: ignore[override]
        o = self.options
        assert isinstance(o, ControlPlannerOptions)
        tree = ctx.new_tree()
        while not ctx.done():
            ctx.iterations += o.batch
            targets = ctx.sample_states(o.batch, o.goal_bias)
            near = tree.nearest(targets)
            m = ctx.sample_to(tree, near, targets)
            for i in range(len(near)):
                j = ctx.add(tree, m, i)
                if j is not None and m.in_goal[i]:
                    return ControlOutcome(node=j), tree
        return ControlOutcome(approximate=ctx.best[0]), tree
