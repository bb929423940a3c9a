"""What a control planner returns: the status, the states, the controls and their durations."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from passo.planning.result import PlannerStats, PlannerStatus


@dataclass
class ControlPlanResult:
    """The outcome of :meth:`ControlPlanner.solve` (OMPL's ``PathControl``).

    Attributes:
        status: the :class:`~passo.planning.result.PlannerStatus`.
        states: ``(K, dim)`` the states at the start of each control and the final state, or
            ``None`` without a plan.
        controls: ``(K - 1, m)`` the controls, each held for its duration.
        durations: ``(K - 1,)`` durations in propagation steps.
        dt: the propagation step [s].
        stats: :class:`PlannerStats`; planner: the OMPL name.
        solutions: ``[(time_s, duration_s)]`` each better plan found (SST improves).
    """

    status: PlannerStatus
    states: np.ndarray | None
    controls: np.ndarray | None
    durations: np.ndarray | None
    dt: float
    stats: PlannerStats
    planner: str
    solutions: list[tuple[float, float]] = field(default_factory=list)

    @property
    def solved(self) -> bool:
        """An exact solution was found."""
        return self.status is PlannerStatus.EXACT

    @property
    def duration(self) -> float:
        """The plan's total duration [s] (``nan`` without a plan)."""
        if self.durations is None:
            return float("nan")
        return float(np.sum(self.durations) * self.dt)

    def to_dict(self) -> dict[str, Any]:
        """The plan as ``path.json``'s kinodynamic part."""
        has = self.states is not None
        return {
            "status": self.status.value,
            "planner": self.planner,
            "kinodynamic": True,
            "states": np.round(np.asarray(self.states), 12).tolist() if has else [],
            "controls": np.asarray(self.controls).tolist() if has else [],
            "durations": np.asarray(self.durations, int).tolist() if has else [],
            "step_s": self.dt,
            "duration_s": self.duration if has else 0.0,
            "time_s": float(self.stats.time_s),
            "solutions": [[float(t), float(c)] for t, c in self.solutions],
        }
