"""The errors a user can cause, and how to fix them.

Every error passo raises on purpose is a :class:`PassoError`. Its message says what was wrong
and how to fix it; the CLI prints it on one line to stderr and exits with status 2. Subclasses
carry the facts as attributes (``FrameNotFound.available`` lists the frames that do exist) so
that code can react without parsing messages. Wrap a dependency's exception with
``raise SomePassoError(...) from e``.

Subpackages add their own subclasses here, grouped by concept, so there is one tree to read.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence


class PassoError(Exception):
    """Root of every error a user can cause."""


# --- input files and arguments -------------------------------------------------------------


class InputError(PassoError):
    """A file, argument or option is not what passo can use."""


class FileMissing(InputError):
    """A file the user named does not exist."""

    def __init__(self, path: object, what: str = "file", searched: Sequence[object] = ()) -> None:
        self.path = str(path)
        self.searched = [str(s) for s in searched]
        msg = f"{what} not found: {self.path}"
        if self.searched:
            msg += " (searched: " + ", ".join(self.searched) + ")"
        msg += "; check the path"
        super().__init__(msg)


class UnsupportedFormat(InputError):
    """A file's extension or content is of a kind passo does not read."""

    def __init__(self, path: object, supported: Iterable[str], what: str = "file") -> None:
        self.path = str(path)
        self.supported = sorted(supported)
        super().__init__(
            f"unsupported {what} format: {self.path}; use one of " + ", ".join(self.supported)
        )


class InvalidArgument(InputError):
    """An argument or option has a value passo cannot use."""


class ScenarioError(InputError):
    """A scenario file is missing a key, has an unknown key, or a value of the wrong kind."""


class UnknownName(InputError):
    """A name (built-in world or robot, planner, generator, group…) is not one passo knows."""

    def __init__(self, kind: str, name: str, known: Iterable[str]) -> None:
        self.kind = kind
        self.name = name
        self.known = sorted(known)
        super().__init__(f"unknown {kind} {name!r}; known: " + ", ".join(self.known))


class OutputError(PassoError):
    """An output cannot be written (directory not writable, a file in the way)."""


# --- the world -----------------------------------------------------------------------------


class WorldError(PassoError):
    """A world (mesh, octree, floor map) cannot be built or used."""


class MeshError(WorldError):
    """A mesh file is empty, corrupt or has invalid vertices."""


class OctreeError(WorldError):
    """An OctoMap file is truncated or corrupt, or an octree operation is invalid."""


class ResourceLimit(WorldError):
    """An operation would need more memory or time than is reasonable (estimated first)."""


class SdfError(WorldError):
    """An SDF file is malformed, of an unsupported version, or names what cannot be found."""


# --- the robot -----------------------------------------------------------------------------


class RobotError(PassoError):
    """A robot description cannot be loaded or used."""


class URDFError(RobotError):
    """A URDF or xacro file is malformed or inconsistent."""


class PackageNotFound(RobotError):
    """A ``package://NAME/...`` URI names a package that is on no search path."""

    def __init__(self, package: str, searched: Sequence[object]) -> None:
        self.package = package
        self.searched = [str(s) for s in searched]
        super().__init__(
            f"package {package!r} not found (searched: "
            + (", ".join(self.searched) or "nothing")
            + "); add its parent folder with --package-path DIR or ROS_PACKAGE_PATH"
        )


class NotAHumanoid(RobotError):
    """The robot does not have what passo needs of a humanoid (two legs with feet)."""


class FrameNotFound(RobotError):
    """A frame, link or joint name that the model does not have."""

    def __init__(self, name: str, available: Iterable[str], kind: str = "frame") -> None:
        self.name = name
        self.available = sorted(available)
        shown = self.available[:40]
        more = "" if len(self.available) <= 40 else f", … ({len(self.available)} in all)"
        super().__init__(f"{kind} {name!r} not found; the model has: " + ", ".join(shown) + more)


# --- planning ------------------------------------------------------------------------------


class PlanningError(PassoError):
    """A planning problem is ill-posed (not: a planner that found no path, which is a status)."""


class StartInCollision(PlanningError):
    """The start is in collision; names what collides."""

    def __init__(self, what: str, colliding: Sequence[str] = ()) -> None:
        self.colliding = list(colliding)
        msg = f"start is in collision: {what}"
        if self.colliding:
            msg += " (" + ", ".join(self.colliding) + ")"
        msg += "; move the start to free space"
        super().__init__(msg)


class GoalInCollision(PlanningError):
    """The goal is in collision; names what collides."""

    def __init__(self, what: str, colliding: Sequence[str] = ()) -> None:
        self.colliding = list(colliding)
        msg = f"goal is in collision: {what}"
        if self.colliding:
            msg += " (" + ", ".join(self.colliding) + ")"
        msg += "; move the goal to free space"
        super().__init__(msg)


class OutOfBounds(PlanningError):
    """A start, goal or state lies outside the map or the state space bounds."""


class Unreachable(PlanningError):
    """A target (step, foot pose, goal) cannot be reached by the robot."""


# --- walking and simulation ----------------------------------------------------------------


class WalkingError(PassoError):
    """A walk cannot be generated (bad timing, a step the legs cannot reach)."""


class TrajectoryError(PassoError):
    """A trajectory file does not match the robot (columns, joints, times)."""


class SimulationError(PassoError):
    """The physics simulation cannot be built or run (MuJoCo rejected the model…)."""


class ViewerError(PassoError):
    """The web viewer cannot start (port in use, bad directory)."""


class StepUnreachable(WalkingError):
    """A footstep the legs cannot reach while walking; names the step, the legs and the time."""

    def __init__(self, message: str, *, step: int, sides: Sequence[str] = (), time: float = float("nan"),
                 cause: str = "reach") -> None:
        self.step = int(step)
        self.sides = list(sides)
        self.time = float(time)
        self.cause = cause  # "reach" (out of reach or limits) or "foot_roll" (a leg without ankle roll)
        super().__init__(message)
