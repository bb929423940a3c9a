"""The heading term of the ``"stance_heading"`` heuristic: ``α_j·d(m) + β_j·|θ - θ*|``.

The stance-centre bound ``α·d(m)`` gives every heading of a cell about the same value, although
a foot facing away from the target heading ``θ*`` needs turning steps, which advance ``m`` little.
A step of the table that turns the foot by ``|Δθ|`` (wrapped) and moves the stance centre by
``|Δm|`` costs ``c``; for any ``β ≥ 0`` with ``c ≥ β·|Δθ|`` on every step, the largest ``α(β)``
with ``c ≥ α(β)·|Δm| + β·|Δθ|`` on every step is ``min (c - β|Δθ|) / |Δm|`` over the moving
steps. Along a path, ``d(m)`` (the 2D path length, 1-Lipschitz like ``|m - m*|``) drops by at
most ``|Δm|`` per step and the wrapped angle ``|θ - θ*|`` (a metric on the circle) by at most
``|Δθ|``, so ``h_j = α_j·d(m) + β_j·|θ - θ*| - κ_j`` is consistent on table steps and, with
``κ_j`` calibrated on the exact steps into the target as for the stance bound, admissible. The
maximum over a few points ``(α_j, β_j)`` of the trade-off curve (``β = 0`` is the stance bound
itself) is consistent too: it charges turning and advancing together instead of taking the
larger of the two. Written by hand: a small linear bound over the planner's own step table.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from passo.footsteps.heuristics import stance_moves


def heading_factors(table: Any, w: float, fractions: tuple[float, ...] = (0.25, 0.5, 0.75, 0.95)
                    ) -> list[tuple[float, float]]:
    """Points ``(α_j, β_j)`` with ``c ≥ α_j·|Δm| + β_j·|Δθ|`` on every step of ``table``.

    Args:
        table: The :class:`~passo.footsteps.lattice.StepTable`.
        w: Stance-centre offset (the ``w`` of :func:`~passo.footsteps.heuristics.stance_factor`).
        fractions: The ``β_j`` as fractions of ``β_max = min c / |Δθ|`` over the turning steps.

    Returns:
        The pairs with ``α_j > 0`` (each shrunk by a relative ``1e-9`` for rounding).
    """
    dm, dt, c = stance_moves(table, w)
    turning = dt > 1e-12
    if not turning.any():
        return []
    beta_max = float(np.min(c[turning] / dt[turning]))
    moving = dm > 1e-12
    out = []
    for f in fractions:
        beta = f * beta_max
        alpha = float(np.min((c[moving] - beta * dt[moving]) / dm[moving])) if moving.any() else 0.0
        if alpha > 0:
            out.append((alpha * (1 - 1e-9), beta * (1 - 1e-9)))
    return out
