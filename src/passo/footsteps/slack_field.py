"""A wall- and heading-aware bound: the step slack every path must still spend, by Dijkstra.

The stance-centre bound ``α·d(m) - κ`` (:func:`~passo.footsteps.heuristics.stance_factor`)
charges every step only ``α·|Δm|``, the move of its stance centre ``m`` priced at the best
cost-per-advance of the step table. Real paths pay more: a turning step, a side step or a
short step costs more than ``α·|Δm|``, and a route that bends round a wall must turn. On the
built-in room about 0.9 of the 1.2 by which that bound underestimates the optimum (10.54) is
this **slack** ``σ(e) = c(e) - α·|Δm(e)| ≥ 0`` of the steps, most of it in the hairpin round
the partition's end; it is what makes A* at ε = 1 expand a band of every heading around the
route.

* **Decomposition.** Along any path ``s = s₀ → … → s_n → target``,
  ``Σ c = α·Σ|Δm| + Σ σ ≥ α·(d(m₀) - d(m_n)) + Σ σ``, the path length of the stance centres
  being at least the drop of the 2D path distance ``d`` (the same 1-Lipschitz property the
  stance bound rests on). So ``h(s) = α·d(m_s) - κ + S(s)`` is admissible for any ``S`` that
  bounds the slack still to be spent from below. (The grid's octile distance over-counts
  straight moves by up to 8 %, which the stance bound absorbs in the steps' slack; the
  slacks are therefore counted beyond ``λ·α·|Δm|``, ``λ = 1.082``.)
* **Relaxation.** ``S`` is the exact least slack in an abstraction of the lattice: states
  ``(coarse cell, heading bin, side)`` with coarse cells of ``k × k`` lattice cells; an abstract
  node exists where some lattice cell of it passes the sole test's first threshold (the search
  kernel drops every other state before any sole test), and an abstract edge for every step of
  the table from every cell offset it can take (a step ``Δi`` cells long lands ``⌊Δi/k⌋`` or
  ``⌊(Δi + k - 1)/k⌋`` coarse cells on), with the step's exact slack — which depends only on the
  step, the heading bin and the side, not on the position. Every lattice edge maps onto an
  abstract edge of the same slack (a homomorphism), so the abstract Dijkstra distance from the
  classes of the states that link to the target is ``≤`` the slack of every lattice path:
  ``S`` is admissible, and ``S(s) ≤ σ(e) + S(s')`` on every edge makes ``h`` **consistent**
  (with ``S = 0`` on the link classes, ``κ`` keeps ``h ≤ c_link`` on the link edges).
  The coarse cells only blur *where* the walls are by a cell; distance is not counted in
  ``S`` at all (it is in ``α·d``), so the usual drift of coarse grids (a step's cell offset is
  ambiguous by one, so abstract paths advance faster) costs nothing here.
* **Cost.** ``(cells / k²) × 2B`` nodes (passo-mini on the room, 0.01 m lattice cells,
  0.12 m coarse cells: ~120 000) and ~23 relaxations each (the steps of a class pair that
  share a coarse offset merged, :func:`relaxations`), by Dial's algorithm over the slacks in
  integer units (rounded down, so still a lower bound): ~0.1 s. The compiled search
  therefore starts without it and takes it in, in a thread, before its last ε (see
  :func:`~passo.footsteps.compiled_search.compiled_ara_star`).

Written by hand: no library offers a Dijkstra over this implicit product graph; numba, as
the search kernel, because a Python loop over ~10⁷ relaxations would take minutes.
"""

from __future__ import annotations

import math
from typing import Any

import numba
import numpy as np
from numpy.typing import NDArray

from passo.footsteps.heading_lattice import table_edges

OCTILE = math.sqrt(4 - 2 * math.sqrt(2))  # the octile metric's largest ratio to the Euclidean one
MAX_NODES = 400_000  # abstract nodes at most (~0.3 s of Dijkstra on this machine)


def slack_edges(table: Any, forward: bool, alpha: float, w: float) -> tuple[NDArray[Any], ...]:
    """Reverse edges of the abstraction, grouped by destination class ``2·b' + side'``.

    Returns:
        ``(start, src, dix, diy, slack)``: the edges into class ``q`` are
        ``start[q]:start[q+1]``, each from class ``src`` with the step's cell offsets and slack
        ``max(0, c - α·|Δm|)`` (in search direction, as :meth:`FootstepGraph.expand` steps;
        ``≥ 0`` unclipped for the stance factor itself).
    """
    src, dst, dix, diy, dmx, dmy, cost = table_edges(table, forward, w)
    slack = np.maximum(cost - alpha * np.hypot(dmx, dmy), 0.0)
    order = np.argsort(dst, kind="stable")
    start = np.searchsorted(dst[order], np.arange(2 * table.lattice.bins + 1)).astype(np.int64)
    return start, src[order], dix[order], diy[order], slack[order]


def relaxations(edges: tuple[NDArray[Any], ...], units: NDArray[np.int64], k: int,
                nq: int) -> tuple[NDArray[np.int64], ...]:
    """The abstract edges, one per (class in, class out, coarse-cell offset) with its least
    slack: ``(start, src, ox, oy, units)``, the entries into class ``q`` at
    ``start[q]:start[q+1]``.

    A step ``Δi`` lattice cells long lands ``⌊Δi/k⌋`` or ``⌊(Δi + k - 1)/k⌋`` coarse cells on
    (both when ``k`` does not divide it); steps of one class pair that share an offset keep
    only the smallest slack — the Dijkstra's answer is the same, with less than half the
    relaxations on the built-in room (2 952 against 6 664).
    """
    start, src, dix, diy, _ = edges
    dst = np.repeat(np.arange(nq), np.diff(start))
    lo_x, hi_x = np.floor_divide(dix, k), np.floor_divide(dix + k - 1, k)
    lo_y, hi_y = np.floor_divide(diy, k), np.floor_divide(diy + k - 1, k)
    parts = []
    for ox, oy, keep in ((lo_x, lo_y, None), (hi_x, lo_y, hi_x != lo_x), (lo_x, hi_y, hi_y != lo_y),
                         (hi_x, hi_y, (hi_x != lo_x) & (hi_y != lo_y))):
        m = np.ones(len(dix), dtype=bool) if keep is None else keep
        parts.append(np.stack([dst[m], src[m], ox[m], oy[m], units[m]]))
    d, sr, ox, oy, u = np.concatenate(parts, axis=1).astype(np.int64)
    order = np.lexsort((u, oy, ox, sr, d))
    d, sr, ox, oy, u = d[order], sr[order], ox[order], oy[order], u[order]
    first = np.ones(len(d), dtype=bool)  # the least slack of each (d, src, ox, oy) comes first
    first[1:] = (d[1:] != d[:-1]) | (sr[1:] != sr[:-1]) | (ox[1:] != ox[:-1]) | (oy[1:] != oy[:-1])
    d, sr, ox, oy, u = d[first], sr[first], ox[first], oy[first], u[first]
    return np.searchsorted(d, np.arange(nq + 1)).astype(np.int64), sr, ox, oy, u


@numba.njit(cache=True, nogil=True)
def slack_dijkstra(cnx, cny, nq, usable, sources, start, src, rox, roy, units, dist):
    """Least abstract slack to the sources (integer ``units``), in place in ``dist``.

    Dial's algorithm: a circular bucket queue over the integer distances (the slacks rounded
    down to a unit, so the result stays a lower bound), linked lists in an entry pool, lazy
    deletion (an entry whose node has a smaller distance by now is skipped). Node
    ``cell·nq + q``, cell ``cy·cnx + cx`` of the coarse grid; ``usable[cell]`` says whether the
    node exists; the edges into class ``q`` are ``start[q]:start[q+1]`` (:func:`relaxations`),
    from class ``src`` in the coarse cell ``(cx - rox, cy - roy)``. ``dist`` (int64) starts at
    a large value.
    """
    nb = 1
    for e in range(len(units)):
        if units[e] + 1 > nb:
            nb = units[e] + 1
    head = np.full(nb, -1, dtype=np.int64)
    cap = max(1 << 16, 2 * len(sources))  # the sources fit; the relaxations grow it
    pnode = np.empty(cap, dtype=np.int64)
    pnext = np.empty(cap, dtype=np.int64)
    used = 0
    queued = 0
    for s in sources:
        if dist[s] > 0:
            dist[s] = 0
            pnode[used] = s
            pnext[used] = head[0]
            head[0] = used
            used += 1
            queued += 1
    cur = 0
    free = -1  # free list of pool entries
    while queued > 0:
        bk = cur % nb
        while head[bk] >= 0:
            en = head[bk]
            head[bk] = pnext[en]
            v = pnode[en]
            pnext[en] = free
            free = en
            queued -= 1
            if dist[v] != cur:  # settled at a smaller distance already
                continue
            cell = v // nq
            q = v - cell * nq
            by = cell // cnx
            bx = cell - by * cnx
            for e in range(start[q], start[q + 1]):
                ay = by - roy[e]
                ax = bx - rox[e]
                if ay < 0 or ay >= cny or ax < 0 or ax >= cnx:
                    continue
                ac = ay * cnx + ax
                if not usable[ac]:
                    continue
                u = ac * nq + src[e]
                nd = cur + units[e]
                if nd < dist[u]:
                    dist[u] = nd
                    if free >= 0:
                        en2 = free
                        free = pnext[en2]
                    else:
                        if used >= cap:
                            cap *= 2
                            pnode = np.concatenate((pnode, np.empty(cap - len(pnode), dtype=np.int64)))
                            pnext = np.concatenate((pnext, np.empty(cap - len(pnext), dtype=np.int64)))
                        en2 = used
                        used += 1
                    b2 = nd % nb
                    pnode[en2] = u
                    pnext[en2] = head[b2]
                    head[b2] = en2
                    queued += 1
        cur += 1


class SlackField:
    """``S(coarse cell, bin, side)`` of the module docstring, rebuilt per search target.

    :meth:`prepare` takes the link states; :meth:`compute` runs the Dijkstra (without the GIL,
    so that the compiled search can start while it runs in a thread, see
    :func:`passo.footsteps.compiled_search.compiled_ara_star`). Until it has run, ``S`` is 0
    everywhere — a valid, empty bound.

    Args:
        table: The planner's :class:`~passo.footsteps.lattice.StepTable`.
        forward: Search direction.
        alpha, w: The stance factor and offset (:func:`~passo.footsteps.heuristics.stance_factor`).
        cell: Coarse cell [m] (rounded to a whole number of lattice cells). Finer cells see
            the walls more sharply and cost more (on the built-in room, 0.01 m lattice cells:
            0.12 m, ~120 000 nodes, ~0.1 s). A map that would need more than ``MAX_NODES``
            nodes gets coarser cells, and no field (``enabled`` False, ``S = 0``) where they
            would exceed 4× ``cell``: Willow Garage's 27 M lattice cells.
        unit: The slacks are rounded down to multiples of this (Dial's integer buckets).
        lipschitz: Bound on the 2D path distance's drop per metre of stance-centre move: the
            grid Dijkstra's octile metric over-counts a straight move by up to
            ``√(4 - 2√2) ≈ 1.082`` (at 22.5°), so a step may lower ``α·d`` by more than
            ``α·|Δm|``; the slacks are taken as ``c - λ·α·|Δm|`` (clipped at 0) so that the
            sum of the two parts still never drops by more than the step's cost where the
            plain stance bound does not.
    """

    def __init__(self, table: Any, forward: bool, alpha: float, w: float, cell: float = 0.12,
                 unit: float = 1e-3, lipschitz: float = OCTILE) -> None:
        lat = table.lattice
        self.nx, self.ny, self.B = int(lat.nx), int(lat.ny), int(lat.bins)
        self.nq = 2 * self.B
        k = max(1, round(cell / lat.cell_size))
        # a large map gets coarser cells (the Dijkstra's time grows with the nodes), and none at
        # all once they would be more than 4× the asked size: S then stays 0 (off)
        k_fit = math.ceil(math.sqrt(self.nx * self.ny * self.nq / MAX_NODES))
        self.enabled = k_fit <= 4 * k
        self.k = max(k, k_fit)
        self.cnx, self.cny = -(-self.nx // self.k), -(-self.ny // self.k)
        self.edges = slack_edges(table, forward, alpha * lipschitz, w)
        self.unit = float(unit)
        self.units = np.floor(self.edges[4] / self.unit).astype(np.int64)  # rounded down: a lower bound
        self.relax = relaxations(self.edges, self.units, self.k, self.nq)
        self.S = np.zeros(self.cnx * self.cny * self.nq)
        self.usable = np.zeros(self.cnx * self.cny, dtype=np.bool_)
        self.ready = False
        self._src = np.zeros(0, dtype=np.int64)
        self._generation = 0

    def coarse(self, fine: NDArray[np.bool_]) -> NDArray[np.bool_]:
        """Coarse cells holding at least one ``True`` lattice cell (``fine`` is ``ny × nx``)."""
        k = self.k
        pad = np.zeros((self.cny * k, self.cnx * k), dtype=bool)
        pad[:self.ny, :self.nx] = fine
        return pad.reshape(self.cny, k, self.cnx, k).any(axis=(1, 3)).ravel()

    def prepare(self, passable: NDArray[np.bool_], ix: NDArray[np.int64], iy: NDArray[np.int64],
                b: NDArray[np.int64], side: NDArray[np.int64]) -> None:
        """Take the link states ``(ix, iy, b, side)`` and the lattice cells whose states may pass
        the sole test (``passable``, ``ny × nx``); ``S`` is 0 until :meth:`compute`."""
        self.usable = self.coarse(passable)
        cell = (np.asarray(iy) // self.k) * self.cnx + np.asarray(ix) // self.k
        self._src = np.unique(cell * self.nq + 2 * np.asarray(b) + np.asarray(side)).astype(np.int64)
        self.usable[self._src // self.nq] = True
        self.S = np.zeros(self.cnx * self.cny * self.nq)
        self.ready = not self.enabled  # off: S = 0 is final
        self._generation += 1

    def compute(self) -> None:
        """The abstract Dijkstra: ``S`` (sets :attr:`ready`; a result that a later
        :meth:`prepare` made stale is dropped)."""
        if not self.enabled:
            self.ready = True
            return
        generation, src, usable = self._generation, self._src, self.usable
        big = np.iinfo(np.int64).max
        dist = np.full(self.cnx * self.cny * self.nq, big, dtype=np.int64)
        if len(src):
            slack_dijkstra(self.cnx, self.cny, self.nq, usable, src, *self.relax, dist)
        # cut off from the sources (no path to the target): no slack is claimed
        S = np.where(dist < big, dist * self.unit, 0.0)
        if generation == self._generation:
            self.S = S
            self.ready = True

    def at(self, ix: NDArray[np.int64], iy: NDArray[np.int64], q: NDArray[np.int64]) -> NDArray[np.float64]:
        """``S`` of lattice states (cells ``ix, iy``, classes ``q = 2b + side``)."""
        cell = (np.asarray(iy) // self.k) * self.cnx + np.asarray(ix) // self.k
        return self.S[cell * self.nq + np.asarray(q)]

    def kernel_pack(self) -> tuple[Any, ...]:
        """``(S, k, cnx, nq, on)`` for the compiled heuristic (off until :meth:`compute`)."""
        return (np.ascontiguousarray(self.S, dtype=np.float64), self.k, self.cnx, self.nq, bool(self.ready))
