"""Path simplification: vertex reduction, random shortcutting, B-spline smoothing.

As OMPL's ``PathSimplifier`` (``reduceVertices``, ``shortcutPath``, ``smoothBSpline``;
Geraerts & Overmars, "Creating high-quality paths for motion planning", IJRR 2007), but each
pass proposes many candidate shortcuts and checks their motions in one batched call, then
applies the non-overlapping valid ones, longest saving first.
"""

from __future__ import annotations

import numpy as np

from passo.planning.validity import MotionValidator


def reduce_vertices(path: np.ndarray, v: MotionValidator, *, rounds: int = 4) -> np.ndarray:
    """Drop every vertex whose neighbours see each other (greedy, batched per round)."""
    p = np.asarray(path, dtype=float)
    for _ in range(rounds):
        if len(p) < 3:
            break
        # try removing every other interior vertex i (non-adjacent, so independent)
        changed = False
        for parity in (1, 2):
            idx = np.arange(parity, len(p) - 1, 2)
            if len(idx) == 0:
                continue
            ok = v.motions_valid(p[idx - 1], p[idx + 1])
            if ok.any():
                keep = np.ones(len(p), bool)
                keep[idx[ok]] = False
                p = p[keep]
                changed = True
                if len(p) < 3:
                    break
        if not changed:
            break
    return p


def _point_at(space, path: np.ndarray, cum: np.ndarray, s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    seg = np.clip(np.searchsorted(cum, s, side="right") - 1, 0, len(path) - 2)
    span = np.maximum(cum[seg + 1] - cum[seg], 1e-300)
    t = np.clip((s - cum[seg]) / span, 0.0, 1.0)
    return space.interpolate(path[seg], path[seg + 1], t), seg


def shortcut(
    path: np.ndarray,
    v: MotionValidator,
    rng: np.random.Generator,
    *,
    rounds: int = 10,
    candidates: int = 16,
) -> np.ndarray:
    """Random shortcuts between points anywhere on the path (OMPL's ``shortcutPath``).

    Each round draws ``candidates`` pairs of path positions, checks the straight motions in
    one call and applies the valid non-overlapping ones that shorten the path most.
    """
    sp = v.space
    p = np.asarray(path, dtype=float)
    for _ in range(rounds):
        if len(p) < 3:
            break
        cum = np.concatenate([[0.0], np.cumsum(sp.distance(p[:-1], p[1:]))])
        total = cum[-1]
        if total <= 0:
            break
        s = np.sort(rng.uniform(0, total, size=(candidates, 2)), axis=1)
        a, sa = _point_at(sp, p, cum, s[:, 0])
        b, sb = _point_at(sp, p, cum, s[:, 1])
        good = sb > sa  # at least one vertex strictly between the two points
        if not good.any():
            continue
        saving = (s[:, 1] - s[:, 0]) - sp.distance(a, b)
        good &= saving > 1e-9 * total
        if not good.any():
            continue
        ok = np.zeros(len(s), bool)
        ok[good] = v.motions_valid(a[good], b[good])
        if not ok.any():
            continue
        order = np.argsort(-np.where(ok, saving, -np.inf))
        used: list[tuple[float, float]] = []
        chosen = []
        for k in order:
            if not ok[k]:
                break
            lo, hi = s[k]
            if all(hi < u0 or lo > u1 for u0, u1 in used):
                used.append((lo, hi))
                chosen.append(k)
        chosen.sort(key=lambda k: -s[k, 0])
        for k in chosen:
            i, j = int(sa[k]), int(sb[k])
            p = np.concatenate([p[: i + 1], a[k][None], b[k][None], p[j + 1 :]])
        p = _dedup(sp, p)
    return p


def _dedup(space, p: np.ndarray) -> np.ndarray:
    keep = np.ones(len(p), bool)
    keep[1:] = space.distance(p[:-1], p[1:]) > 1e-12
    if not keep[-1]:
        keep[-1], keep[-2] = True, False if len(p) > 2 else True
    return p[keep]


def smooth_bspline(path: np.ndarray, v: MotionValidator, *, passes: int = 3) -> np.ndarray:
    """Chaikin-style corner cutting (OMPL's ``smoothBSpline``): each pass inserts midpoints
    and pulls each interior vertex towards the mean of its neighbours, kept only where the new
    motions are valid (checked in one call per pass)."""
    sp = v.space
    p = np.asarray(path, dtype=float)
    for _ in range(passes):
        if len(p) < 3:
            break
        mids = sp.interpolate(p[:-1], p[1:], 0.5)
        dense = np.empty((2 * len(p) - 1, sp.dim))
        dense[0::2] = p
        dense[1::2] = mids
        # move each original interior vertex to the midpoint of its two new neighbours
        idx = np.arange(2, len(dense) - 1, 2)
        moved = sp.interpolate(dense[idx - 1], dense[idx + 1], 0.5)
        ok = v.states_valid(moved)
        ok[ok] = v.motions_valid(
            np.concatenate([dense[idx - 1][ok], moved[ok]]),
            np.concatenate([moved[ok], dense[idx + 1][ok]]),
        ).reshape(2, -1).all(axis=0)
        # the midpoints stay, so every accepted move is independent of the others
        dense[idx[ok]] = moved[ok]
        p = dense
    return p


def simplify(
    path: np.ndarray,
    v: MotionValidator,
    rng: np.random.Generator,
    *,
    smooth: bool = False,
) -> np.ndarray:
    """OMPL's ``simplifyMax``-like chain: reduce vertices, shortcut, reduce again (and smooth)."""
    p = reduce_vertices(path, v)
    p = shortcut(p, v, rng)
    p = reduce_vertices(p, v)
    if smooth:
        p = smooth_bspline(p, v)
    return p
