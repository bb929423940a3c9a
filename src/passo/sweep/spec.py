"""Sweep specifications (TOML): robots × scenes × variants × seeds, and the jobs they expand to.

The keys (``passo sweep --example`` prints a runnable spec; docs/sweep.md explains each)::

    name = "example"            # the sweep's name (report title)
    seed = 0                    # base seed: every scene seed is drawn from it
    seeds = 3                   # N (seeds 0 … N-1) or a list of seeds
    robots = ["passo-mini", "robovie-x"]   # built-in names or URDF/xacro files
    simulate = true             # each job ends with the MuJoCo run
    goal_tolerance = 0.15       # [m] a simulated final stance further from the goal fails

    [[scenes]]                  # one table per scene family (passo.sweep.scenes)
    generator = "clutter"       # clutter | corridor | rooms | world
    name = "clutter"            # optional label (default: the generator's name)
    distance = 1.0              # … the generator's own parameters

    [[variants]]                # optional: walking/footstep parameter variants
    name = "preview"
    walking = { generator = "preview" }

    [footsteps] / [walking] / [simulation]   # shared by every job (a variant's tables win)
    [push]                      # optional disturbance: impulse [N s], window (fractions of the walk)

A job is one robot on one scene (a scene family and a seed) with one variant. The scene
depends on the family, the seed and the base seed only, so every robot and variant walks the
very same scene.
"""

from __future__ import annotations

import hashlib
import math
import sys
import zlib
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from passo.errors import FileMissing, ScenarioError
from passo.sweep.scenes import GENERATORS, Scene, generate

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

TOP_KEYS = ("name", "seed", "seeds", "robots", "simulate", "goal_tolerance", "scenes", "variants",
            "footsteps", "walking", "simulation", "push")
DEFAULT_FOOTSTEPS = {"until_first_solution": True, "time_limit": 30.0}
"""ARA*'s first solution: the same plan on every machine however loaded (a time-cut anytime search is not)."""
DEFAULT_SIMULATION = {"render": False, "keyframes": 0}

EXAMPLE = """# passo sweep example.toml -o sweep-out   (a few minutes on a 2-core machine)
name = "example"
seed = 0
seeds = 2                        # seeds 0 and 1
robots = ["passo-mini", "robovie-x"]
simulate = true
goal_tolerance = 0.15            # [m]

[[scenes]]
generator = "clutter"            # boxes on a floor, a route guaranteed
size = [2.0, 2.0]                # [m]
density = 0.08                   # fraction of the floor covered
distance = 0.5                   # [m] start to goal
clearance = 0.15                 # [m] the route's half width

[[scenes]]
generator = "corridor"           # partitions with doorways
length = 1.6
doors = 1
door_widths = [0.45, 0.6]

[footsteps]
until_first_solution = true      # the first ARA* plan: the same on every machine

[simulation]
render = false

[push]                           # remove this table for undisturbed walks
impulse = 0.2                    # [N s], horizontal, in a random direction
window = [0.3, 0.7]              # when, as fractions of the walk
"""


@dataclass(frozen=True)
class SceneFamily:
    """One ``[[scenes]]`` table: a generator and its parameters."""

    name: str
    generator: str
    params: dict[str, Any]


@dataclass(frozen=True)
class Variant:
    """One ``[[variants]]`` table: footstep/walking/simulation keys added to the shared ones."""

    name: str
    footsteps: dict[str, Any] = field(default_factory=dict)
    walking: dict[str, Any] = field(default_factory=dict)
    simulation: dict[str, Any] = field(default_factory=dict)


@dataclass(frozen=True)
class SweepSpec:
    """A parsed sweep specification (module docstring)."""

    name: str
    seed: int
    seeds: tuple[int, ...]
    robots: tuple[str, ...]
    scenes: tuple[SceneFamily, ...]
    variants: tuple[Variant, ...]
    simulate: bool = True
    goal_tolerance: float = 0.15
    footsteps: dict[str, Any] = field(default_factory=dict)
    walking: dict[str, Any] = field(default_factory=dict)
    simulation: dict[str, Any] = field(default_factory=dict)
    push: dict[str, Any] | None = None
    text: str = ""

    @property
    def digest(self) -> str:
        """A short hash of the spec's content (a results folder belongs to one spec)."""
        return hashlib.sha256(self.text.encode()).hexdigest()[:16]


@dataclass(frozen=True)
class Job:
    """One robot walking one scene with one variant (all a worker needs, as plain data).

    Attributes:
        job_id: ``robot.scene.variant.sSEED``. index: position in the sweep.
        scenario_toml, world_obj: the scene's files (:mod:`passo.sweep.scene_files`).
        push: ``{"impulse", "fraction", "angle"}`` of the disturbance, or ``None``.
    """

    job_id: str
    index: int
    robot: str
    scene: str
    generator: str
    variant: str
    seed: int
    scene_seed: int
    scenario_toml: str
    world_obj: str | None
    simulate: bool
    goal_tolerance: float
    push: dict[str, float] | None = None

    @property
    def config(self) -> str:
        """The configuration a success rate is counted over: robot × scene family × variant."""
        return f"{self.robot} · {self.scene} · {self.variant}"


def _table(doc: Mapping[str, Any], key: str, origin: str) -> dict[str, Any]:
    v = doc.get(key, {})
    if not isinstance(v, Mapping):
        raise ScenarioError(f"{origin}: {key} must be a table, got {v!r}")
    return dict(v)


def _robot(source: Any, base: Path, origin: str) -> str:
    if not isinstance(source, str) or not source:
        raise ScenarioError(f"{origin}: robots must be built-in names or URDF files, got {source!r}")
    p = base / Path(source).expanduser()
    return str(p.resolve()) if p.exists() else source


def spec_from_text(text: str, *, base_dir: Path | str = ".", origin: str = "sweep spec") -> SweepSpec:
    """Parse a sweep spec (module docstring).

    Raises:
        ScenarioError: not TOML, an unknown or missing key, a bad value.
    """
    base = Path(base_dir).resolve()
    try:
        doc = tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        raise ScenarioError(f"{origin}: not a valid TOML file ({e}); `passo sweep --example` prints one") from e
    unknown = sorted(set(doc) - set(TOP_KEYS))
    if unknown:
        raise ScenarioError(f"{origin}: unknown key(s) {', '.join(unknown)}; the keys: {', '.join(TOP_KEYS)}")
    for key in ("robots", "scenes"):
        if not doc.get(key):
            raise ScenarioError(f"{origin}: needs {key!r}; `passo sweep --example` prints a spec")
    seeds_v = doc.get("seeds", 1)
    if isinstance(seeds_v, int) and not isinstance(seeds_v, bool) and seeds_v >= 1:
        seeds = tuple(range(seeds_v))
    elif isinstance(seeds_v, list) and seeds_v and all(isinstance(s, int) for s in seeds_v):
        seeds = tuple(dict.fromkeys(seeds_v))
    else:
        raise ScenarioError(f"{origin}: seeds is a count ≥ 1 or a list of integers, got {seeds_v!r}")
    robots = doc["robots"]
    if isinstance(robots, str):
        robots = [robots]
    families = []
    for k, t in enumerate(doc["scenes"]):
        if not isinstance(t, Mapping) or "generator" not in t:
            raise ScenarioError(f"{origin}: [[scenes]] #{k + 1} needs generator = one of {', '.join(GENERATORS)}")
        params = {a: b for a, b in t.items() if a not in ("generator", "name")}
        if t["generator"] == "world" and isinstance(params.get("source"), str):
            p = base / Path(params["source"]).expanduser()
            if p.exists():
                params["source"] = str(p.resolve())
        families.append(SceneFamily(str(t.get("name", t["generator"])), str(t["generator"]), params))
        generate(families[-1].generator, 0, params)  # a bad parameter is an error now, not per job
    names = [f.name for f in families]
    if len(set(names)) != len(names):
        raise ScenarioError(f"{origin}: two [[scenes]] have the same name; give each a name = …")
    variants = []
    for k, t in enumerate(doc.get("variants", [{"name": "default"}])):
        extra = sorted(set(t) - {"name", "footsteps", "walking", "simulation"})
        if extra:
            raise ScenarioError(f"{origin}: [[variants]] #{k + 1} has unknown key(s) {', '.join(extra)}; "
                                "it can have name, footsteps, walking, simulation")
        variants.append(Variant(str(t.get("name", f"v{k}")), _table(t, "footsteps", origin),
                                _table(t, "walking", origin), _table(t, "simulation", origin)))
    push = doc.get("push")
    if push is not None:
        bad = sorted(set(push) - {"impulse", "window"})
        window = push.get("window", [0.3, 0.7])
        if bad or not (0.0 <= window[0] <= window[1] <= 1.0) or not push.get("impulse", 0) > 0:
            raise ScenarioError(f"{origin}: [push] has impulse > 0 [N s] and window = [a, b] with "
                                f"0 ≤ a ≤ b ≤ 1; got {dict(push)!r}")
        push = {"impulse": float(push["impulse"]), "window": [float(window[0]), float(window[1])]}
    tol = doc.get("goal_tolerance", 0.15)
    if not (isinstance(tol, (int, float)) and math.isfinite(tol) and tol > 0):
        raise ScenarioError(f"{origin}: goal_tolerance must be a distance > 0 [m], got {tol!r}")
    spec = SweepSpec(str(doc.get("name", "sweep")), int(doc.get("seed", 0)), seeds,
                     tuple(_robot(r, base, origin) for r in robots), tuple(families), tuple(variants),
                     bool(doc.get("simulate", True)), float(tol), _table(doc, "footsteps", origin),
                     _table(doc, "walking", origin), _table(doc, "simulation", origin), push, text)
    jobs(spec, check=True)
    return spec


def load_spec(path: str | Path) -> SweepSpec:
    """Read a sweep spec file (relative paths in it start at its folder)."""
    p = Path(path)
    if not p.is_file():
        raise FileMissing(p, "sweep spec")
    return spec_from_text(p.read_text(), base_dir=p.parent, origin=str(p))


def scene_seed(spec: SweepSpec, family: SceneFamily, seed: int) -> int:
    """The seed of a scene: from the base seed, the family's name and the job seed only."""
    ss = np.random.SeedSequence([spec.seed & 0xFFFFFFFF, zlib.crc32(family.name.encode()), seed & 0xFFFFFFFF])
    return int(ss.generate_state(1)[0])


def scene_of(spec: SweepSpec, family: SceneFamily, seed: int) -> Scene:
    """The scene a family draws for a seed."""
    return generate(family.generator, scene_seed(spec, family, seed), family.params)


def jobs(spec: SweepSpec, *, check: bool = False) -> list[Job]:
    """Every job of the sweep, in a fixed order (robots, scenes, variants, seeds).

    ``check=True`` builds each scenario once through the scenario reader (a bad footstep or
    walking key is an error before any job runs) without generating every scene.
    """
    from passo.scenario import scenario_from_dict
    from passo.sweep.scene_files import scene_document, toml_dumps, world_obj

    out: list[Job] = []
    cache: dict[tuple[str, int], tuple[Scene, str | None]] = {}
    for robot in spec.robots:
        rname = Path(robot).stem if robot.endswith((".urdf", ".xacro")) else robot
        for fam in spec.scenes:
            for var in spec.variants:
                for seed in spec.seeds:
                    key = (fam.name, seed)
                    if key not in cache:
                        sc = scene_of(spec, fam, seed)
                        cache[key] = (sc, None if check else world_obj(sc))
                    scene, obj = cache[key]
                    sim = {**DEFAULT_SIMULATION, **spec.simulation, **var.simulation} if spec.simulate else None
                    job_id = f"{rname}.{fam.name}.{var.name}.s{seed}"
                    doc = scene_document(scene, robot, name=job_id, seed=seed,
                                         footsteps={**DEFAULT_FOOTSTEPS, **spec.footsteps, **var.footsteps},
                                         walking={**spec.walking, **var.walking}, simulation=sim)
                    if check:
                        scenario_from_dict(doc, origin=f"sweep job {job_id}")
                        return []
                    push = None
                    if spec.push is not None and spec.simulate:
                        rng = np.random.default_rng([scene_seed(spec, fam, seed), zlib.crc32(job_id.encode())])
                        push = {"impulse": spec.push["impulse"],
                                "fraction": round(float(rng.uniform(*spec.push["window"])), 4),
                                "angle": round(float(rng.uniform(-math.pi, math.pi)), 4)}
                    out.append(Job(job_id, len(out), robot, fam.name, fam.generator, var.name, seed,
                                   scene.seed, toml_dumps(doc), obj, spec.simulate,
                                   spec.goal_tolerance, push))
    return out
