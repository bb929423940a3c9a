"""PRM (Kavraki, Švestka, Latombe & Overmars, IEEE TRA 1996), batched, and PRM*
(Karaman & Frazzoli, IJRR 2011).

Each round samples a batch of states (hundreds per validity call once the roadmap has grown:
the batch doubles from ``first_batch`` (8) up to ``max_batch`` (256)); a third of a batch is drawn near milestones of
low degree (OMPL's roadmap expansion step, which favours poorly connected milestones). New
milestones connect to their ``max_nearest_neighbors`` (OMPL: 10) nearest; PRM skips
candidates already in the same component. ``sampler`` picks OMPL's valid-state sampler
(``uniform``, or ``gaussian`` / ``obstacle_based`` for narrow passages; these replace the
expansion step) (each round checks, for every new milestone, its next
candidate in another component, all in one batched motion check). PRM* connects to
``k = ceil(e (1 + 1/d) ln n)`` neighbours, all of them, and keeps improving the shortest path
until termination or the problem's cost threshold.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from passo.errors import InvalidArgument
from passo.planning.planner import Outcome, Planner, PlannerOptions, SolveContext, register_planner
from passo.planning.planners.prm.roadmap import Roadmap


@dataclass(frozen=True)
class PRMOptions(PlannerOptions):
    """OMPL's PRM default (max nearest neighbours 10) plus the sampling batch size."""

    max_nearest_neighbors: int = 10
    first_batch: int = 8
    max_batch: int = 256
    sampler: str = "uniform"

    def __post_init__(self) -> None:
        super().__post_init__()
        from passo.planning.samplers import SAMPLERS

        if self.sampler not in SAMPLERS:
            from passo.errors import UnknownName

            raise UnknownName("valid-state sampler", self.sampler, SAMPLERS)
        if self.max_nearest_neighbors < 1 or self.max_batch < 1 or self.first_batch < 1:
            raise InvalidArgument("max_nearest_neighbors, first_batch and max_batch must be >= 1")


class _RoadmapPlanner(Planner):
    star = False

    def _neighbor_count(self, n: int, dim: int) -> int:
        o = self.options
        assert isinstance(o, PRMOptions)
        if self.star:
            return int(np.ceil(np.e * (1.0 + 1.0 / dim) * np.log(max(n, 2))))
        return o.max_nearest_neighbors

    def _samples(self, ctx: SolveContext, rm: Roadmap, n: int) -> np.ndarray:
        o = self.options
        assert isinstance(o, PRMOptions)
        if o.sampler != "uniform":
            from passo.planning.samplers import SAMPLERS

            return SAMPLERS[o.sampler](ctx.validator, ctx.rng).sample(n)
        sp = ctx.space
        n_near = n // 3 if len(rm) > 2 else 0
        x = sp.sample_uniform(ctx.rng, n - n_near)
        if n_near:
            w = 1.0 / (1.0 + np.asarray(rm.degree, float))
            pick = ctx.rng.choice(len(rm), size=n_near, p=w / w.sum())
            x = np.concatenate([x, sp.sample_uniform_near(ctx.rng, rm.nodes.states[pick], ctx.range)])
        return x[ctx.validator.states_valid(x)]

    def _connect_new(self, ctx: SolveContext, rm: Roadmap, new: np.ndarray) -> None:
        k = self._neighbor_count(len(rm), ctx.space.dim)
        nb = rm.nodes.k_nearest(rm.nodes.states[new], k + 1)
        cands = [[int(j) for j in row if j != i] for i, row in zip(new, nb)]
        if self.star:
            pairs = [(int(i), j) for i, row in zip(new, cands) for j in row if j < i or j not in new]
            if not pairs:
                return
            a, b = np.asarray(pairs).T
            ok = ctx.validator.motions_valid(rm.nodes.states[a], rm.nodes.states[b])
            for (i, j), good in zip(pairs, ok):
                if good:
                    rm.connect(i, j)
            return
        pos = [0] * len(new)
        while True:
            pairs = []
            for r, i in enumerate(new):
                row = cands[r]
                while pos[r] < len(row) and rm.same_component(int(i), row[pos[r]]):
                    pos[r] += 1
                if pos[r] < len(row):
                    pairs.append((int(i), row[pos[r]]))
                    pos[r] += 1
            if not pairs:
                return
            a, b = np.asarray(pairs).T
            ok = ctx.validator.motions_valid(rm.nodes.states[a], rm.nodes.states[b])
            for (i, j), good in zip(pairs, ok):
                if good and not rm.same_component(i, j):
                    rm.connect(i, j)

    def _solve(self, ctx: SolveContext) -> Outcome:
        o = self.options
        assert isinstance(o, PRMOptions)
        rm = Roadmap(ctx.space)
        s, g = (int(i) for i in rm.add(np.stack([ctx.start, ctx.goal])))
        if ctx.validator.motion_valid(ctx.start, ctx.goal):
            rm.connect(s, g)
        batch = o.first_batch
        best: np.ndarray | None = None
        best_len = np.inf
        if rm.same_component(s, g):
            best, best_len = rm.shortest_path(s, g)
        while not ctx.done():
            if best is not None and (not self.star or best_len <= ctx.problem.cost_threshold):
                break
            ctx.iterations += batch
            x = self._samples(ctx, rm, batch)
            batch = min(2 * batch, o.max_batch)
            if len(x) == 0:
                continue
            new = rm.add(x)
            self._connect_new(ctx, rm, new)
            ctx.graph_states = len(rm)
            if rm.same_component(s, g):
                best, best_len = rm.shortest_path(s, g)
        ctx.graph_states = len(rm)
        ctx.extra["edges"] = float(len(rm.ei))
        if best is not None:
            return Outcome(path=best)
        d = ctx.goal_distance(rm.nodes.states)
        d[~np.asarray([rm.same_component(s, i) for i in range(len(rm))])] = np.inf
        near = int(np.argmin(d))
        path, _ = rm.shortest_path(s, near) if near != s else (np.stack([ctx.start]), 0.0)
        return Outcome(approximate=path)


@register_planner
class PRM(_RoadmapPlanner):
    """Probabilistic roadmap; stops at the first path (OMPL's PRM does the same)."""

    name = "PRM"
    Options = PRMOptions


@register_planner
class PRMstar(_RoadmapPlanner):
    """Asymptotically optimal PRM (k-nearest, k growing with ln n)."""

    name = "PRMstar"
    Options = PRMOptions
    star = True
    optimizing = True
