"""ARA* on a :class:`~passo.footsteps.environment.FootstepGraph` with the compiled kernel.

The driver of :mod:`passo.footsteps.search_kernel`: it packs the graph (step table, distance
field, split tree, links to the virtual root and target) and the heuristic into arrays, runs
the ε schedule of :func:`passo.footsteps.ara_star.ara_star` — the same options, solutions,
statuses and resumption after a target move — and calls the kernel in chunks of expansions so
that the wall-clock limit is checked every few milliseconds. 2D mode only (the 3D mode's
heights stay in :class:`FootstepGraph`'s Python path).
"""

from __future__ import annotations

import math
import threading
import time
import weakref
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from passo.footsteps import bucket_queue as BQ
from passo.footsteps import search_kernel as K
from passo.footsteps.ara_star import ARAStarOptions, SearchResult, Solution
from passo.footsteps.environment import START

CHUNK = 4096  # expansions between two clock checks
SLACK_EPS = 2.0  # the slack field is taken in before the first iteration at this ε or below


@dataclass
class CompiledTree:
    """What a compiled search leaves behind (the counterpart of :class:`SearchTree`)."""

    tab: tuple[np.ndarray, ...]
    heap: tuple[np.ndarray, ...]
    ctr: np.ndarray
    incons: np.ndarray
    stamp: int
    n_states: int


# One 64-byte record per slot: the kernels take the fields as
# strided 1-D views, so that a state's key, g, h, back pointer and flags share a cache line.
_SLOT_FIELDS = ("key", "g", "h", "bp", "flags", "closed")
_SLOT = np.dtype({"names": list(_SLOT_FIELDS),
                  "formats": ["<i8", "<f8", "<f8", "<i8", "u1", "<i8"],
                  "offsets": [0, 8, 16, 24, 32, 40], "itemsize": 64})


# Dense table: one 16-byte record per lattice state (slot = state id, no key, no probing; h not
# stored but evaluated again when needed, int16 closing stamps renumbered before they overflow),
# used while the lattice's records fit DENSE_MAX_BYTES; np.zeros leaves the pages of the states
# never reached untouched (the OS maps them on first write).
_DSLOT = np.dtype({"names": ["g", "bp", "closed", "flags"],
                   "formats": ["<f8", "<i4", "<i2", "u1"],
                   "offsets": [0, 8, 12, 14], "itemsize": 16})
_STAMP_MAX = 32000
DENSE_MAX_BYTES = 1 << 30
# A search starts in the hash table (a small search touches few pages) and moves to the dense one
# when the hash table would grow to this many slots.
DENSE_FROM_SLOTS = 1 << 18
INITIAL_SLOTS = 1 << 16
SOLE_CACHE_MAX_BYTES = 1 << 28


def _new_table(cap: int) -> tuple[np.ndarray, ...]:
    """An empty hash table of ``cap`` slots: a pooled one of that size if a search left one
    behind when it grew (reset in ~1 ms, where the page faults of a fresh one cost ~14 ms)."""
    rec = _POOL["hash"].pop(cap, None)
    if rec is None:
        rec = np.zeros(cap, dtype=_SLOT)
    else:
        rec.view(np.uint8)[:] = 0
    rec["key"] = -1
    return tuple(rec[name] for name in _SLOT_FIELDS)


def _keep_table(tab: tuple[np.ndarray, ...]) -> None:
    """Pool a hash table a search has outgrown (only the small sizes a search starts with)."""
    if len(tab[0]) and len(tab[0]) < DENSE_FROM_SLOTS:
        _POOL["hash"][len(tab[0])] = tab[0].base


# Buffers of finished searches kept for the next one: the first touch of fresh memory costs a
# page fault and the zeroing of the page (in this VM ~0.4 s for the pages a 0.9 M-expansion
# search of the built-in room touches), a reused buffer only the clearing of what was used.
# One of each is kept: the dense table and the open list (given back when the search's tree is
# dropped: a search that still holds its tree, for a resumed replan, keeps its own), the sole
# cache and rekey's buffers (given back when the search ends), and per size the hash tables a
# search outgrew. A buffer is taken out of the pool while in use, so no two searches share one.
_POOL: dict[str, Any] = {"dense": None, "queue": None, "scache": None, "rekey": None, "hash": {}}


def _release(dense: np.ndarray | None, queue: tuple[np.ndarray, ...], ctr: np.ndarray) -> None:
    """Finalizer of a :class:`CompiledTree`: its buffers go to the pool."""
    if dense is not None:
        _POOL["dense"] = (dense, int(ctr[K.C_LO]), int(ctr[K.C_HI]))
    old = _POOL["queue"]
    if old is None or sum(BQ.capacities(old)) < sum(BQ.capacities(queue)):
        _POOL["queue"] = queue


def _dense_records(n: int) -> np.ndarray:
    """``n`` zeroed dense records, from the pool when it holds a table of that size."""
    pooled, _POOL["dense"] = _POOL["dense"], None
    if pooled is not None and len(pooled[0]) == n:
        rec, lo, hi = pooled
        raw = rec.view(np.uint8)
        if hi >= lo:
            raw[lo * _DSLOT.itemsize:(hi + 1) * _DSLOT.itemsize] = 0
        raw[(n - 2) * _DSLOT.itemsize:] = 0  # the virtual root and target
        return rec
    return np.zeros(n, dtype=_DSLOT)


def _sole_cache(n: int) -> np.ndarray:
    """The per-search sole test cache of ``n`` (cell, heading) entries, zeroed: the pooled one
    when it has that size (clearing it costs less than the page faults of a fresh one)."""
    pooled, _POOL["scache"] = _POOL["scache"], None
    if pooled is not None and len(pooled) == n:
        pooled.fill(0)
        return pooled
    return np.zeros(n, dtype=np.int8)


def _new_dense_table(n: int) -> tuple[np.ndarray, ...]:
    rec = _dense_records(n)
    return (np.empty(0, dtype=np.int64), rec["g"], np.empty(0), rec["bp"], rec["flags"], rec["closed"])


def uses_dense_table(n_states: int) -> bool:
    """Whether a lattice of ``n_states`` states gets the dense table (else the hash table)."""
    return (n_states + 2) * _DSLOT.itemsize <= DENSE_MAX_BYTES and n_states + 2 < 2 ** 31


def _new_queue() -> tuple[np.ndarray, ...]:
    """An empty open list (:mod:`passo.footsteps.bucket_queue`), from the pool if it holds one."""
    pooled, _POOL["queue"] = _POOL["queue"], None
    if pooled is not None:
        BQ.q_clear(pooled)
        return pooled
    return BQ.new_queue(1 << 12, 1 << 12, 1 << 12)


def pack_graph(graph: Any) -> tuple[Any, ...]:
    """The kernel's view of a 2D :class:`FootstepGraph` (see :func:`search_kernel.improve`)."""
    lat, ck, tab = graph.lattice, graph.checker, graph.table
    B = lat.bins
    N = lat.nx * lat.ny * B * 2
    groups = tab.forward if graph.forward else tab.backward
    lens = np.array([len(t[0]) for t in groups], dtype=np.int64)
    tstart = np.concatenate([[0], np.cumsum(lens)]).astype(np.int64)
    cat = [np.concatenate([t[k] for t in groups]) for k in range(5)]
    vmap = {graph.root: N, graph.target: N + 1}
    edges = graph.start_edges if graph.root == START else graph.goal_edges
    root_ids = [int(s) for s in edges]
    root_cost = [float(c) for c in edges.values()]
    if graph.direct is not None:
        root_ids.append(N + 1)
        root_cost.append(float(graph.direct[0]))
    link = graph.goal_edges if graph.forward else graph.start_edges
    lid = np.array(sorted(link), dtype=np.int64)
    lcost = np.array([link[int(s)] for s in lid], dtype=float)
    max_succ = int(max(lens.max(initial=0) + 1, len(root_ids))) + 1
    Gr = (int(lat.nx), int(lat.ny), int(B), bool(graph.forward), int(N), tstart,
          cat[0].astype(np.int64), cat[1].astype(np.int64), cat[2].astype(np.int64), cat[3].astype(float),
          cat[4].astype(np.int64), np.ascontiguousarray(graph._Dflat, dtype=float),
          np.ascontiguousarray(graph._flat_my_w, dtype=np.int64), np.ascontiguousarray(graph._mx, dtype=np.int64),
          float(graph._t_free), float(graph._t_maybe), np.ascontiguousarray(graph._x, dtype=float),
          np.ascontiguousarray(graph._y, dtype=float), float(lat.angle_step), np.ascontiguousarray(ck._Dp, dtype=float),
          int(ck.pad), float(ck.origin[0]), float(ck.origin[1]), float(ck.res), float(ck.half_cell_diag),
          np.ascontiguousarray(ck._tree_c, dtype=float), np.ascontiguousarray(ck._tree_rc, dtype=float),
          np.ascontiguousarray(ck._tree_ri, dtype=float), int(ck._tree_levels[-1][0]),
          np.array(root_ids, dtype=np.int64), np.array(root_cost, dtype=float), lid, lcost, max_succ)
    return Gr, vmap


def compiled_ara_star(graph: Any, options: ARAStarOptions,
                      on_solution: Callable[[Solution], None] | None = None, *,
                      resume: CompiledTree | None = None) -> SearchResult:
    """ARA* as :func:`passo.footsteps.ara_star.ara_star`, on a 2D footstep graph, compiled.

    Returns:
        :class:`SearchResult` (``tree`` a :class:`CompiledTree`), status ``"exact"``,
        ``"timeout"`` or ``"infeasible"``.
    """
    t0 = time.perf_counter()
    deadline = t0 + options.deadline_s
    budget = options.budget  # checked between chunks: the same stop on any machine
    Gr, vmap = pack_graph(graph)
    heur = graph.heuristic
    # The slack field (passo.footsteps.slack_field), if its Dijkstra was left to the search:
    # computed in a thread (the kernels release the GIL) while the first, cheap ε iterations
    # run without it, and taken in — a rekey with the new h, as after a target move — before
    # the first iteration at ε ≤ SLACK_EPS, waiting for it if need be (so the result does not
    # depend on the thread's timing). A first-solution-only search does not compute it.
    slack = heur.slack if heur.slack is not None and not heur.slack.ready else None
    eps = float(options.initial_epsilon)
    if slack is not None and not options.until_first_solution and eps <= max(SLACK_EPS, options.final_epsilon):
        slack.compute()  # the first iteration is already one that wants it
        slack = None
    H = heur.kernel_pack()  # before the thread starts: the first iterations never see a half-made S
    worker = None
    if slack is not None and not options.until_first_solution:
        worker = threading.Thread(target=slack.compute, name="passo-slack", daemon=True)
        worker.start()
    N = Gr[4]
    root, target = N, N + 1
    back = {N: graph.root, N + 1: graph.target}
    h_root = float(graph.heuristic_of_root())
    stack = np.empty(64, dtype=np.int64)  # the sole test's split-tree stack
    cells_bins = Gr[0] * Gr[1] * Gr[2]
    scache = _sole_cache(cells_bins if cells_bins <= SOLE_CACHE_MAX_BYTES else 0)
    bufs, _POOL["rekey"] = _POOL["rekey"], None  # rekey's scratch buffers (K.rekey_buffers)
    if resume is None or resume.n_states != N:
        tab = _new_table(INITIAL_SLOTS)
        heap = _new_queue()
        ctr = np.zeros(K.N_COUNTERS, dtype=np.int64)
        ctr[K.C_LO], ctr[K.C_HI] = N, -1
        incons = np.zeros(1 << 12, dtype=np.int64)
        stamp = 0
        i = K.insert(tab, ctr, root)
        tab[1][i] = 0.0
        if len(tab[2]):
            tab[2][i] = h_root
        tab[4][i] |= K.OPEN
        K.insert(tab, ctr, target)
        K.push(heap, ctr, eps * h_root, h_root, 0.0, root)
    else:
        tab, heap, ctr, incons, stamp = resume.tab, resume.heap, resume.ctr, resume.incons, resume.stamp
        links = graph.target_links()
        lid = np.array([vmap.get(s, s) for s in links], dtype=np.int64)
        lc = np.array(list(links.values()), dtype=float)
        K.relink_target(tab, ctr, lid, lc, target)
        heap = BQ.with_room(heap, int(ctr[K.C_HEAP] + ctr[K.C_INCONS]) + 1)  # for rekey's entries
        bufs = K.rekey_buffers(int(heap[BQ.Q_QS][BQ.Q_COUNT] + ctr[K.C_INCONS]), bufs)
        K.rekey(tab, heap, ctr, incons, eps, True, h_root, N, H, *bufs)
    ctr[K.C_EXP] = 0
    solutions: list[Solution] = []
    status = "timeout"
    stopped_by = ""
    perf = time.perf_counter

    def g_target() -> float:
        i = K.find(tab, target)
        return float(tab[1][i]) if i >= 0 else math.inf

    def path() -> list[int]:
        return [back.get(int(s), int(s)) for s in K.trace(tab, root, target)]

    while True:
        stamp += 1
        if stamp > _STAMP_MAX and len(tab[0]) == 0:  # the dense table's int16 stamps: renumber
            tab[5][:] = 0
            stamp = 1
        reopen = eps <= 1.0
        timed_out = exhausted = False
        while True:
            code = K.improve(tab, heap, ctr, incons, eps, stamp, reopen, CHUNK, Gr, H, scache, stack)
            if code == K.DONE:
                break
            if code == K.EXHAUSTED:
                exhausted = True
                break
            if code == K.BUDGET:
                if ctr[K.C_EXP] >= budget:
                    timed_out, stopped_by = True, "max_expansions"
                    break
                if perf() > deadline:
                    timed_out, stopped_by = True, "time_limit"
                    break
            elif code == K.GROW_TABLE:  # dense once the search is large (if it fits), else doubled
                dense = 2 * len(tab[0]) >= DENSE_FROM_SLOTS and uses_dense_table(N) and stamp <= _STAMP_MAX
                new = _new_dense_table(N + 2) if dense else _new_table(2 * len(tab[0]))
                K.rehash(tab, new)
                if dense:  # the range of lattice ids the moved states occupy (cleared on reuse)
                    moved = tab[0][(tab[0] >= 0) & (tab[0] < N)]
                    if len(moved):
                        ctr[K.C_LO] = min(int(ctr[K.C_LO]), int(moved.min()))
                        ctr[K.C_HI] = max(int(ctr[K.C_HI]), int(moved.max()))
                _keep_table(tab)
                tab = new
            elif code == K.GROW_HEAP:
                heap = BQ.grown(heap, int(Gr[-1]) + 2)
            elif code == K.GROW_INCONS:
                incons = np.concatenate([incons, np.zeros(len(incons), np.int64)])
        gt = g_target()
        found = gt < math.inf
        if found and not timed_out and (not solutions or gt < solutions[-1].cost - 1e-12
                                        or eps < solutions[-1].epsilon):
            sol = Solution(eps, gt, perf() - t0, int(ctr[K.C_EXP]), path() if on_solution is not None else [])
            solutions.append(sol)
            if on_solution is not None:
                on_solution(sol)
        if timed_out:
            break
        if exhausted and not found:
            status, stopped_by = "infeasible", "exhausted"
            break
        if options.until_first_solution or eps <= options.final_epsilon:
            stopped_by = "first_solution" if options.until_first_solution else "final_epsilon"
            break
        if perf() > deadline:
            stopped_by = "time_limit"
            break
        eps = max(options.final_epsilon, eps - options.epsilon_decrease)
        heap = BQ.with_room(heap, int(ctr[K.C_HEAP] + ctr[K.C_INCONS]) + 1)  # for rekey's entries
        switch = worker is not None and eps <= max(SLACK_EPS, options.final_epsilon)
        if switch:
            assert worker is not None
            # without a wall-clock limit, waited for: the result never depends on the thread
            worker.join(timeout=None if math.isinf(deadline) else max(0.0, deadline - perf()))
            if worker.is_alive():  # the time limit comes first: the search ends as it is
                stopped_by = "time_limit"
                break
            worker = None
            H = heur.kernel_pack()
        bufs = K.rekey_buffers(int(heap[BQ.Q_QS][BQ.Q_COUNT] + ctr[K.C_INCONS]), bufs)
        K.rekey(tab, heap, ctr, incons, eps, switch, h_root, N, H, *bufs)
    _POOL["scache"], _POOL["rekey"] = scache, bufs  # for the next search (neither is in the tree)
    tree = CompiledTree(tab, heap, ctr, incons, stamp, N)
    weakref.finalize(tree, _release, tab[1].base if len(tab[0]) == 0 else None, heap, ctr)
    exp = int(ctr[K.C_EXP])
    gt = g_target()
    if gt < math.inf:
        last = solutions[-1] if solutions else Solution(eps, gt, perf() - t0, exp)
        return SearchResult("exact", path(), gt, last.epsilon, exp, perf() - t0, solutions, tree, stopped_by)
    return SearchResult(status, [], math.inf, eps, exp, perf() - t0, solutions, tree, stopped_by)


_WARM: list[bool] = []


def warm_up() -> None:
    """Load (or compile, the first time on a machine) every kernel once, on a tiny map: plan,
    anytime steps and a resumed replan, so that no later search times the loading."""
    if _WARM:
        return
    _WARM.append(True)
    from passo.footsteps.foot_spec import FootSpec
    from passo.footsteps.planner import FootstepPlanner, FootstepPlannerParams
    from passo.world.floor_map import FloorMap

    occ = np.zeros((30, 50), dtype=bool)
    occ[:, 24:26] = True
    occ[12:18, 24:26] = False
    fm = FloorMap.from_occupancy(occ, 0.02, (0.0, 0.0))
    global DENSE_FROM_SLOTS, INITIAL_SLOTS
    dense_from_slots, initial_slots = DENSE_FROM_SLOTS, INITIAL_SLOTS
    INITIAL_SLOTS = 1 << 6  # grows (and moves to the dense table) within the first expansions
    try:
        for kind, dense_from in (("path_cost", 0), ("heading_lattice", 0), ("path_cost", 1 << 40)):
            DENSE_FROM_SLOTS = dense_from  # 0: the dense table at the first growth; else the hash table
            pl = FootstepPlanner(fm, FootSpec.nao(), FootstepPlannerParams(
                cell_size=0.02, num_angle_bins=16, heuristic=kind, initial_epsilon=2.0, epsilon_decrease=1.0,
                time_limit=5.0))
            pl.plan((0.2, 0.3, 0.0), (0.8, 0.3, 0.0))
            pl.replan(start_pose=(0.22, 0.3, 0.0))
    finally:
        DENSE_FROM_SLOTS, INITIAL_SLOTS = dense_from_slots, initial_slots
