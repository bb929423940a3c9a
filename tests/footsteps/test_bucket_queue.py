"""The compiled search's open list pops in exactly the order of one heap over the same keys."""

from __future__ import annotations

import heapq

import numpy as np
import pytest

from passo.footsteps import bucket_queue as BQ


def _pop(Q):
    assert BQ.q_ready(Q)
    top = (float(Q[0][0]), float(Q[1][0]), float(Q[2][0]), int(Q[3][0]))
    BQ.q_pop(Q)
    return top


def _keys(rng, n, spread):
    f = rng.uniform(0.0, spread, n)
    f[::7] = f[::7].round(2)  # ties on f, broken by h, g, s
    h = rng.uniform(0.0, 3.0, n).round(1)
    g = rng.uniform(0.0, 5.0, n).round(1)
    return f, h, g, rng.permutation(10 * n)[:n]


@pytest.mark.parametrize("spread", [0.01, 3.0, 200.0])  # one bucket; the window; the overflow too
def test_pops_in_heap_order_with_pushes_in_between(spread):
    rng = np.random.default_rng(7)
    Q = BQ.new_queue(4, 2, 4)  # tiny: every part has to grow
    ref: list[tuple[float, float, float, int]] = []
    f, h, g, s = _keys(rng, 3000, spread)
    popped, expected = [], []
    k = 0
    while k < len(f) or ref:
        for _ in range(int(rng.integers(0, 12)) if k < len(f) else 0):
            if k == len(f):
                break
            Q = BQ.with_room(Q, 1)
            BQ.q_push(Q, f[k], h[k], g[k], s[k])
            heapq.heappush(ref, (float(f[k]), float(h[k]), float(g[k]), int(s[k])))
            k += 1
        for _ in range(int(rng.integers(0, 8))):
            if not ref:
                break
            popped.append(_pop(Q))
            expected.append(heapq.heappop(ref))
    assert popped == expected
    assert not BQ.q_ready(Q)


def test_pushes_below_the_window_and_after_a_clear():
    Q = BQ.new_queue(4, 2, 4)
    entries = [(5.0, 1.0, 1.0, 1), (5.5, 0.0, 2.0, 2), (0.25, 0.0, 0.0, 3), (70.0, 0.0, 0.0, 4), (5.0, 1.0, 0.5, 5)]
    for e in entries:
        Q = BQ.with_room(Q, 1)
        BQ.q_push(Q, *e)
    assert _pop(Q) == entries[2]
    Q = BQ.with_room(Q, 1)
    BQ.q_push(Q, 0.5, 0.0, 0.0, 6)  # below the window's start again
    assert [_pop(Q) for _ in range(5)] == [(0.5, 0.0, 0.0, 6), entries[4], entries[0], entries[1], entries[3]]
    BQ.q_push(Q, 1.0, 0.0, 0.0, 7)
    BQ.q_clear(Q)
    assert not BQ.q_ready(Q)
    BQ.q_push(Q, 2.0, 0.0, 0.0, 8)
    assert _pop(Q) == (2.0, 0.0, 0.0, 8)


def test_entries_and_growth_keep_every_entry():
    rng = np.random.default_rng(3)
    Q = BQ.new_queue(2, 1, 2)
    f, h, g, s = _keys(rng, 500, 100.0)
    for k in range(len(f)):
        Q = BQ.with_room(Q, 1)
        BQ.q_push(Q, f[k], h[k], g[k], s[k])
        if k == 250:  # take some buckets in: entries then sit in every part
            _ = [_pop(Q) for _ in range(20)]
    n = int(Q[BQ.Q_QS][BQ.Q_COUNT])
    out_g, out_h, out_s = np.empty(n), np.empty(n), np.empty(n, dtype=np.int64)
    assert BQ.q_entries(Q, out_g, out_h, out_s) == n == len(f) - 20
    Q2 = BQ.grown(Q, 10_000)
    assert BQ.capacities(Q2)[1] >= 10_000
    got = sorted(zip(out_s.tolist(), out_g.tolist(), out_h.tolist()))
    live = {int(x[3]) for x in (_pop(Q2) for _ in range(n))}
    assert live == {t[0] for t in got}
    assert all(v in set(zip(s.tolist(), g.tolist(), h.tolist())) for v in got)


def test_live_intake_drops_exactly_the_stale_entries():
    """q_ready_live: entries whose state has a smaller g by now, or was closed in this
    iteration, are dropped (and counted) as their bucket is taken in; the rest pop in heap order."""
    rng = np.random.default_rng(11)
    n_states = 400
    g_now = rng.uniform(0.0, 5.0, n_states).round(2)
    closed = np.zeros(n_states, dtype=np.int16)
    closed[rng.choice(n_states, 40, replace=False)] = 3  # closed in iteration 3
    Q = BQ.new_queue(4, 2, 4)
    live, stale = [], 0
    for k in range(2000):
        s = int(rng.integers(n_states))
        g = float(g_now[s] + rng.choice([0.0, 0.0, 0.5]))  # a third of the entries: a worse g
        f = float(rng.uniform(0.0, 30.0))
        Q = BQ.with_room(Q, 1)
        BQ.q_push(Q, f, 0.0, g, s)
        if g > g_now[s] or closed[s] == 3:
            stale += 1
        else:
            live.append((f, 0.0, g, s))
    popped = []
    while BQ.q_ready_live(Q, g_now, closed, 3):
        top = (float(Q[0][0]), float(Q[1][0]), float(Q[2][0]), int(Q[3][0]))
        BQ.q_pop(Q)
        popped.append(top)
    assert popped == sorted(live)
    assert int(Q[BQ.Q_QS][BQ.Q_DROPPED]) == stale > 0
    assert int(Q[BQ.Q_QS][BQ.Q_COUNT]) == 0
