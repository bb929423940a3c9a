"""Options of a physics simulation: the scenario's ``[simulation]`` table.

The joint servo parameters are those of the thesis' Gazebo PD plugin (pgain, dgain, maximum
force), here per joint, on top of MuJoCo's own settings (time step, contact softness and
friction). Defaults suit the small humanoids passo ships (~0.3-0.5 m, 1-3 kg): stiff contacts
(``solref`` time constant of 5 ms = 5 physics steps, as MuJoCo's documentation asks for at
least 2), rubber-on-floor friction ~1, and reflected rotor inertia (``armature``) of a geared
hobby servo, which also keeps the stiff joint servos stable at a 1 ms step.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field, fields
from typing import Any

from passo.errors import ScenarioError

FEEDFORWARD_MODES = ("none", "velocity", "torque")
STABILIZERS = ("auto", "off", "zmp", "dcm")
OBSTACLE_SOURCES = ("auto", "boxes", "mesh", "none")



#: Weight torque M g h [N m] up to which the default servo gains apply unscaled.
GAIN_REFERENCE_NM = 4.0

@dataclass(frozen=True)
class JointGains:
    """One joint's servo: ``tau = kp (q_ref - q) + kd (qd_ref - qd) + tau_ff``, clipped.

    Attributes:
        kp: pgain [N m/rad] (or N/m for a prismatic joint).
        kd: dgain [N m s/rad].
        effort: torque limit [N m]; ``None`` takes the URDF's ``<limit effort>``.
    """

    kp: float | None = None
    kd: float | None = None
    effort: float | None = None

    def __post_init__(self) -> None:
        for name in ("kp", "kd", "effort"):
            v = getattr(self, name)
            if v is not None and not (math.isfinite(v) and v >= 0):
                raise ScenarioError(f"simulation joint gain {name} must be a finite number >= 0, got {v}")


@dataclass(frozen=True)
class SimulationParams:
    """How to simulate a walk (every field is a key of the scenario's ``[simulation]`` table).

    Attributes:
        timestep: physics step [s] (1-2 ms).
        control_dt: how often the servo set-points are updated [s] (200 Hz, the walk's own
            control rate; the PD law itself runs inside MuJoCo at every step).
        kp, kd: default pgain [N m/rad] and dgain [N m s/rad] of every joint servo, for a robot
            whose weight torque ``M g h`` (total mass × g × standing CoM height) is at most
            :data:`GAIN_REFERENCE_NM` (the thesis' Robovie-X class: 2.1 N m; passo-mini 3.6 N m).
        scale_gains: multiply the default ``kp``/``kd`` (not the per-joint overrides) by
            ``M g h / GAIN_REFERENCE_NM`` for a heavier robot: the servos' stiffness against
            gravity then stays the same fraction of the load, e.g. Talos (90 kg, 804 N m)
            gets kp ≈ 2,400 N m/rad. Without it a life-size humanoid falls standing still.
        torque_limit: default torque limit [N m]; ``None`` uses each joint's URDF effort limit.
        joints: per-joint overrides ``{joint: JointGains | {"kp", "kd", "effort"}}``.
        armature: reflected rotor inertia added to every joint [kg m^2].
        joint_damping: viscous joint friction [N m s/rad].
        friction: sliding, torsional and rolling friction of the robot-floor contacts.
        solref: MuJoCo contact ``(timeconst [s], dampratio)``.
        solimp: MuJoCo contact impedance ``(dmin, dmax, width [m], midpoint, power)``.
        feedforward: ``"torque"`` (inverse dynamics of the plan with the contact wrench split
            over the support feet), ``"velocity"`` (planned joint rates only) or ``"none"``.
        stabilizer: ``"auto"`` (the default: ``"dcm"`` for a robot whose weight torque exceeds
            :data:`GAIN_REFERENCE_NM`, a life-size one, ``"off"`` for a small one — see
            :meth:`stabilizer_for`), ``"dcm"`` (ankle feedback of the measured centre of
            pressure towards a ZMP that also corrects the divergent component of motion,
            Englsberger et al. 2015), ``"zmp"`` (the same towards the planned ZMP moved by the
            CoM error) or ``"off"``.
        stabilizer_gain: ZMP feedback gain [rad/(m s)].
        dcm_gain: DCM feedback gain k in ``p = p_ref + (1 + k/omega)(xi - xi_ref)`` [1/s].
        stabilizer_max_rad: bound on the ankle correction [rad].
        stabilizer_dt: update interval of the stabilizer [s] (its leaky integrator is slow,
            ~0.5 s, so 100 Hz is plenty and keeps the run well above realtime).
        settle_time: time the first tick is held before the trajectory plays [s].
        hold_time: time the last tick is held after the trajectory ends [s].
        fall_height_fraction: a fall when the base is lower than this fraction of its planned
            height above the floor.
        fall_tilt_rad: a fall when the base tilts further than this from its planned attitude.
        goal_tolerance_m: how far the simulated final stance may end from the planned one [m];
            further, and the run's ``status`` is ``"off_plan"`` (``passo simulate`` exits 1).
        obstacles: world obstacles as merged octree ``"boxes"`` (conservative: voxels inflate
            obstacles by up to one cell), convex pieces of the ``"mesh"`` (the true surfaces),
            ``"auto"`` (the mesh when the world has one, else the boxes) or ``"none"``.
        sample_dt: interval of the recorded measurements [s].
        render: render keyframes (offscreen, OSMesa).
        keyframes: how many keyframes.
        image_size: ``(width, height)`` of a keyframe [px].
    """

    timestep: float = 0.001
    control_dt: float = 0.005
    kp: float = 12.0
    kd: float = 0.15
    scale_gains: bool = True
    torque_limit: float | None = None
    joints: Mapping[str, JointGains] = field(default_factory=dict)
    armature: float = 0.005
    joint_damping: float = 0.01
    friction: tuple[float, float, float] = (1.0, 0.005, 0.0001)
    solref: tuple[float, float] = (0.005, 1.0)
    solimp: tuple[float, float, float, float, float] = (0.9, 0.95, 0.001, 0.5, 2.0)
    feedforward: str = "torque"
    stabilizer: str = "auto"
    stabilizer_gain: float = 2.0
    dcm_gain: float = 1.0
    stabilizer_max_rad: float = 0.15
    stabilizer_dt: float = 0.01
    settle_time: float = 0.3
    hold_time: float = 1.0
    fall_height_fraction: float = 0.6
    fall_tilt_rad: float = 0.7
    goal_tolerance_m: float = 0.05
    obstacles: str = "auto"
    sample_dt: float = 0.01
    render: bool = True
    keyframes: int = 6
    image_size: tuple[int, int] = (400, 300)

    def __post_init__(self) -> None:
        def positive(name: str, lo_ok: bool = False) -> None:
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and math.isfinite(v) and (v >= 0 if lo_ok else v > 0)):
                raise ScenarioError(f"simulation.{name} must be a finite number {'>=' if lo_ok else '>'} 0, got {v!r}")

        for n in ("timestep", "control_dt", "sample_dt", "stabilizer_dt", "fall_tilt_rad", "fall_height_fraction",
                  "goal_tolerance_m"):
            positive(n)
        for n in ("kp", "kd", "armature", "joint_damping", "stabilizer_gain", "dcm_gain",
                  "stabilizer_max_rad", "settle_time", "hold_time"):
            positive(n, lo_ok=True)
        for n in ("scale_gains", "render"):
            if not isinstance(getattr(self, n), bool):
                raise ScenarioError(f"simulation.{n} must be true or false, got {getattr(self, n)!r}")
        if self.timestep > 0.01:
            raise ScenarioError(f"simulation.timestep {self.timestep} s is too coarse for contacts; use 0.001-0.002")
        if self.torque_limit is not None:
            positive("torque_limit")
        if self.fall_height_fraction >= 1:
            raise ScenarioError("simulation.fall_height_fraction must be < 1 (a fraction of the planned base height)")
        for n, allowed in (("feedforward", FEEDFORWARD_MODES), ("stabilizer", STABILIZERS),
                           ("obstacles", OBSTACLE_SOURCES)):
            if getattr(self, n) not in allowed:
                raise ScenarioError(f"simulation.{n} must be one of {', '.join(allowed)}; got {getattr(self, n)!r}")
        if len(self.friction) != 3 or len(self.solref) != 2 or len(self.solimp) != 5:
            raise ScenarioError("simulation.friction needs 3 numbers, solref 2, solimp 5")
        if self.solref[0] < 2 * self.timestep:
            raise ScenarioError(
                f"simulation.solref time constant {self.solref[0]} s must be at least twice the timestep "
                f"({self.timestep} s), or contacts become unstable"
            )
        if int(self.keyframes) < 0 or len(self.image_size) != 2 or min(self.image_size) < 16:
            raise ScenarioError("simulation.keyframes must be >= 0 and image_size two sizes >= 16 px")
        gains = {}
        for joint, g in dict(self.joints).items():
            if isinstance(g, JointGains):
                gains[joint] = g
            elif isinstance(g, Mapping):
                unknown = set(g) - {"kp", "kd", "effort"}
                if unknown:
                    raise ScenarioError(
                        f"simulation.joints.{joint}: unknown key(s) {', '.join(sorted(unknown))}; known: kp, kd, effort"
                    )
                gains[joint] = JointGains(**{k: float(v) for k, v in g.items()})
            else:
                raise ScenarioError(f"simulation.joints.{joint} must be a table with kp, kd, effort")
        object.__setattr__(self, "joints", gains)
        for n in ("friction", "solref", "solimp", "image_size"):
            object.__setattr__(self, n, tuple(getattr(self, n)))

    @classmethod
    def from_dict(cls, table: Mapping[str, Any] | None) -> SimulationParams:
        """Build from a scenario's ``[simulation]`` table; unknown keys are an error naming them."""
        table = dict(table or {})
        known = [f.name for f in fields(cls)]
        unknown = sorted(set(table) - set(known))
        if unknown:
            raise ScenarioError(
                f"unknown key(s) in [simulation]: {', '.join(unknown)}; known keys: {', '.join(known)}"
            )
        return cls(**table)

    def to_dict(self) -> dict[str, Any]:
        """The parameters as plain JSON-able data."""
        out: dict[str, Any] = {}
        for f in fields(self):
            v = getattr(self, f.name)
            if f.name == "joints":
                v = {j: {k: getattr(g, k) for k in ("kp", "kd", "effort") if getattr(g, k) is not None}
                     for j, g in v.items()}
            elif isinstance(v, tuple):
                v = list(v)
            out[f.name] = v
        return out

    def gains_for(self, joint: str, urdf_effort: float, scale: float = 1.0) -> tuple[float, float, float]:
        """``(kp, kd, effort)`` of one joint, after the per-joint overrides; ``scale`` multiplies
        the default gains (see ``scale_gains``)."""
        g = self.joints.get(joint, JointGains())
        effort = g.effort if g.effort is not None else (
            self.torque_limit if self.torque_limit is not None else urdf_effort)
        if not (math.isfinite(effort) and effort > 0):
            raise ScenarioError(
                f"joint {joint!r} has no usable torque limit (URDF effort {urdf_effort}); "
                "set simulation.torque_limit or simulation.joints.<joint>.effort"
            )
        return (g.kp if g.kp is not None else scale * self.kp,
                g.kd if g.kd is not None else scale * self.kd, float(effort))

    def stabilizer_for(self, weight_torque: float) -> str:
        """The stabilizer mode run for a robot of weight torque ``M g h`` [N m].

        ``"auto"`` picks what measured best (docs/simulation.md): on the small built-in robots
        the plan alone lands closest (passo-mini 1.6 mm with "off", 3.5 mm with "dcm";
        Robovie-X's room walk 4.6 mm "off", 20 mm and a forearm on the furniture with "dcm"),
        while G1 (a life-size robot) stays up only with "dcm".
        """
        if self.stabilizer != "auto":
            return self.stabilizer
        return "dcm" if weight_torque > GAIN_REFERENCE_NM else "off"

    def gain_scale(self, weight_torque: float) -> float:
        """The factor on the default gains for a robot of weight torque ``M g h`` [N m]."""
        return max(1.0, weight_torque / GAIN_REFERENCE_NM) if self.scale_gains else 1.0
