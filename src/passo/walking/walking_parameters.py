"""Footsteps from walking parameters ``(s_x, s_y, s_θ)`` per step, as the thesis walks (eq. 9.19–9.21).

The thesis (after Kajita) describes a walk by its walking parameters: step ``n`` advances
``s_x(n)`` along the heading, puts the foot ``s_y(n)`` to the side (alternating), and turns
``s_θ(n)``; the foot placements follow from :func:`~passo.walking.lip.foot_placement` with the
heading ``θ_n = Σ_{k ≤ n} s_θ(k)``. This module turns such a table into the footstep list the
generators take (sole centres, start stance first, both feet side by side at the end), so a
walk can be generated without a world or a footstep planner.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from passo.errors import WalkingError
from passo.walking.lip import foot_placement


def footsteps_from_parameters(parameters: Sequence[Sequence[float]], *, start: Sequence[float] = (0.0, 0.0, 0.0),
                              first_swing: str = "right") -> list[dict[str, float | str]]:
    """Sole-centre footsteps of a walk given by its walking parameters.

    Args:
        parameters: rows ``(s_x, s_y, s_θ)`` [m, m, rad], Kajita's table: ``s_y`` is the
            distance between the feet (the stance width), ``s_x`` the stride of step ``n``
            relative to the previous foot, ``s_θ`` the turn of step ``n``. The first row is the
            start stance (``s_x`` is ignored; ``s_y`` its width); the last row's step is
            followed by the other foot stepping beside it.
        start: ``(x, y, yaw)`` of the start stance's midpoint.
        first_swing: the side of the first foot to move.

    Returns:
        ``[{"side", "x", "y", "z", "yaw"}, …]``: start stance, steps, closing step.
    """
    table = np.asarray(parameters, dtype=float)
    if table.ndim != 2 or table.shape[1] != 3 or len(table) < 1 or not np.all(np.isfinite(table)):
        raise WalkingError(f"walking parameters are rows (s_x, s_y, s_θ); got an array of shape {table.shape}")
    if first_swing not in ("left", "right"):
        raise WalkingError(f"first_swing is 'left' or 'right', got {first_swing!r}")
    x0, y0, yaw0 = (float(v) for v in start)
    other = "left" if first_swing == "right" else "right"
    # Kajita's numbering: p_0 is the support foot of the start (the one not moving first),
    # placed half the width to its side; eq. 9.19–9.21 then gives p_1, p_2, …
    half = table[0, 1] / 2.0
    sign0 = 1.0 if other == "left" else -1.0
    c, s = np.cos(yaw0), np.sin(yaw0)
    p = np.array([x0 - s * sign0 * half, y0 + c * sign0 * half])
    theta = yaw0
    sides = [other]
    poses = [(p[0], p[1], theta)]
    # The first swing foot starts beside p_0 (one stance width away).
    q = np.array([x0 + s * sign0 * half, y0 - c * sign0 * half])
    out: list[dict[str, float | str]] = [{"side": first_swing, "x": q[0], "y": q[1], "z": 0.0, "yaw": yaw0}]
    # Alternation: in eq. 9.21 the lateral term −(−1)^n s_y puts odd steps to the left of the
    # previous foot; step 1 goes to the side of the first swing foot.
    parity = 0 if first_swing == "left" else 1
    for n, (sx, sy, st) in enumerate(table[1:], start=1):
        theta = theta + st
        p = foot_placement(p, theta, np.array([sx, sy]), n + parity)
        sides.append(first_swing if n % 2 == 1 else other)
        poses.append((p[0], p[1], theta))
    out += [{"side": side, "x": x, "y": y, "z": 0.0, "yaw": t} for side, (x, y, t) in zip(sides, poses, strict=True)]
    # close: the other foot beside the last one
    last_side, (lx, ly, lt) = sides[-1], poses[-1]
    width = table[-1, 1]
    sign = -1.0 if last_side == "left" else 1.0
    out.append({"side": "right" if last_side == "left" else "left", "x": lx - np.sin(lt) * sign * width,
                "y": ly + np.cos(lt) * sign * width, "z": 0.0, "yaw": lt})
    return [{k: (float(v) if k != "side" else v) for k, v in f.items()} for f in out]
