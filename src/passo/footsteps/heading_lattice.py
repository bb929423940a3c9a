"""A heading-aware bound: linear potentials plus a Dijkstra over the (heading bin, side) lattice.

The stance-centre bounds give every heading of a cell about the same ``h``, so A* at ε = 1
expands a wide plateau of headings (about 25 of the 128 heading/side states of every cell it
reaches on the built-in room). This bound charges a foot for facing away from a direction of
travel ``u`` (a unit vector), exactly and provably:

* **Potential.** ``φ_u(s) = α_u·u·(m_s - m*)``, ``m_s`` the stance centre of state ``s``, ``m*``
  a reference point (the target's stance centres' centroid), ``α_u`` the step table's exact
  ``min c / (-u·Δm)`` over the steps that advance along ``u`` — at least the stance factor
  ``α = min c / |Δm|`` (:func:`~passo.footsteps.heuristics.stance_factor`), and 1–4 % above it
  for passo-mini, whose rounded steps are less efficient in some directions. Every step has
  ``c ≥ α_u·(-u·Δm) = φ_u(s) - φ_u(s')``, so the **reduced cost** ``c' = c - φ_u(s) + φ_u(s') =
  c + α_u·u·Δm`` is ``≥ 0``, and it depends only on the step and on the stance's heading bin
  and side — not on the position, because ``φ_u`` is linear.
* **Relaxation.** Dropping the position (and the sole check) leaves a graph over the ``2B``
  pairs ``(bin, side)`` with those exact reduced costs (a homomorphic abstraction: every edge of
  the lattice maps to an edge of the same reduced cost). Its sources are the states that link to
  the search target, with value ``L₀(b, side) = min (c_link - φ_u(s))`` over the link states of
  that class; a Dijkstra from them gives ``L_u(b, side)``.
* **Bound.** ``h_u(s) = φ_u(s) + L_u(b_s, side_s)``. Along any path ``s → … → s_k → target``,
  the cost telescopes to ``φ_u(s) + Σ c' + (c_link - φ_u(s_k)) ≥ φ_u(s) + L_u(s)``: admissible;
  and ``L_u(a) ≤ c' + L_u(a')`` gives ``h_u(s) ≤ c + h_u(s')`` and ``h_u ≤ c_link`` on the link
  edges: **consistent** exactly. The maximum over a fan of directions ``u_j`` (and with the
  other bounds) stays admissible and consistent.

Where the route runs along ``u``, walking forward has ``c' ≈ 0`` (``α`` is attained by straight
steps) while a foot facing away pays its turning steps in ``c'``: the plateau of headings
gets lifted. Wall-blind on its own, so it is combined (max) with ``"stance_path"``. Written by
hand: a 2B-node Dijkstra over the planner's own step table (numba, microseconds).
"""

from __future__ import annotations

import math
from typing import Any

import numba
import numpy as np
from numpy.typing import NDArray

from passo.footsteps.heuristics import stance_offsets


def relaxed_edges(table: Any, forward: bool, w: float) -> tuple[NDArray[Any], ...]:
    """Edges of the (bin, side) relaxation in search direction: ``(src, dst, Δm_x, Δm_y, c)``.

    Node ``2b + side``; a state of ``side`` in bin ``b`` steps (forward search) or is reached
    from (backward search) a state of the other side, as in :meth:`FootstepGraph.expand`.
    """
    src, dst, _dix, _diy, dmx, dmy, cost = table_edges(table, forward, w)
    return src, dst, dmx, dmy, cost


def table_edges(table: Any, forward: bool, w: float) -> tuple[NDArray[Any], ...]:
    """Every step of the table in search direction, per (bin, side) class:
    ``(src, dst, Δi_x, Δi_y, Δm_x, Δm_y, c)`` (classes ``2b + side``, lattice-cell offsets,
    the stance centre's move for offset ``w``, the cost)."""
    lat = table.lattice
    B, cs, step = lat.bins, lat.cell_size, lat.angle_step
    groups = table.forward if forward else table.backward
    out: list[list[NDArray[Any]]] = [[] for _ in range(7)]
    for b in range(B):
        for side in (0, 1):
            new_side = 1 - side
            dix, diy, nb, c, _ = groups[2 * b + (new_side if forward else side)]
            if not len(c):
                continue
            ox0, oy0 = stance_offsets(np.array(b * step), np.array(side), w)
            ox1, oy1 = stance_offsets(nb * step, np.full(len(nb), new_side), w)
            for k, v in enumerate((np.full(len(c), 2 * b + side), 2 * nb + new_side, dix, diy,
                                   dix * cs + ox1 - ox0, diy * cs + oy1 - oy0, c)):
                out[k].append(np.asarray(v))
    cat = [np.concatenate(v) for v in out]
    return (cat[0].astype(np.int64), cat[1].astype(np.int64), cat[2].astype(np.int64), cat[3].astype(np.int64),
            cat[4].astype(np.float64), cat[5].astype(np.float64), cat[6].astype(np.float64))


@numba.njit(cache=True)
def _dijkstra_dense(n, src, dst, w, dist):
    """Dijkstra on ``n`` nodes from the initial values ``dist`` (any sign; ``w ≥ 0``), O(n²)."""
    start = np.zeros(n + 1, dtype=np.int64)
    for e in range(len(src)):
        start[src[e] + 1] += 1
    for i in range(n):
        start[i + 1] += start[i]
    order = np.argsort(src, kind="mergesort")
    done = np.zeros(n, dtype=np.bool_)
    for _ in range(n):
        u = -1
        best = math.inf
        for i in range(n):
            if not done[i] and dist[i] < best:
                best = dist[i]
                u = i
        if u < 0:
            return
        done[u] = True
        for k in range(start[u], start[u + 1]):
            e = order[k]
            v = dst[e]
            if dist[u] + w[e] < dist[v]:
                dist[v] = dist[u] + w[e]


class HeadingLattice:
    """The bounds ``h_u`` for a fan of directions (see the module docstring).

    Args:
        edges: :func:`relaxed_edges` of the planner's table, in search direction.
        alpha: The stance factor ``α``.
        n_nodes: ``2B``, the number of (bin, side) pairs.
        n_dirs: Directions ``u_j`` evenly spread over the circle.
    """

    def __init__(self, edges: tuple[NDArray[Any], ...], alpha: float, n_nodes: int, n_dirs: int = 16) -> None:
        self.src, self.dst, self.dmx, self.dmy, self.cost = edges
        self.alpha = float(alpha)
        ang = np.arange(n_dirs) * (2 * math.pi / n_dirs)
        self.ux, self.uy = np.cos(ang), np.sin(ang)
        # per direction the largest α_u with c ≥ α_u·(-u·Δm) on every step (≥ α, as -u·Δm ≤ |Δm|)
        adv = -(self.ux[:, None] * self.dmx + self.uy[:, None] * self.dmy)  # (J, E) advance along u
        ratio = np.where(adv > 1e-12, self.cost[None, :] / np.where(adv > 1e-12, adv, 1.0), np.inf)
        self.alpha_u = np.maximum(ratio.min(axis=1, initial=np.inf), self.alpha) * (1 - 1e-9)
        self.alpha_u = np.where(np.isfinite(self.alpha_u), self.alpha_u, self.alpha)
        # reduced costs c' = c + α_u u·Δm ≥ 0; (J, E)
        red = self.cost[None, :] - self.alpha_u[:, None] * adv
        assert red.min(initial=0.0) > -1e-9, "α must bound every step of the table"
        self.reduced = np.maximum(red, 0.0)
        self.n_nodes = int(n_nodes)  # every (bin, side), with steps or not
        self.L = np.zeros((n_dirs, self.n_nodes))
        self.ref = np.zeros(2)

    def calibrate(self, mx: NDArray[np.float64], my: NDArray[np.float64], node: NDArray[np.int64],
                  cost: NDArray[np.float64], ref: NDArray[np.float64]) -> None:
        """``L_u`` from the link states (stance centres ``mx, my``, nodes ``2b + side``, link costs)."""
        self.ref = np.asarray(ref, dtype=float).copy()
        n = self.n_nodes
        for j in range(len(self.ux)):
            phi = self.alpha_u[j] * (self.ux[j] * (mx - self.ref[0]) + self.uy[j] * (my - self.ref[1]))
            dist = np.full(n, np.inf)
            np.minimum.at(dist, node, np.asarray(cost, float) - phi)
            # cost-to-go along the search edges a → a': a Dijkstra on the reversed edges
            _dijkstra_dense(n, self.dst, self.src, self.reduced[j], dist)
            self.L[j] = dist

    def at(self, mx: NDArray[np.float64], my: NDArray[np.float64], node: NDArray[np.int64]) -> NDArray[np.float64]:
        """``max_j h_{u_j}`` at stance centres and nodes (``-inf`` where no class reaches the target)."""
        px, py = mx - self.ref[0], my - self.ref[1]
        v = self.alpha_u[:, None] * (self.ux[:, None] * px + self.uy[:, None] * py) + self.L[:, node]
        return v.max(axis=0)

    def kernel_pack(self) -> tuple[Any, ...]:
        """``(u_x, u_y, L (2B·J, flat: a class's J values side by side, for the kernel's loop over
        the directions), α_u, ref_x, ref_y, on)`` for the compiled heuristic."""
        return (np.ascontiguousarray(self.ux), np.ascontiguousarray(self.uy),
                np.ascontiguousarray(self.L.T.ravel()), np.ascontiguousarray(self.alpha_u, dtype=float),
                float(self.ref[0]), float(self.ref[1]), True)
