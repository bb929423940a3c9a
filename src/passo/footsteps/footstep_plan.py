"""The result of footstep planning and its file, ``footsteps.json`` (DESIGN.md contract).

``{"status", "footsteps": [{"side", "x", "y", "z", "yaw"}], "feet": {"left": {"frame",
"sole"}, "right": …}, "cost", "epsilon", "expansions", "planning_time_s", "solutions":
[{"epsilon", "cost", "time_s", "expansions"}], "stopped_by", "budget": {"max_expansions",
"time_limit_s"}}`` — the footsteps start with the two start feet and end with
the two goal feet; poses are sole-centre poses on the floor, ``sole`` the sole polygon around
that centre. ``cost`` is ``null`` when there is no plan.
"""

from __future__ import annotations

import json
import math
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from passo._io import write_json
from passo.errors import FileMissing, InvalidArgument

STATUSES = ("exact", "approximate", "timeout", "infeasible", "invalid_start", "invalid_goal")


@dataclass(frozen=True)
class Footstep:
    """One placed foot: side and sole-centre pose ``(x, y, z, yaw)`` [m, m, m, rad]."""

    side: str
    x: float
    y: float
    z: float
    yaw: float

    def to_dict(self) -> dict[str, Any]:
        return {"side": self.side, "x": self.x, "y": self.y, "z": self.z, "yaw": self.yaw}


def arc_footsteps(n: int, stride: float, width: float, turn: float = 0.0) -> list[dict[str, Any]]:
    """``n`` alternating steps along an arc (``turn`` rad per step, ``stride`` [m] between stance
    centres, feet ``width`` [m] apart), starting with the right foot from a side-by-side stance at
    the origin and closed by the other foot stepping beside the last one: sole-centre poses as
    :meth:`Footstep.to_dict` dicts (a footstep list without a planner, for walking tests,
    examples and benchmarks)."""

    def foot(side: str, cx: float, cy: float, yaw: float) -> dict[str, Any]:
        o = width / 2 if side == "left" else -width / 2
        return Footstep(side, cx - math.sin(yaw) * o, cy + math.cos(yaw) * o, 0.0, yaw).to_dict()

    cx = cy = yaw = 0.0
    steps = [foot("right", cx, cy, 0.0), foot("left", cx, cy, 0.0)]
    for i in range(n):
        yaw += turn
        cx, cy = cx + stride * math.cos(yaw), cy + stride * math.sin(yaw)
        steps.append(foot("right" if i % 2 == 0 else "left", cx, cy, yaw))
    steps.append(foot("left" if steps[-1]["side"] == "right" else "right", cx, cy, yaw))
    return steps


@dataclass(frozen=True)
class SolutionRecord:
    """One solution of the anytime search: ε, cost, time [s] and expansions so far."""

    epsilon: float
    cost: float
    time_s: float
    expansions: int = 0


@dataclass
class FootstepPlan:
    """A footstep plan (see the module docstring).

    Attributes:
        status: One of :data:`STATUSES`.
        footsteps: Start stance, steps, goal stance (empty without a plan).
        feet: Per side ``{"frame": name, "sole": [[x, y], …]}``.
        cost: Plan cost (``inf`` without a plan).
        epsilon: ε of the returned solution.
        expansions: States expanded.
        planning_time_s: Search time [s].
        solutions: Every improved solution, in order.
        message: Why there is no plan, when there is none.
        stopped_by: Why the search ended (``"final_epsilon"``, ``"first_solution"``,
            ``"exhausted"``, ``"max_expansions"``: its work budget, ``"time_limit"``: the clock);
            ``""`` when not known (a file from an older passo).
        max_expansions: The search's work budget (``None``: none).
        time_limit_s: The search's wall-clock limit [s] (``None``: none; only then can the
            machine's load change the plan).
    """

    status: str
    footsteps: list[Footstep]
    feet: dict[str, dict[str, Any]]
    cost: float
    epsilon: float
    expansions: int
    planning_time_s: float
    solutions: list[SolutionRecord] = field(default_factory=list)
    message: str = ""
    stopped_by: str = ""
    max_expansions: int | None = None
    time_limit_s: float | None = None

    def __post_init__(self) -> None:
        if self.status not in STATUSES:
            raise InvalidArgument(f"unknown plan status {self.status!r}; one of {', '.join(STATUSES)}")

    @property
    def found(self) -> bool:
        """Whether the plan holds footsteps from start to goal."""
        return bool(self.footsteps)

    @property
    def steps(self) -> int:
        """Number of steps (footsteps after the start stance)."""
        return max(0, len(self.footsteps) - 2)

    def to_dict(self) -> dict[str, Any]:
        """The ``footsteps.json`` object."""
        return {
            "status": self.status,
            "footsteps": [f.to_dict() for f in self.footsteps],
            "feet": {s: {"frame": v["frame"], "sole": [list(map(float, p)) for p in v["sole"]]}
                     for s, v in self.feet.items()},
            "cost": self.cost if math.isfinite(self.cost) else None,
            "epsilon": self.epsilon,
            "expansions": self.expansions,
            "planning_time_s": self.planning_time_s,
            "solutions": [{"epsilon": s.epsilon, "cost": s.cost, "time_s": s.time_s,
                           "expansions": s.expansions} for s in self.solutions],
            "stopped_by": self.stopped_by,
            "budget": {"max_expansions": self.max_expansions, "time_limit_s": self.time_limit_s},
        }

    def to_json(self, path: str | os.PathLike[str]) -> None:
        """Write ``footsteps.json`` atomically."""
        write_json(path, self.to_dict())

    @classmethod
    def from_dict(cls, d: dict[str, Any]) -> FootstepPlan:
        """Inverse of :meth:`to_dict`."""
        try:
            cost = d["cost"]
            return cls(
                status=str(d["status"]),
                footsteps=[Footstep(str(f["side"]), float(f["x"]), float(f["y"]), float(f["z"]), float(f["yaw"]))
                           for f in d["footsteps"]],
                feet={s: {"frame": str(v["frame"]), "sole": [[float(a), float(b)] for a, b in v["sole"]]}
                      for s, v in d["feet"].items()},
                cost=math.inf if cost is None else float(cost),
                epsilon=float(d["epsilon"]), expansions=int(d["expansions"]),
                planning_time_s=float(d["planning_time_s"]),
                solutions=[SolutionRecord(float(s["epsilon"]), float(s["cost"]), float(s["time_s"]),
                                          int(s.get("expansions", 0)))
                           for s in d.get("solutions", [])],
                stopped_by=str(d.get("stopped_by", "")),
                max_expansions=(d.get("budget") or {}).get("max_expansions"),
                time_limit_s=(d.get("budget") or {}).get("time_limit_s"),
            )
        except (KeyError, TypeError, ValueError, AttributeError) as e:
            raise InvalidArgument(f"not a footsteps.json plan: {e!r}") from e

    @classmethod
    def from_json(cls, path: str | os.PathLike[str]) -> FootstepPlan:
        """Read ``footsteps.json``."""
        p = Path(path)
        if not p.is_file():
            raise FileMissing(p, "footstep plan")
        try:
            return cls.from_dict(json.loads(p.read_text()))
        except json.JSONDecodeError as e:
            raise InvalidArgument(f"{p} is not valid JSON: {e}") from e
