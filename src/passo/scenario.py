"""Scenario files (TOML): the "launch file" of a whole run (thesis §5.10, §10.3).

The minimum a user writes (DESIGN.md)::

    start = [0.0, 0.0, 0.0]          # x [m], y [m], yaw [rad] of the robot's stance
    goal  = [2.0, 1.0, 1.57]

    [world]
    source = "willowgarage.dae"      # mesh, OctoMap .bt, Gazebo SDF file / model folder, built-in name

    [robot]
    source = "robovie-x"             # URDF, xacro or built-in robot name

Optional tables carry everything else, each key with a default: ``[footsteps]``
(:class:`passo.footsteps.FootstepPlannerParams`), ``[walking]``
(:class:`passo.walking.WalkingParams`), ``[simulation]`` (its presence asks for a physics run;
``enabled = false`` keeps the table without running it; the other keys are
:class:`passo.simulation.SimulationParams`), ``[output]``. An unknown key is an error that names
it and the keys it could be; a missing key is an error that names it and shows the example.
Relative file paths are relative to the scenario file. For an SDF world, ``[world]`` also takes
``model_path`` (a folder or a list: Gazebo model folders for ``model://``) and ``geometry``
(``"collision"`` or ``"visual"``).
"""

from __future__ import annotations

import difflib
import math
import os
import sys
from collections.abc import Mapping
from dataclasses import dataclass, field, fields
from pathlib import Path
from typing import Any

from passo.errors import FileMissing, InvalidArgument, PassoError, ScenarioError
from passo.validate import FINITE, NON_NEGATIVE_INT, Range, check_type, check_value
from passo.walking.params import WalkingParams

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

EXAMPLE = """start = [0.0, 0.0, 0.0]
goal  = [2.0, 1.0, 1.57]

[world]
source = "willowgarage.dae"

[robot]
source = "robovie-x"
"""

TOP_KEYS = ("start", "goal", "seed", "name", "world", "robot", "footsteps", "walking", "simulation", "output")
WORLD_KEYS = ("source", "resolution", "scale", "up", "bbox", "fill", "mark_free", "floor_resolution",
              "package_path", "model_path", "geometry")
ROBOT_KEYS = ("source", "package_path", "overrides")
OUTPUT_KEYS = ("dir", "report", "plots")


@dataclass(frozen=True)
class OutputOptions:
    """The ``[output]`` table: where the walk directory goes and what it holds.

    Attributes:
        dir: the walk directory (relative to the scenario file); the CLI's ``-o`` wins.
        report: write ``report.html``. plots: write the PNGs.
    """

    dir: str = "passo-walk"
    report: bool = True
    plots: bool = True


@dataclass(frozen=True)
class Scenario:
    """A whole run, as read from a scenario file (or built from CLI options).

    Attributes:
        start, goal: ``(x, y, yaw)`` stances [m, m, rad].
        world: ``{"source", …}`` :func:`passo.world.load_world` options (+ ``floor_resolution``,
            ``package_path``). robot: ``{"source", "package_path", "overrides"}``.
        footsteps: ``[footsteps]`` table (FootstepPlannerParams keys).
        walking: the :class:`WalkingParams`.
        simulation: ``[simulation]`` table without ``enabled``, or ``None`` (no physics run).
        output: :class:`OutputOptions`. seed: random seed. base_dir: where relative paths start.
    """

    start: tuple[float, float, float]
    goal: tuple[float, float, float]
    world: dict[str, Any]
    robot: dict[str, Any]
    footsteps: dict[str, Any] = field(default_factory=dict)
    walking: WalkingParams = field(default_factory=WalkingParams)
    simulation: dict[str, Any] | None = None
    output: OutputOptions = field(default_factory=OutputOptions)
    seed: int = 0
    name: str = ""
    base_dir: Path = field(default_factory=Path.cwd)
    source_path: Path | None = None

    def to_dict(self) -> dict[str, Any]:
        """The scenario as plain data (summary.json)."""
        return {"name": self.name, "start": list(self.start), "goal": list(self.goal),
                "world": dict(self.world), "robot": dict(self.robot), "footsteps": dict(self.footsteps),
                "walking": self.walking.to_dict(), "simulation": self.simulation,
                "output": {f.name: getattr(self.output, f.name) for f in fields(OutputOptions)},
                "seed": self.seed, "file": str(self.source_path) if self.source_path else None}


def _where(origin: str, table: str | None) -> str:
    return f"{origin}: " + (f"[{table}]" if table else "the top level")


def _check_keys(table: Mapping[str, Any], allowed: tuple[str, ...] | list[str], origin: str,
                name: str | None) -> None:
    for key in table:
        if key not in allowed:
            prefix = [a for a in allowed if key.startswith(a) or a.startswith(key)]
            close = prefix[:1] or difflib.get_close_matches(key, allowed, n=1, cutoff=0.5)
            hint = f"did you mean {close[0]!r}? " if close else ""
            raise ScenarioError(f"{_where(origin, name)} has an unknown key {key!r}; {hint}"
                                f"the keys it can have: {', '.join(allowed)}")


def _need(table: Mapping[str, Any], key: str, origin: str, name: str | None, what: str) -> Any:
    if key not in table:
        raise ScenarioError(f"{_where(origin, name)} is missing the key {key!r} ({what}); "
                            f"a scenario needs at least:\n{EXAMPLE}")
    return table[key]


def _pose(value: Any, key: str, origin: str) -> tuple[float, float, float]:
    ok = isinstance(value, (list, tuple)) and len(value) == 3 and all(
        isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v) for v in value)
    if not ok:
        raise ScenarioError(f"{origin}: {key} must be [x, y, yaw] (three numbers [m, m, rad]), got {value!r}")
    return float(value[0]), float(value[1]), float(value[2])


def _table(doc: Mapping[str, Any], key: str, origin: str) -> dict[str, Any] | None:
    if key not in doc:
        return None
    value = doc[key]
    if not isinstance(value, Mapping):
        raise ScenarioError(f"{origin}: {key} must be a table ([{key}]), got {value!r}")
    return dict(value)


#: What each ``[world]`` value must be (the same checks as ``load_world``'s, made on load).
WORLD_RANGES = {"resolution": Range(lo=0.0, lo_open=True, unit="m"),
                "scale": Range(lo=0.0, lo_open=True, none_ok=True),
                "floor_resolution": Range(lo=0.0, lo_open=True, unit="m")}


def _check_world_values(world: Mapping[str, Any], origin: str) -> None:
    """Type, range and finiteness of the ``[world]`` table's values (ScenarioError)."""
    where = f"{origin}: [world] "
    for key, rng in WORLD_RANGES.items():
        if key in world:
            check_value(world[key], where + key, rng, ScenarioError)
    for key in ("fill", "mark_free"):
        if key in world:
            check_type(world[key], where + key, bool, "true or false", ScenarioError)
    if "up" in world and world["up"] not in ("z", "y"):
        raise ScenarioError(f"{where}up must be \"z\" or \"y\", got {world['up']!r}")
    if world.get("bbox") is not None:
        box = world["bbox"]
        if not isinstance(box, list) or len(box) != 6:
            raise ScenarioError(f"{where}bbox must be [xmin, ymin, zmin, xmax, ymax, zmax] (six numbers "
                                f"[m]), got {box!r}")
        for i, v in enumerate(box):
            check_value(v, f"{where}bbox[{i}]", FINITE, ScenarioError)


def _resolve_source(source: Any, base: Path, what: str, origin: str) -> str:
    if not isinstance(source, str) or not source:
        raise ScenarioError(f"{origin}: [{what}] source must be a file path or a built-in name, got {source!r}")
    p = Path(source).expanduser()
    if not p.is_absolute() and (base / p).exists():
        return str((base / p).resolve())
    return str(p) if p.is_absolute() else source


def _paths(value: Any, base: Path, key: str, origin: str) -> list[str]:
    items = [value] if isinstance(value, str) else value
    if not isinstance(items, list) or not all(isinstance(v, str) for v in items):
        raise ScenarioError(f"{origin}: {key} must be a folder or a list of folders, got {value!r}")
    return [str((base / Path(v).expanduser()).resolve()) for v in items]


def scenario_from_dict(doc: Mapping[str, Any], *, base_dir: str | os.PathLike[str] = ".",
                       origin: str = "scenario", source_path: Path | None = None) -> Scenario:
    """A :class:`Scenario` from parsed TOML (see the module docstring for the keys).

    Raises:
        ScenarioError: a missing or unknown key, or a value of the wrong kind.
    """
    base = Path(base_dir).resolve()
    _check_keys(doc, TOP_KEYS, origin, None)
    start = _pose(_need(doc, "start", origin, None, "x [m], y [m], yaw [rad] of the start stance"), "start", origin)
    goal = _pose(_need(doc, "goal", origin, None, "x [m], y [m], yaw [rad] of the goal stance"), "goal", origin)
    world = _table(doc, "world", origin)
    if world is None:
        _need(doc, "world", origin, None, "a [world] table with source = mesh, .bt or built-in world")
    robot = _table(doc, "robot", origin)
    if robot is None:
        _need(doc, "robot", origin, None, "a [robot] table with source = URDF, xacro or built-in robot")
    assert world is not None and robot is not None
    _check_keys(world, WORLD_KEYS, origin, "world")
    _check_keys(robot, ROBOT_KEYS, origin, "robot")
    world["source"] = _resolve_source(_need(world, "source", origin, "world", "mesh, .bt or built-in world name"),
                                      base, "world", origin)
    robot["source"] = _resolve_source(_need(robot, "source", origin, "robot", "URDF, xacro or built-in robot name"),
                                      base, "robot", origin)
    for t in (world, robot):
        if "package_path" in t:
            t["package_path"] = _paths(t["package_path"], base, "package_path", origin)
    if "model_path" in world:  # SDF worlds: folders of Gazebo models for model:// URIs
        world["model_path"] = _paths(world["model_path"], base, "model_path", origin)
    _check_world_values(world, origin)
    if "overrides" in robot:
        check_type(robot["overrides"], f"{origin}: [robot] overrides", str,
                   "the path of an overrides TOML file", ScenarioError)
        robot["overrides"] = str((base / robot["overrides"]).resolve())

    footsteps = _table(doc, "footsteps", origin) or {}
    from passo.footsteps import FootstepPlannerParams

    _check_keys(footsteps, [f.name for f in fields(FootstepPlannerParams)], origin, "footsteps")
    try:
        # clearance = "auto" (the default) is resolved against the robot by the pipeline
        FootstepPlannerParams(**{k: v for k, v in footsteps.items() if not (k == "clearance" and v == "auto")})
    except (TypeError, PassoError) as e:
        raise ScenarioError(f"{origin}: [footsteps] {e}") from e

    walking_t = _table(doc, "walking", origin) or {}
    _check_keys(walking_t, WalkingParams.field_names(), origin, "walking")
    if "placement_weights" in walking_t:
        walking_t["placement_weights"] = tuple(walking_t["placement_weights"])
    try:
        walking = WalkingParams(**walking_t)
    except (TypeError, PassoError) as e:
        raise ScenarioError(f"{origin}: [walking] {e}") from e

    sim = _table(doc, "simulation", origin)
    if sim is not None:
        enabled = sim.pop("enabled", True)
        if not isinstance(enabled, bool):
            raise ScenarioError(f"{origin}: [simulation] enabled must be true or false, got {enabled!r}")
        from passo.simulation import SimulationParams

        try:
            SimulationParams.from_dict(sim)
        except PassoError as e:
            raise ScenarioError(f"{origin}: [simulation] {e}") from e
        if not enabled:
            sim = None

    out_t = _table(doc, "output", origin) or {}
    _check_keys(out_t, OUTPUT_KEYS, origin, "output")
    try:
        output = OutputOptions(**out_t)
    except TypeError as e:  # pragma: no cover - keys are checked above
        raise ScenarioError(f"{origin}: [output] {e}") from e
    if not isinstance(output.dir, str) or not isinstance(output.report, bool) or not isinstance(output.plots, bool):
        raise ScenarioError(f"{origin}: [output] dir is a path, report and plots are true/false; got {out_t!r}")
    if not Path(output.dir).is_absolute():
        output = OutputOptions(str(base / output.dir), output.report, output.plots)

    seed = check_value(doc.get("seed", 0), f"{origin}: seed", NON_NEGATIVE_INT, ScenarioError)
    if not isinstance(doc.get("seed", 0), int):
        raise ScenarioError(f"{origin}: seed must be an integer ≥ 0, got {doc.get('seed')!r}")
    name = check_type(doc.get("name", source_path.stem if source_path else "walk"), f"{origin}: name",
                      str, "a string", ScenarioError)
    return Scenario(start, goal, world, robot, footsteps, walking, sim, output, seed, str(name), base,
                    source_path)


def load_scenario(path: str | os.PathLike[str]) -> Scenario:
    """Read a scenario file.

    Raises:
        FileMissing: no such file. ScenarioError: not TOML, or a missing/unknown/bad key.
    """
    p = Path(path)
    if not p.is_file():
        raise FileMissing(p, "scenario file")
    try:
        doc = tomllib.loads(p.read_text())
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as e:
        raise ScenarioError(f"{p}: not a valid TOML file ({e}); a scenario looks like:\n{EXAMPLE}") from e
    return scenario_from_dict(doc, base_dir=p.parent, origin=str(p), source_path=p.resolve())


def scenario_from_options(world: str, robot: str, start: tuple[float, float, float],
                          goal: tuple[float, float, float], *, package_paths: list[str] | None = None,
                          simulate: bool = False, seed: int = 0, out_dir: str = "passo-walk",
                          walking: WalkingParams | None = None) -> Scenario:
    """The scenario ``passo walk --world W --robot R --start … --goal …`` stands for."""
    if not world or not robot:
        raise InvalidArgument("passo walk needs a SCENARIO.toml or both --world W and --robot R")
    w: dict[str, Any] = {"source": _resolve_source(world, Path.cwd(), "world", "--world")}
    r: dict[str, Any] = {"source": _resolve_source(robot, Path.cwd(), "robot", "--robot")}
    if package_paths:
        r["package_path"] = [str(Path(p).resolve()) for p in package_paths]
    return Scenario(start, goal, w, r, {}, walking or WalkingParams(), {} if simulate else None,
                    OutputOptions(str(Path(out_dir).resolve())), seed, "walk")
