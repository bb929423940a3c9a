"""Walking parameters: timing, heights, rates and gains, validated once.

Defaults follow the anchors: Kajita's preview control (2003) uses a 1.6 s preview horizon,
``Q_e = 1``, ``R = 10⁻⁶``; Kajita's modified foot placement (thesis eq. 9.28) weighs position
errors ten times velocity errors (``a = 10``, ``b = 1``); the control rate is 200 Hz. Heights
left as ``None`` are taken from the robot (CoM height from its standing CoM, step height from
its leg length).
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, fields, replace
from typing import Any

from passo.errors import InvalidArgument, UnknownName
from passo.validate import NON_NEGATIVE, Range, check_fields, check_type, check_value

GENERATOR_NAMES = ("lipm", "preview")


_POS, _NONNEG = Range(lo=0.0, lo_open=True), NON_NEGATIVE
#: What each numeric field of :class:`WalkingParams` must be (:mod:`passo.validate`).
_RANGES = {
    **dict.fromkeys(("single_support", "start_duration", "stop_duration", "control_rate",
                     "preview_horizon", "preview_qe", "preview_r"), _POS),
    **dict.fromkeys(("double_support", "com_drop", "swing_clearance", "zmp_margin", "swing_tolerance"), _NONNEG),
    "zmp_inward": Range(lo=0.0, none_ok=True, unit="m"),
    "com_height": Range(lo=0.0, lo_open=True, none_ok=True, unit="m"),
    "step_height": Range(lo=0.0, lo_open=True, none_ok=True, unit="m"),
    "check_margin": Range(unit="m"),
    "collision_stride": Range(lo=1, integer=True), "com_iterations": Range(lo=1, integer=True),
}


@dataclass(frozen=True)
class WalkingParams:
    """Options of the walking pattern generators and the whole-body trajectory.

    Attributes:
        generator: ``"lipm"`` (thesis ch. 9: LIP-3D primitives and modified foot placement)
            or ``"preview"`` (Kajita 2003 ZMP preview control).
        single_support: duration of a single-support (swing) phase [s].
        double_support: duration of a double-support phase between steps [s] (0 is allowed for
            ``"lipm"``: the thesis' instantaneous support exchange).
        start_duration: double support before the first step, CoM starting from rest [s].
        stop_duration: double support after the last step, CoM coming to rest [s].
        com_height: CoM height above the floor during the walk [m]; ``None``: the standing CoM
            height lowered by ``com_drop`` × leg length (so the knees bend).
        com_drop: fraction of the leg length the CoM is lowered from standing when
            ``com_height`` is ``None``.
        step_height: swing foot lift [m]; ``None``: 0.12 × leg length.
        swing_clearance: height kept above obstacles under the swinging sole [m].
        control_rate: ticks per second of the plan and the joint trajectory [Hz].
        zmp_margin: distance kept between the planned ZMP and the support polygon edge [m].
        zmp_inward: how far inside the sole centre, toward the other foot, the single-support
            ZMP is aimed [m] (less lateral sway); ``None``: 0.8 × (half the sole width − margin).
        placement_weights: ``(a, b)`` of the modified foot placement (eq. 9.28).
        preview_horizon: preview time of the ZMP preview controller [s].
        preview_qe: weight of the ZMP tracking error (Kajita 2003).
        preview_r: weight of the CoM jerk (Kajita 2003).
        com_iterations: fixed-point iterations that make the full model's CoM follow the plan.
        swing_tolerance: how far a swinging foot may leave its path where the joint limits
            do not let it follow exactly [m] (×10 in rad for its orientation); feet in contact
            are always exact.
        zmp_correction: the second stage of Kajita 2003 — correct the CoM so the multibody
            ZMP of the joint trajectory follows the planned one (kept only when it helps).
        check_margin: margin the multibody ZMP must keep inside the support polygon [m].
        collision_stride: check collisions at every n-th tick (1: every tick).
    """

    generator: str = "lipm"
    single_support: float = 0.5
    double_support: float = 0.1
    start_duration: float = 1.0
    stop_duration: float = 1.2
    com_height: float | None = None
    com_drop: float = 0.07
    step_height: float | None = None
    swing_clearance: float = 0.01
    control_rate: float = 200.0
    zmp_margin: float = 0.01
    zmp_inward: float | None = None
    placement_weights: tuple[float, float] = (10.0, 1.0)
    preview_horizon: float = 1.6
    preview_qe: float = 1.0
    preview_r: float = 1e-6
    com_iterations: int = 4
    swing_tolerance: float = 0.005
    zmp_correction: bool = True
    check_margin: float = 0.005
    collision_stride: int = 1

    def __post_init__(self) -> None:
        if self.generator not in GENERATOR_NAMES:
            raise UnknownName("walking generator", self.generator, GENERATOR_NAMES)
        check_fields(self, _RANGES, "walking.")
        check_type(self.zmp_correction, "walking.zmp_correction", bool, "true or false")
        pw = self.placement_weights
        if not (isinstance(pw, tuple) and len(pw) == 2):
            raise InvalidArgument(f"walking.placement_weights must be two numbers (a, b), got {pw!r}")
        for i, v in enumerate(pw):
            check_value(v, f"walking.placement_weights[{i}]", NON_NEGATIVE)
        if self.generator == "preview" and self.double_support <= 0:
            raise InvalidArgument("walking.double_support must be > 0 for the preview generator "
                                  "(its ZMP reference moves between the feet during double support)")
        if self.single_support * self.control_rate < 4:
            raise InvalidArgument(
                f"walking.single_support={self.single_support} s is under 4 ticks at "
                f"{self.control_rate} Hz; lengthen it or raise control_rate")
        a, b = self.placement_weights
        if not (a >= 0 and b >= 0 and a + b > 0):
            raise InvalidArgument(f"walking.placement_weights must be two numbers ≥ 0, not both 0; got {self.placement_weights!r}")

    @property
    def dt(self) -> float:
        """Control period [s]."""
        return 1.0 / self.control_rate

    def with_(self, **changes: Any) -> WalkingParams:
        """A copy with some fields changed (validated again)."""
        return replace(self, **changes)

    def to_dict(self) -> dict[str, Any]:
        """Plain dict (for summary.json)."""
        d = asdict(self)
        d["placement_weights"] = list(self.placement_weights)
        return d

    @classmethod
    def field_names(cls) -> list[str]:
        """The option names (the keys of a scenario's ``[walking]`` table)."""
        return [f.name for f in fields(cls)]
