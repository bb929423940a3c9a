"""What a planner returns: a status like OMPL's PlannerStatus, the path and statistics."""

from __future__ import annotations

import enum
from dataclasses import dataclass, field

import numpy as np


class PlannerStatus(str, enum.Enum):
    """Outcome of a solve (OMPL's ``ompl::base::PlannerStatus``); values as in files."""

    EXACT = "exact"
    APPROXIMATE = "approximate"
    TIMEOUT = "timeout"
    INFEASIBLE = "infeasible"
    INVALID_START = "invalid_start"
    INVALID_GOAL = "invalid_goal"

    @property
    def ompl_name(self) -> str:
        """OMPL's ``asString()`` text for the status."""
        return OMPL_STATUS_TEXT[self]

    @property
    def ompl_index(self) -> int:
        """OMPL's ``StatusType`` value (the benchmark log's enum index)."""
        return OMPL_STATUS_NAMES.index(OMPL_STATUS_TEXT[self])


#: OMPL's PlannerStatus strings in StatusType order (benchmark log ``status`` enum).
OMPL_STATUS_NAMES = (
    "Unknown status",
    "Invalid start",
    "Invalid goal",
    "Unrecognized goal type",
    "Timeout",
    "Approximate solution",
    "Exact solution",
    "Crash",
    "Abort",
    "Infeasible",
)

OMPL_STATUS_TEXT = {
    PlannerStatus.EXACT: "Exact solution",
    PlannerStatus.APPROXIMATE: "Approximate solution",
    PlannerStatus.TIMEOUT: "Timeout",
    PlannerStatus.INFEASIBLE: "Infeasible",
    PlannerStatus.INVALID_START: "Invalid start",
    PlannerStatus.INVALID_GOAL: "Invalid goal",
}


@dataclass
class PlannerStats:
    """Counters of one solve."""

    time_s: float = 0.0
    iterations: int = 0
    graph_states: int = 0
    state_checks: int = 0
    validity_calls: int = 0
    extra: dict[str, float] = field(default_factory=dict)


@dataclass
class PlanResult:
    """The outcome of :meth:`Planner.solve`.

    Attributes:
        status: the :class:`PlannerStatus`.
        path: ``(K, dim)`` states from start to goal (exact), to the state nearest the goal
            (approximate, only when the problem allows it), or ``None``.
        stats: :class:`PlannerStats`.
        planner: the planner's OMPL name.
        length: path length in the space's metric (``nan`` without a path).
    """

    status: PlannerStatus
    path: np.ndarray | None
    stats: PlannerStats
    planner: str
    length: float = float("nan")

    @property
    def solved(self) -> bool:
        """An exact solution was found."""
        return self.status is PlannerStatus.EXACT
