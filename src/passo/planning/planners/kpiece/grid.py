"""The projection grid of KPIECE (Şucan & Kavraki, WAFR 2008) and SBL, cells in numpy arrays.

States are projected (the space's default projection) and binned into cells of
``projection_cell_sizes()``. A cell is *interior* when all its ``2k`` axis neighbours exist,
*exterior* otherwise. A cell's importance is OMPL's
``score / ((neighbours + 1) · coverage · selections)``; a new cell starts with score
``(1 + ln iteration) / (1 + distance to goal)``. The choice of a cell runs every iteration
and is compiled with numba (:func:`_select_cell`: one pass instead of a dozen numpy calls).
"""

from __future__ import annotations

from typing import Any

import numba as nb
import numpy as np

from passo.planning.spaces.base import StateSpace


@nb.njit(cache=True)
def _select_cell(score: np.ndarray, coverage: np.ndarray, selections: np.ndarray,
                 neighbors: np.ndarray, n: int, full: int, u: float, border: float) -> int:
    """:meth:`ProjectionGrid.select_cell`'s choice in one pass over the cells (compiled: the
    grid planners call it every iteration, where a dozen numpy calls on small arrays cost
    more than the choice): the first cell of highest importance among the exterior cells
    (fewer than ``full`` neighbours) when ``u < max(border, exterior share)``, else among the
    interior ones (either pool when the other is empty); cells without coverage never."""
    best_e, best_i = -1, -1
    imp_e, imp_i = -np.inf, -np.inf
    n_e, n_i = 0, 0
    for c in range(n):
        if coverage[c] <= 0:
            continue
        imp = score[c] / ((neighbors[c] + 1.0) * max(coverage[c], 1e-12) * selections[c])
        if neighbors[c] >= full:
            n_i += 1
            if imp > imp_i:
                imp_i, best_i = imp, c
        else:
            n_e += 1
            if imp > imp_e:
                imp_e, best_e = imp, c
    use_ext = u < max(border, n_e / max(1, n_e + n_i))
    if (use_ext and n_e > 0) or n_i == 0:
        return best_e if best_e >= 0 else 0
    return best_i


class ProjectionGrid:
    """Cells of projected states, each holding node ids of one tree."""

    def __init__(self, space: StateSpace) -> None:
        self.space = space
        self.sizes = space.projection_cell_sizes()
        self.k = len(self.sizes)
        self.index: dict[tuple[int, ...], int] = {}
        self.coords: list[tuple[int, ...]] = []
        self.motions: list[list[int]] = []
        cap = 64
        self.score = np.zeros(cap)
        self.coverage = np.zeros(cap)
        self.selections = np.ones(cap)
        self.neighbors = np.zeros(cap)
        self.iteration = 1
        _select_cell(self.score, self.coverage, self.selections, self.neighbors, 0, 2, 0.0, 0.0)

    def __len__(self) -> int:
        return len(self.coords)

    def coord(self, x: np.ndarray) -> tuple[int, ...]:
        """The cell coordinate of one state."""
        return tuple(np.floor(self.space.project(x) / self.sizes).astype(int).tolist())

    def _grow(self) -> None:
        n = len(self.coords)
        if n >= len(self.score):
            for name in ("score", "coverage", "selections", "neighbors"):
                old = getattr(self, name)
                new = np.zeros(2 * len(old)) if name != "selections" else np.ones(2 * len(old))
                new[: len(old)] = old
                setattr(self, name, new)

    def add(self, node: int, x: np.ndarray, goal_dist: float = 0.0) -> int:
        """Put ``node`` (state ``x``) into its cell; return the cell id."""
        c = self.coord(x)
        cid = self.index.get(c)
        if cid is None:
            self._grow()
            cid = len(self.coords)
            self.index[c] = cid
            self.coords.append(c)
            self.motions.append([])
            self.score[cid] = (1.0 + np.log(self.iteration)) / (1.0 + goal_dist)
            self.selections[cid] = 1.0
            nb = 0
            for axis in range(self.k):
                for step in (-1, 1):
                    cc = list(c)
                    cc[axis] += step
                    other = self.index.get(tuple(cc))
                    if other is not None:
                        nb += 1
                        self.neighbors[other] += 1
            self.neighbors[cid] = nb
        self.motions[cid].append(node)
        self.coverage[cid] += 1.0
        return cid

    def remove(self, node: int, cid: int) -> None:
        """Take ``node`` out of cell ``cid`` (an empty cell is never selected)."""
        m = self.motions[cid]
        if node in m:
            m.remove(node)
            self.coverage[cid] -= 1.0

    def importance(self) -> np.ndarray:
        n = len(self.coords)
        cov = self.coverage[:n]
        imp = self.score[:n] / ((self.neighbors[:n] + 1.0) * np.maximum(cov, 1e-12) * self.selections[:n])
        imp[cov <= 0] = -np.inf
        return imp

    def select_cell(self, rng: np.random.Generator, border_fraction: float) -> int:
        """The most important exterior cell with probability ``max(border, exterior share)``,
        else the most important interior one; counts the selection."""
        n = len(self.coords)
        cid = int(_select_cell(self.score, self.coverage, self.selections, self.neighbors, n,
                               2 * self.k, rng.random(), border_fraction))
        if self.score[cid] < 1e-300:
            self.score[:n] *= 1e100
        self.selections[cid] += 1.0
        return cid

    def select_motion(self, rng: np.random.Generator, cid: int) -> int:
        """A node of cell ``cid``, half-normal biased towards the newest (OMPL's halfNormalInt)."""
        m = self.motions[cid]
        n = len(m)
        v = abs(rng.normal(0.0, n / 3.0))
        j = n - 1 - int(v) if v < n else int(rng.integers(n))
        return m[j]

    def cell_of(self, x: np.ndarray) -> int | None:
        """The cell id holding state ``x``'s coordinate, or ``None``."""
        return self.index.get(self.coord(x))


def start_goal_trees(ctx: Any) -> tuple[list[Any], list[ProjectionGrid], list[list[int]]]:
    """The two trees of the bidirectional grid planners (from the start, from the goal), their
    grids and the cell id of every node (``cells[side][node]``)."""
    from passo.planning.tree import Tree

    sp = ctx.space
    trees = [Tree(sp, ctx.start), Tree(sp, ctx.goal)]
    grids = [ProjectionGrid(sp), ProjectionGrid(sp)]
    cells = [[grids[0].add(0, ctx.start)], [grids[1].add(0, ctx.goal)]]
    return trees, grids, cells
