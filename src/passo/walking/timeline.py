"""From a footstep list to the phases of a walk: who supports, who swings, when.

A footstep plan lists sole-centre poses ``(x, y, z, yaw)``: the two feet of the start stance,
the steps, and the two feet of the goal stance (DESIGN.md ``footsteps.json``). Every entry
after the first two moves its side's foot from where it was to the new pose. The timeline is

``start (double) → [single (swing i) → double] … → single (last swing) → stop (double)``

and both generators fill the same timeline, so the whole-body stage and the checks see one
phase structure whatever the generator.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from passo.errors import WalkingError

SIDES = ("left", "right")
LEFT, RIGHT = 1, 2
"""Support bitmask values: bit 0 the left foot, bit 1 the right foot."""


@dataclass(frozen=True)
class Phase:
    """One phase of the walk.

    Attributes:
        kind: ``"start"``, ``"single"``, ``"double"`` or ``"stop"``.
        t0, t1: start and end time [s].
        support: the sides in contact.
        swing: the swinging side (single support only).
        step: index in the footstep list of the step being taken (single support), of the
            step just landed (double/stop), or -1 (start).
        poses: ``{side: (4,) pose}`` of each foot at the phase start (sole centre).
        target: ``(4,)`` landing pose of the swing foot (single support only).
    """

    kind: str
    t0: float
    t1: float
    support: tuple[str, ...]
    swing: str | None
    step: int
    poses: Mapping[str, np.ndarray]
    target: np.ndarray | None = None

    @property
    def duration(self) -> float:
        return self.t1 - self.t0

    def to_json(self) -> dict[str, Any]:
        return {"t0": round(self.t0, 9), "t1": round(self.t1, 9), "support": list(self.support),
                "kind": self.kind, "step": self.step}


def footstep_arrays(plan: Any) -> tuple[list[str], np.ndarray]:
    """Sides and ``(M, 4)`` poses ``x, y, z, yaw`` of a footstep plan or a list of footsteps.

    Accepts a :class:`passo.footsteps.FootstepPlan` (anything with ``.footsteps``), or a
    sequence of objects with ``side, x, y, z, yaw`` attributes or such dicts.
    """
    steps: Iterable[Any] = getattr(plan, "footsteps", plan)
    sides: list[str] = []
    poses: list[list[float]] = []
    for i, f in enumerate(steps):
        get = f.get if isinstance(f, Mapping) else (lambda k, f=f: getattr(f, k, None))
        side = get("side")
        if side not in SIDES:
            raise WalkingError(f"footstep {i} has side {side!r}; a side is 'left' or 'right'")
        vals = [get(k) for k in ("x", "y", "z", "yaw")]
        if vals[2] is None:
            vals[2] = 0.0
        try:
            pose = [float(v) for v in vals]  # type: ignore[arg-type]  # None raises TypeError
        except (TypeError, ValueError) as e:
            raise WalkingError(f"footstep {i} needs numbers x, y, z, yaw; got {vals!r}") from e
        if not np.all(np.isfinite(pose)):
            raise WalkingError(f"footstep {i} has a non-finite pose {pose!r}")
        sides.append(side)
        poses.append(pose)
    if len(sides) < 2 or set(sides[:2]) != set(SIDES):
        raise WalkingError("a footstep plan starts with the two feet of the start stance (one left, "
                           f"one right); got sides {sides[:2]!r}")
    return sides, np.asarray(poses, dtype=float).reshape(-1, 4)


def build_timeline(sides: Sequence[str], poses: np.ndarray, *, single: float, double: float,
                   start: float, stop: float, single_scale: Mapping[int, float] | None = None) -> list[Phase]:
    """The phases of a walk over ``poses`` (see the module docstring).

    ``single_scale`` stretches the single support of some steps (footstep index → factor ≥ 1,
    with the double support after them): a long step can take longer than the others.
    """
    scale = single_scale or {}
    current = {sides[0]: poses[0].copy(), sides[1]: poses[1].copy()}
    phases: list[Phase] = []
    t = 0.0
    phases.append(Phase("start", t, t + start, SIDES, None, -1, dict(current)))
    t += start
    n = len(sides)
    for i in range(2, n):
        swing = sides[i]
        other = "right" if swing == "left" else "left"
        k = float(scale.get(i, 1.0))
        phases.append(Phase("single", t, t + single * k, (other,), swing, i, dict(current), poses[i].copy()))
        t += single * k
        current[swing] = poses[i].copy()
        if i < n - 1 and double > 0:
            phases.append(Phase("double", t, t + double, SIDES, None, i, dict(current)))
            t += double
    if n > 2:
        phases.append(Phase("stop", t, t + stop, SIDES, None, n - 1, dict(current)))
    return phases


def support_point(pose: np.ndarray, side: str, inward: float) -> np.ndarray:
    """Where the ZMP is aimed on a supporting sole: its centre moved ``inward`` [m] toward the other foot.

    Aiming the ZMP a little inside the sole's centre reduces the lateral sway of the CoM (and
    of the pelvis, which small robots' hip-roll limits bound) without leaving the sole.
    """
    c, s = np.cos(pose[3]), np.sin(pose[3])
    d = -inward if side == "left" else inward  # the other foot is at −y (left) / +y (right)
    return np.array([pose[0] - s * d, pose[1] + c * d])


def support_mask(support: Sequence[str]) -> int:
    """Bitmask of a support set (``LEFT | RIGHT`` for double support)."""
    return (LEFT if "left" in support else 0) | (RIGHT if "right" in support else 0)


def wrap_angle(a: np.ndarray | float) -> np.ndarray:
    """Angle(s) wrapped to ``(-π, π]``."""
    return np.asarray(np.pi - np.mod(np.pi - np.asarray(a, dtype=float), 2 * np.pi))
