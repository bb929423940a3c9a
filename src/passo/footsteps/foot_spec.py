"""What the footstep planner needs to know of a robot: sole size, stance width, step limits.

A :class:`FootSpec` is a small frozen record, built from a robot's
:class:`~passo.robot.HumanoidSpec` with :meth:`FootSpec.from_humanoid` or by hand (tests and
synthetic maps need no robot). :meth:`FootSpec.nao` gives the anchor's NAO figures
(ahornung/humanoid_navigation, ``footstep_planner/config/footsteps_nao.yaml``: sole
0.16 × 0.088 m, stance 0.095 m apart, step ``x ∈ [-0.04, 0.08]``, ``y ∈ [0.09, 0.16]``; the
anchor's ``max/step/theta`` is 0.3 rad but its own NAO set turns by ±0.5 rad, so passo's NAO
turn limits are ±0.5 rad).

Step-limit convention (Hornung's footstep parameterization): a step is the pose of the swing
sole centre in the frame of the stance sole centre, written for a **left** swing foot (the
stance foot is the right one); a right swing foot uses the mirror image ``(dx, -dy, -dθ)``.

* ``dx ∈ [-max_backward, max_forward]`` [m],
* ``dy ∈ [max_inward, max_outward]`` [m] (lateral distance between the sole centres),
* ``dθ ∈ [-max_turn_in, max_turn_out]`` [rad] (turning the toes outward is positive),
* height change ``dz ∈ [-max_step_down, max_step_up]`` [m] (3D mode only).

The soles of a valid step do not overlap, and — when the spec carries the robot's
:class:`~passo.robot.leg_clearance.LegClearanceTable` (``legs``; :meth:`FootSpec.from_humanoid`
takes it from the robot) — ``dy`` is at least the lateral distance the legs' collision geometry
needs for that ``dx`` and ``dθ`` (a turned foot's heel or an ankle housing reaching past the
sole), so that no planned stance brings a leg into the other or into the pelvis.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from passo.errors import InvalidArgument

SIDES = ("left", "right")


def _positive(name: str, value: float, *, allow_zero: bool = False) -> None:
    if not math.isfinite(value) or value < 0 or (value == 0 and not allow_zero):
        raise InvalidArgument(f"foot spec {name} must be a {'non-negative' if allow_zero else 'positive'} "
                              f"finite number, got {value!r}")


@dataclass(frozen=True)
class FootSpec:
    """Sole size, stance width and step limits of a biped (see the module docstring).

    Attributes:
        sole_length: Sole size along the foot's x axis [m].
        sole_width: Sole size along the foot's y axis [m].
        separation: Lateral distance between the sole centres when standing [m].
        max_forward, max_backward: Step length limits [m].
        max_inward, max_outward: Lateral sole-centre distance limits [m].
        max_turn_in, max_turn_out: Swing-foot yaw limits [rad].
        max_step_up, max_step_down: Height change limits [m] (3D mode).
        has_yaw: Whether the legs can turn the foot (a robot without hip yaw cannot).
        frames: Foot frame names per side (written into ``footsteps.json``).
        name: The robot's name, for messages.
        legs: The legs' :class:`~passo.robot.leg_clearance.LegClearanceTable` (least lateral
            distance per ``dx, dθ``), or ``None`` (the soles alone decide).
    """

    sole_length: float
    sole_width: float
    separation: float
    max_forward: float
    max_backward: float
    max_inward: float
    max_outward: float
    max_turn_in: float = 0.3
    max_turn_out: float = 0.3
    max_step_up: float = 0.0
    max_step_down: float = 0.0
    has_yaw: bool = True
    frames: dict[str, str] = field(default_factory=lambda: {"left": "left_foot", "right": "right_foot"})
    name: str = "robot"
    legs: Any = field(default=None, compare=False, repr=False)

    def __post_init__(self) -> None:
        for n in ("sole_length", "sole_width", "separation", "max_outward"):
            _positive(n, float(getattr(self, n)))
        for n in ("max_forward", "max_backward", "max_inward", "max_turn_in", "max_turn_out",
                  "max_step_up", "max_step_down"):
            _positive(n, float(getattr(self, n)), allow_zero=True)
        if self.max_inward > self.max_outward:
            raise InvalidArgument(f"foot spec max_inward ({self.max_inward}) exceeds max_outward "
                                  f"({self.max_outward}); the lateral step range is empty")
        if not self.max_inward - 1e-9 <= self.separation <= self.max_outward + 1e-9:
            raise InvalidArgument(
                f"foot separation {self.separation} m lies outside the lateral step range "
                f"[{self.max_inward}, {self.max_outward}] m; the robot could not close its stance")
        if set(self.frames) != set(SIDES):
            raise InvalidArgument(f"foot spec frames must name 'left' and 'right', got {sorted(self.frames)}")

    # --- geometry --------------------------------------------------------------------------

    @property
    def half_size(self) -> tuple[float, float]:
        """Half length and half width of the sole [m]."""
        return 0.5 * self.sole_length, 0.5 * self.sole_width

    @property
    def inradius(self) -> float:
        """Radius of the sole's inscribed circle [m] (half the width)."""
        return 0.5 * min(self.sole_length, self.sole_width)

    @property
    def circumradius(self) -> float:
        """Radius of the sole's circumscribed circle [m] (half the diagonal)."""
        return 0.5 * math.hypot(self.sole_length, self.sole_width)

    @property
    def sole_polygon(self) -> NDArray[np.float64]:
        """``(4, 2)`` sole corners around the sole centre [m], counter-clockwise."""
        a, b = self.half_size
        return np.array([[a, b], [-a, b], [-a, -b], [a, -b]])

    @property
    def max_step_length(self) -> float:
        """Longest distance between consecutive sole centres any step can have [m]."""
        return math.hypot(max(self.max_forward, self.max_backward), self.max_outward)

    def within_limits(self, dx: Any, dy: Any, dtheta: Any, *, tol: float = 1e-9,
                      allow_overlap: bool = False) -> NDArray[np.bool_]:
        """Whether steps (left-swing convention) respect the box limits, element-wise, and
        (unless ``allow_overlap``) land the swing sole clear of the stance sole."""
        dx, dy, dt = np.asarray(dx, float), np.asarray(dy, float), np.asarray(dtheta, float)
        ok = (dx >= -self.max_backward - tol) & (dx <= self.max_forward + tol)
        ok &= (dy >= self.max_inward - tol) & (dy <= self.max_outward + tol)
        if self.has_yaw:
            ok &= (dt >= -self.max_turn_in - tol) & (dt <= self.max_turn_out + tol)
        else:
            ok &= np.abs(dt) <= 1e-6
        return ok if allow_overlap else ok & ~self.too_close(dx, dy, dt)

    def too_close(self, dx: Any, dy: Any, dtheta: Any) -> NDArray[np.bool_]:
        """Whether a step (left-swing convention) lands the swing sole on the stance sole, or
        nearer than the legs' collision geometry allows (:attr:`legs`)."""
        close = self.soles_overlap(dx, dy, dtheta)
        if self.legs is not None:
            close = close | (np.asarray(dy, float) < self.legs.min_lateral(dx, dtheta) - 1e-9)
        return close

    def soles_overlap(self, dx: Any, dy: Any, dtheta: Any) -> NDArray[np.bool_]:
        """Whether the swing sole at ``(dx, dy, dθ)`` in the stance sole's frame overlaps it.

        The box limits alone let a turning step land the swing sole on the stance sole (a
        0.1 m sole turned by 0.5 rad sweeps 2 cm inward); such a step would make the feet
        collide. Exact separating-axis test of the two sole rectangles (same size), the four
        edge normals being the only candidate axes: with half sizes ``a, b``, the turned sole's
        half extent along an axis at angle φ is ``a|cos φ| + b|sin φ|``.
        """
        dx, dy, dt = np.broadcast_arrays(np.asarray(dx, float), np.asarray(dy, float), np.asarray(dtheta, float))
        a, b = 0.5 * self.sole_length, 0.5 * self.sole_width
        c, s = np.abs(np.cos(dt)), np.abs(np.sin(dt))
        ext_x, ext_y = a * c + b * s, a * s + b * c  # turned sole on the stance axes (and vice versa)
        u = dx * np.cos(dt) + dy * np.sin(dt)  # centre offset on the swing sole's own axes
        v = -dx * np.sin(dt) + dy * np.cos(dt)
        eps = 1e-9
        return ((np.abs(dx) < a + ext_x - eps) & (np.abs(dy) < b + ext_y - eps)
                & (np.abs(u) < a + ext_x - eps) & (np.abs(v) < b + ext_y - eps))

    # --- construction ----------------------------------------------------------------------

    @classmethod
    def from_humanoid(cls, spec: Any, *, name: str | None = None) -> FootSpec:
        """Build from a :class:`~passo.robot.HumanoidSpec` (legs, soles, step limits, and the
        legs' clearance table, measured here on first use; ``max_inward`` rises to the least
        lateral distance it allows)."""
        try:
            left, right = spec.legs["left"], spec.legs["right"]
            length, width = (float(v) for v in left.sole_size)
            lim = spec.step_limits
        except (AttributeError, KeyError, TypeError, ValueError) as e:
            raise InvalidArgument(f"not a humanoid spec with two legs, soles and step limits: {e}") from e
        has_yaw = bool(getattr(lim, "has_yaw", True))
        separation = float(spec.foot_separation)
        clearance = getattr(spec, "leg_clearance", None)
        legs = getattr(clearance, "table", clearance)
        inward = float(lim.max_inward)
        if legs is not None:  # no step is narrower than the legs allow anywhere
            inward = min(separation, max(inward, float(np.min(legs.ground))))
        return cls(
            sole_length=length, sole_width=width, separation=separation,
            max_forward=float(lim.max_forward), max_backward=float(lim.max_backward),
            max_inward=inward, max_outward=float(lim.max_outward),
            max_turn_in=float(lim.max_turn_in) if has_yaw else 0.0,
            max_turn_out=float(lim.max_turn_out) if has_yaw else 0.0,
            max_step_up=float(getattr(lim, "max_step_up", 0.0)),
            max_step_down=float(getattr(lim, "max_step_down", 0.0)),
            has_yaw=has_yaw,
            frames={"left": str(left.foot_frame), "right": str(right.foot_frame)},
            name=name or str(getattr(spec, "name", "robot")),
            legs=legs,
        )

    @classmethod
    def nao(cls) -> FootSpec:
        """The anchor's NAO: sole 0.16 × 0.088 m, separation 0.095 m, NAO step limits."""
        return cls(sole_length=0.16, sole_width=0.088, separation=0.095,
                   max_forward=0.08, max_backward=0.04, max_inward=0.09, max_outward=0.16,
                   max_turn_in=0.5, max_turn_out=0.5, max_step_up=0.0, max_step_down=0.0,
                   has_yaw=True, name="nao")
