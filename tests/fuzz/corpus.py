"""The hostile-input corpus: bad or hostile inputs for every command, each with the outcome the
README's contract promises — the documented exit code, exactly one line on stderr (progress
off: ``PASSO_QUIET=1``), no output file and no temporary left behind.

:func:`cases` builds the corpus (every case has a ``setup`` that writes its input files into a
fresh folder); :func:`run_case` runs one through the real CLI — in this process through
:func:`passo.cli.main` (stdout and stderr captured at the file-descriptor level, so C++ noise
counts too) or in a subprocess (``python -m passo``) — and :func:`problems` says what broke the
contract. ``python tests/fuzz/run_corpus.py`` runs the whole corpus and counts the failures
(with ``PYTHONPATH`` set to any passo tree).
"""

from __future__ import annotations

import contextlib
import io
import math
import os
import random
import subprocess
import sys
import tempfile
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from pathlib import Path

SRC_MINI = "passo_mini.urdf"


@dataclass
class Case:
    """One hostile input: the command line (``{d}`` is the case's folder), what to write
    first, the exit codes allowed, and the outputs that must not exist afterwards."""

    name: str
    kind: str
    argv: list[str]
    setup: Callable[[Path], None] | None = None
    codes: tuple[int, ...] = (2,)
    outputs: tuple[str, ...] = ()
    subprocess: bool = False
    quick: bool = False
    env: dict[str, str] = field(default_factory=dict)
    #: the case exhausted the machine's memory before the fixes (``run_corpus.py --skip-hazards``
    #: counts it failed without running it on such a tree)
    hazard: bool = False


@dataclass
class Outcome:
    code: int | str
    stdout: str
    stderr: str


# --- inputs ---------------------------------------------------------------------------------


def mini_urdf_text() -> str:
    import passo.robot.builtin as builtin

    return (Path(builtin.__file__).parent / SRC_MINI).read_text()


def write_obj(path: Path, vertices: list[tuple[float, float, float]], faces: list[tuple[int, int, int]]) -> None:
    lines = [f"v {x!r} {y!r} {z!r}" for x, y, z in vertices] + [f"f {a + 1} {b + 1} {c + 1}" for a, b, c in faces]
    path.write_text("\n".join(lines) + "\n")


def box_obj(path: Path, size: float = 1.0) -> None:
    v = [(x * size, y * size, z * size) for x in (0, 1) for y in (0, 1) for z in (0, 1)]
    f = [(0, 1, 3), (0, 3, 2), (4, 6, 7), (4, 7, 5), (0, 4, 5), (0, 5, 1),
         (2, 3, 7), (2, 7, 6), (0, 2, 6), (0, 6, 4), (1, 5, 7), (1, 7, 3)]
    write_obj(path, v, f)


def _box(d: Path) -> None:
    box_obj(d / "box.obj")


def small_bt(path: Path) -> None:
    from passo.world import load_world

    w = load_world("corridor", resolution=0.1)
    w.save(path)


_BT_CACHE: dict[str, bytes] = {}


def bt_bytes() -> bytes:
    if "bt" not in _BT_CACHE:
        with tempfile.TemporaryDirectory() as t:
            small_bt(Path(t) / "c.bt")
            _BT_CACHE["bt"] = (Path(t) / "c.bt").read_bytes()
    return _BT_CACHE["bt"]


def _writer(name: str, content: str | bytes) -> Callable[[Path], None]:
    def setup(d: Path) -> None:
        p = d / name
        p.parent.mkdir(parents=True, exist_ok=True)
        if isinstance(content, bytes):
            p.write_bytes(content)
        else:
            p.write_text(content)
    return setup


def _both(*fns: Callable[[Path], None] | None) -> Callable[[Path], None]:
    def setup(d: Path) -> None:
        for f in fns:
            if f is not None:
                f(d)
    return setup


def _mkdir(name: str) -> Callable[[Path], None]:
    return lambda d: (d / name).mkdir(parents=True, exist_ok=True)


SCENARIO = """start = [0.4, 0.4, 0.0]
goal = [3.6, 0.4, 0.0]

[world]
source = "corridor"

[robot]
source = "passo-mini"
"""


def _toml_value(v: object) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, str):
        return '"' + v + '"'
    if isinstance(v, float) and math.isnan(v):
        return "nan"
    if isinstance(v, float) and math.isinf(v):
        return "inf" if v > 0 else "-inf"
    if isinstance(v, list):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{" + ", ".join(f"{k} = {_toml_value(x)}" for k, x in v.items()) + "}"
    return repr(v)


def scenario_with(table: str | None, key: str, value: object) -> str:
    """The corpus scenario with ``key = value`` set at the top level or in ``[table]``."""
    if table is None:
        lines = [ln for ln in SCENARIO.splitlines() if not ln.startswith(f"{key} =")]
        return f"{key} = {_toml_value(value)}\n" + "\n".join(lines) + "\n"
    text = SCENARIO
    if f"[{table}]" in text:
        return text.replace(f"[{table}]\n", f"[{table}]\n{key} = {_toml_value(value)}\n")
    return text + f"\n[{table}]\n{key} = {_toml_value(value)}\n"


# --- the corpus -----------------------------------------------------------------------------

BAD_NUMBERS = ("nan", "inf", "-inf", "abc", "1e400", "")
FOOT = ["footsteps", "--world", "corridor", "--robot", "passo-mini", "--start", "0.4,0.4,0",
        "--goal", "1.0,0.4,0", "-o", "plan.json"]
CHECK = ["check-pose", "--world", "corridor", "--robot", "passo-mini", "--pose", "0.4,0.4,0"]
MOTION = ["motion", "--world", "empty", "--robot", "passo-mini", "--pose", "0,0,0", "--group",
          "left_arm", "--start", "0,0,0", "--goal", "0.3,0.3,0.3", "-o", "path.json"]
MAP = ["map", "box.obj", "-o", "out.bt"]


def _with(argv: list[str], opt: str, value: str) -> list[str]:
    """``argv`` with option ``opt`` set to ``value`` (replaced if present)."""
    out = list(argv)
    if opt in out:
        out[out.index(opt) + 1] = value
        return out
    return [*out, f"{opt}={value}"]


def option_cases() -> Iterator[Case]:
    """Every numeric option of every command, given values that are not numbers, not finite
    or out of range."""
    numeric = [
        ("map", MAP, _box, ("--resolution", "--scale", "--floor-resolution"), ("0", "-1"), ("out.bt",)),
        ("map-info", ["map-info", "box.obj"], _box, ("--resolution",), ("0", "-0.05"), ()),
        ("footsteps", FOOT, None, ("--resolution", "--time-limit", "--cell-size", "--flat-tolerance"),
         ("0", "-1"), ("plan.json", "plan.png")),
        ("footsteps", FOOT, None, ("--initial-epsilon",), ("0.5", "-3"), ("plan.json", "plan.png")),
        ("footsteps", FOOT, None, ("--angle-bins",), ("0", "3", "5", "1000000000", "2.5"), ("plan.json",)),
        ("footsteps", FOOT, None, ("--margin", "--max-step-height"), ("-0.1",), ("plan.json",)),
        ("check-pose", [*CHECK, "--png", "p.png"], None, ("--resolution",), ("0", "-1"), ("p.png",)),
        ("motion", MOTION, None, ("--time-limit", "--resolution"), ("0", "-2"), ("path.json", "path.png")),
        ("robot", ["robot", "passo-mini", "--srdf", "r.srdf"], None, ("--samples",), ("0", "-5", "2.5"), ("r.srdf",)),
        ("bench", ["bench", "--problem", "narrow_passage", "--planners", "RRT", "-o", "b.log"], None,
         ("--runs", "--workers"), ("0", "-1"), ("b.log",)),
        ("bench", ["bench", "--problem", "narrow_passage", "--planners", "RRT", "-o", "b.log"], None,
         ("--time-limit",), ("0",), ("b.log",)),
        ("demo", ["demo", "-o", "demo-out", "--world-only"], None, ("--resolution",), ("0",), ("demo-out",)),
    ]
    for cmd, argv, setup, opts, extra, outs in numeric:
        for opt in opts:
            for v in (*BAD_NUMBERS, *extra):
                yield Case(f"{cmd} {opt}={v!r}", "option", _with(argv, opt, v), setup, outputs=outs,
                           quick=v in ("nan", "0"), hazard=v == "1000000000")
    for cmd, argv, outs in (("footsteps", FOOT, ("plan.json",)), ("check-pose", CHECK, ()),
                            ("motion", MOTION, ("path.json",)), ("robot", ["robot", "passo-mini", "--json"], ()),
                            ("bench", ["bench", "--problem", "narrow_passage", "-o", "b.log"], ("b.log",))):
        for v in ("-1", "1.5", "x"):
            yield Case(f"{cmd} --seed={v}", "option", [*argv, f"--seed={v}"], outputs=outs, quick=v == "-1")
    yield Case("robot --samples 1e9 (201 GiB)", "memory",
               ["robot", "passo-mini", "--srdf", "r.srdf", "--samples", "1000000000000"], outputs=("r.srdf",),
               quick=True)
    yield Case("simulate --timestep 0", "option", ["simulate", "walkdir", "--timestep", "0"], _mkdir("walkdir"))
    yield Case("simulate --kp -1", "option", ["simulate", "walkdir", "--kp=-1"], _mkdir("walkdir"))


def pose_cases() -> Iterator[Case]:
    """Poses and joint lists that are not three (or the group's count of) finite numbers."""
    bad = ("1,2", "1,2,3,4", "a,b,c", "nan,0,0", "0,inf,0", "", ",,", "1;2;3")
    for v in bad:
        yield Case(f"footsteps --start {v!r}", "pose", _with(FOOT, "--start", v), outputs=("plan.json",),
                   quick=v == "nan,0,0")
        yield Case(f"check-pose --pose {v!r}", "pose", _with(CHECK, "--pose", v))
        yield Case(f"walk --goal {v!r}", "pose", ["walk", "--world", "corridor", "--robot", "passo-mini",
                                                 "--start", "0.4,0.4,0", f"--goal={v}", "-o", "w"],
                   outputs=("w",))
    for v in ("0,0", "0,0,0,0", "x,0,0", "nan,0,0", "9,9,9"):
        yield Case(f"motion --goal {v!r}", "pose", _with(MOTION, "--goal", v), outputs=("path.json",))
    # negative coordinates are ordinary values: parsed (the pose is then off the map: exit 2)
    yield Case("footsteps --start -5,0,0 (negative, off the map)", "pose", _with(FOOT, "--start", "-5,0,0"),
               outputs=("plan.json",), quick=True)
    yield Case("check-pose --pose -50,-50,0 (far off the map)", "pose", _with(CHECK, "--pose", "-50,-50,0"),
               quick=True)
    yield Case("check-pose --pose 100,100,0 (far off the map)", "pose", _with(CHECK, "--pose", "100,100,0"))


def output_cases() -> Iterator[Case]:
    """Output paths that cannot be written: a folder, a missing folder, a wrong suffix."""
    targets = [
        ("map", MAP, "-o", _box, "out.bt"),
        ("footsteps", FOOT, "-o", None, "plan.json"),
        ("check-pose", [*CHECK, "--png", "p.png"], "--png", None, "p.png"),
        ("motion", MOTION, "-o", None, "path.json"),
        ("robot", ["robot", "passo-mini", "--srdf", "r.srdf"], "--srdf", None, "r.srdf"),
        ("bench", ["bench", "--problem", "narrow_passage", "--planners", "RRT", "--runs", "1", "-o", "b.log"],
         "-o", None, "b.log"),
    ]
    for cmd, argv, opt, setup, name in targets:
        yield Case(f"{cmd} {opt} is a folder", "output", _with(argv, opt, "adir"),
                   _both(setup, _mkdir("adir")), quick=True)
        yield Case(f"{cmd} {opt} in a missing folder", "output", _with(argv, opt, f"nope/{name}"), setup,
                   outputs=("nope",))
        yield Case(f"{cmd} {opt} with a trailing slash", "output", _with(argv, opt, "newdir/"), setup,
                   outputs=("newdir",))
    yield Case("map -o not .bt", "output", _with(MAP, "-o", "out.txt"), _box, outputs=("out.txt",))
    yield Case("map --png names a file", "output", [*MAP, "--png", "afile"], _both(_box, _writer("afile", "x")),
               outputs=("out.bt",), quick=True)
    yield Case("footsteps --png not .png", "output", [*FOOT, "--png", "p.jpg"], outputs=("plan.json", "p.jpg"))
    yield Case("walk -o onto a file", "output", ["walk", "--world", "corridor", "--robot", "passo-mini",
                                                 "--start", "0.4,0.4,0", "--goal", "1,0.4,0", "-o", "afile"],
               _writer("afile", "keep"), quick=True)
    yield Case("demo -o onto a file", "output", ["demo", "-o", "afile", "--world-only"], _writer("afile", "keep"))
    yield Case("simulate DIR is a file", "output", ["simulate", "afile"], _writer("afile", "x"))
    yield Case("simulate DIR missing", "output", ["simulate", "nowhere"])


def file_cases() -> Iterator[Case]:
    """Input files that are missing, empty, binary, not UTF-8 or not what they say."""
    garbage = bytes(random.Random(7).randrange(256) for _ in range(600))
    latin = "start = [0.4, 0.4, 0.0] # caf\xe9\n".encode("latin-1")
    for label, content in (("empty", b""), ("binary", garbage), ("not UTF-8", latin),
                           ("truncated XML", mini_urdf_text()[:900].encode())):
        yield Case(f"robot: {label} URDF", "file", ["robot", "r.urdf", "--json"], _writer("r.urdf", content),
                   quick=label == "binary")
        yield Case(f"map: {label} mesh", "file", ["map", "m.obj", "-o", "out.bt"], _writer("m.obj", content),
                   outputs=("out.bt",))
        yield Case(f"map-info: {label} .bt", "file", ["map-info", "m.bt"], _writer("m.bt", content))
        yield Case(f"walk: {label} scenario", "file", ["walk", "s.toml", "-o", "w"], _writer("s.toml", content),
                   outputs=("w",))
        yield Case(f"footsteps: {label} --footstep-set", "file", [*FOOT, "--footstep-set", "set.json"],
                   _writer("set.json", content), outputs=("plan.json", "plan.png"), quick=label == "not UTF-8")
        yield Case(f"bench: {label} problem file", "file", ["bench", "--problem", "p.json", "-o", "b.log"],
                   _writer("p.json", content), outputs=("b.log",))
        yield Case(f"motion: {label} --joint-limits", "file", [*MOTION, "--joint-limits", "jl.yaml"],
                   _writer("jl.yaml", content), outputs=("path.json",))
    for cmd, argv in (("map", ["map", "missing.obj", "-o", "out.bt"]), ("map-info", ["map-info", "missing.bt"]),
                      ("robot", ["robot", "missing.urdf"]), ("walk", ["walk", "missing.toml"]),
                      ("check-pose", _with(CHECK, "--world", "missing.stl"))):
        yield Case(f"{cmd}: missing file", "file", argv)
    yield Case("world: unknown format", "file", _with(CHECK, "--world", "w.xyz"), _writer("w.xyz", "1 2 3"))
    yield Case("world: unknown name", "file", _with(CHECK, "--world", "atlantis"))
    yield Case("robot: unknown name", "file", ["robot", "r2d2"])
    for label, text in (("not a list", '{"a": 1}'), ("wrong types", '{"world": 5, "robot": [], "pose": "x", '
                        '"group": 1, "start": "a", "goal": null}'), ("a list", "[1, 2, 3]"),
                        ("pose of strings", '{"world": "empty", "robot": "passo-mini", "pose": ["a", 0, 0], '
                         '"group": "left_arm", "start": [0, 0, 0], "goal": [0.1, 0.1, 0.1]}'),
                        ("goal nan", '{"world": "empty", "robot": "passo-mini", "pose": [0, 0, 0], '
                         '"group": "left_arm", "start": [0, 0, 0], "goal": [NaN, 0, 0]}')):
        yield Case(f"bench: problem file {label}", "file", ["bench", "--problem", "p.json", "-o", "b.log"],
                   _writer("p.json", text), outputs=("b.log",), quick=label == "wrong types")
    # a mesh of only zero-area triangles; a crop that holds no geometry
    yield Case("map: zero-area triangles", "mesh", ["map", "z.obj", "-o", "out.bt"],
               lambda d: write_obj(d / "z.obj", [(0, 0, 0), (1, 0, 0), (2, 0, 0)], [(0, 1, 2)]),
               outputs=("out.bt",), quick=True)
    yield Case("map: bbox without geometry", "mesh", [*MAP, "--bbox", "5", "5", "5", "6", "6", "6"], _box,
               outputs=("out.bt",))
    yield Case("map: bbox inverted", "mesh", [*MAP, "--bbox", "1", "1", "1", "0", "0", "0"], _box,
               outputs=("out.bt",))
    yield Case("map: bbox with nan", "mesh", [*MAP, "--bbox", "0", "0", "0", "nan", "1", "1"], _box,
               outputs=("out.bt",))
    yield Case("map: resolution too fine for the mesh", "memory", [*MAP, "--resolution", "1e-6"],
               lambda d: box_obj(d / "box.obj", 100.0), outputs=("out.bt",))


def builtin_world_cases() -> Iterator[Case]:
    """Options that only shape a mesh import, given for a built-in world."""
    for opt in (["--scale", "2"], ["--scale", "0.5"], ["--up", "y"], ["--fill"]):
        yield Case(f"map room {' '.join(opt)}", "builtin", ["map", "room", "-o", "out.bt", *opt],
                   outputs=("out.bt",), quick=opt[0] == "--scale")
    for key, value in (("scale", 2.0), ("up", "y"), ("fill", True), ("fill", False)):
        yield Case(f"walk: [world] {key} = {_toml_value(value)} for a built-in", "builtin", ["walk", "s.toml", "-o", "w"],
                   _writer("s.toml", scenario_with("world", key, value)), outputs=("w",))


def toml_cases() -> Iterator[Case]:
    """Scenario files with a value of the wrong type, out of range or not finite."""
    mutations: list[tuple[str | None, str, object]] = [
        (None, "start", "x"), (None, "start", [1, 2]), (None, "start", [1.0, float("nan"), 0.0]),
        (None, "goal", [1, 2, 3, 4]), (None, "goal", [True, 0, 0]), (None, "goal", {"x": 1}),
        (None, "seed", -1), (None, "seed", 1.5), (None, "seed", "zero"), (None, "name", 5),
        (None, "bogus", 1),
        ("world", "source", 5), ("world", "source", ""), ("world", "resolution", "0.05"),
        ("world", "resolution", -1.0), ("world", "resolution", 0), ("world", "resolution", float("inf")),
        ("world", "bbox", "all"), ("world", "bbox", [0, 0, 0]), ("world", "bbox", [0, 0, 0, "a", 1, 1]),
        ("world", "mark_free", "yes"), ("world", "floor_resolution", 0), ("world", "package_path", 5),
        ("world", "resolutoin", 0.05),
        ("robot", "source", 5), ("robot", "overrides", 5), ("robot", "package_path", [1, 2]),
        ("robot", "overrides", "missing.toml"),
        ("footsteps", "num_angle_bins", 3.5), ("footsteps", "num_angle_bins", 7),
        ("footsteps", "num_angle_bins", 4096 * 1024), ("footsteps", "time_limit", True),
        ("footsteps", "time_limit", -1.0), ("footsteps", "max_expansions", 0),
        ("footsteps", "max_expansions", 2.5), ("footsteps", "cell_size", "fine"),
        ("footsteps", "initial_epsilon", 0.5), ("footsteps", "heuristic", 5),
        ("footsteps", "forward_search", "yes"), ("footsteps", "step_cost", float("nan")),
        ("walking", "single_support", "fast"), ("walking", "single_support", 0),
        ("walking", "control_rate", float("inf")), ("walking", "placement_weights", "ab"),
        ("walking", "generator", "moonwalk"), ("walking", "collision_stride", 0),
        ("walking", "com_height", -0.2),
        ("simulation", "timestep", 0), ("simulation", "timestep", "fast"), ("simulation", "kp", -5.0),
        ("simulation", "enabled", "maybe"),
        ("output", "dir", 5), ("output", "report", "yes"), ("output", "plots", 1),
    ]
    for table, key, value in mutations:
        where = f"[{table}] " if table else ""
        yield Case(f"walk: {where}{key} = {_toml_value(value)}", "toml", ["walk", "s.toml", "-o", "w"],
                   _writer("s.toml", scenario_with(table, key, value)), outputs=("w",),
                   quick=(table, key) in (("world", "bbox"), (None, "seed"), ("robot", "overrides")),
                   hazard=key == "num_angle_bins" and value == 4096 * 1024)
    # a table given as a value, a value given as a table
    for table in ("world", "robot", "footsteps", "walking", "output"):
        yield Case(f"walk: {table} = 5", "toml", ["walk", "s.toml", "-o", "w"],
                   _writer("s.toml", SCENARIO.replace(f"[{table}]", f"[{table}_x]") + f"\n{table} = 5\n"
                           if table in ("world", "robot") else f"{table} = 5\n" + SCENARIO), outputs=("w",))
    overrides = [("legs", 5), ("legs", "left"), ("standing", 5), ("standing", {"l_knee_pitch": "bent"}),
                 ("standing", {"l_knee_pitch": 100.0}), ("standing", {"no_such_joint": 0.1}),
                 ("feet", [1, 2]), ("soles", "big")]
    for key, value in overrides:
        yield Case(f"robot --overrides {key} = {_toml_value(value)}", "toml",
                   ["robot", "passo-mini", "--overrides", "o.toml", "--json"],
                   _writer("o.toml", f"{key} = {_toml_value(value)}\n"), quick=key == "legs" and value == 5)
    yield Case("simulate --config: [simulation] = 5", "toml", ["simulate", "walkdir", "--config", "c.toml"],
               _both(_mkdir("walkdir"), _writer("c.toml", "simulation = 5\n")))
    yield Case("simulate --config: not TOML", "toml", ["simulate", "walkdir", "--config", "c.toml"],
               _both(_mkdir("walkdir"), _writer("c.toml", "[[[")))


def urdf_mutations() -> list[tuple[str, Callable[[str], str]]]:
    """Edits of passo-mini's URDF that make it invalid (each must be refused, naming the link)."""
    def sub(old: str, new: str, count: int = 1) -> Callable[[str], str]:
        return lambda t: t.replace(old, new, count)

    first_box = '<box size="0.06 0.1 0.035" />'
    muts: list[tuple[str, Callable[[str], str]]] = [
        ("NaN inertial origin", sub('<origin xyz="0 0 0.05" rpy="0 0 0" />\n      <mass',
                                    '<origin xyz="0 nan 0.05" rpy="0 0 0" />\n      <mass')),
        ("inf box size", sub(first_box, '<box size="inf 0.1 0.035" />', 2)),
        ("negative box size", sub(first_box, '<box size="-0.06 0.1 0.035" />', 2)),
        ("zero box size", sub(first_box, '<box size="0 0.1 0.035" />', 2)),
        ("box with 2 sizes", sub(first_box, '<box size="0.06 0.1" />', 2)),
        ("box without size", sub(first_box, "<box />", 2)),
        ("NaN collision origin", lambda t: t.replace('<collision>\n      <origin xyz="0 0 0"',
                                                     '<collision>\n      <origin xyz="nan 0 0"', 1)),
        ("inf rpy", lambda t: t.replace('rpy="0 0 0"', 'rpy="0 inf 0"', 3)),
        ("negative mass", sub('<mass value="0.18" />', '<mass value="-0.18" />')),
        ("NaN mass", sub('<mass value="0.18" />', '<mass value="nan" />')),
        ("mass not a number", sub('<mass value="0.18" />', '<mass value="heavy" />')),
        ("inertia negative", sub('ixx="0.000168375"', 'ixx="-0.000168375"')),
        ("inertia NaN", sub('ixx="0.000168375"', 'ixx="nan"')),
        ("inertia not positive definite", sub('ixy="0" ixz="0" iyy="7.2375e-05"', 'ixy="0.01" ixz="0" iyy="7.2375e-05"')),
        ("no robot element", lambda t: t.replace("<robot", "<robut", 1).replace("</robot>", "</robut>")),
        ("unknown joint type", lambda t: t.replace('type="revolute"', 'type="magnetic"', 1)),
        ("joint to a missing link", lambda t: t.replace('<child link="torso"', '<child link="nowhere"', 1)),
        ("duplicate link", lambda t: t.replace('<link name="torso">', '<link name="base_link">', 1)),
        ("NaN joint origin", lambda t: _joint_edit(t, 'xyz="nan 0 0"')),
        ("zero joint axis", lambda t: t.replace('<axis xyz="', '<axis xyz="0 0 0" old="', 1)),
        ("NaN joint limit", lambda t: t.replace('lower="', 'lower="nan" old="', 1)),
        ("mesh missing", sub(first_box, '<mesh filename="package://nowhere/m.stl" />', 2)),
        ("mesh scale zero", sub(first_box, '<mesh filename="m.stl" scale="0 1 1" />', 2)),
        ("sphere radius -1", sub(first_box, '<sphere radius="-1" />', 2)),
        ("cylinder radius nan", sub(first_box, '<cylinder radius="nan" length="0.1" />', 2)),
    ]
    for k in range(1, 7):
        cut = k / 7
        muts.append((f"cut at {cut:.0%}", lambda t, c=cut: t[: int(len(t) * c)]))
    return muts


def _joint_edit(text: str, new_xyz: str) -> str:
    i = text.index("<joint ")
    j = text.index("<origin ", i)
    k = text.index("/>", j)
    return text[:j] + f'<origin {new_xyz} rpy="0 0 0" ' + text[k:]


def urdf_cases() -> Iterator[Case]:
    """Mutated URDFs through check-pose and robot: refused, naming what is wrong."""
    for label, mut in urdf_mutations():
        def setup(d: Path, mut: Callable[[str], str] = mut) -> None:
            (d / "m.stl").write_text("solid x\nendsolid x\n")
            (d / "r.urdf").write_text(mut(mini_urdf_text()))
        quick = label in ("NaN inertial origin", "inf box size", "negative box size")
        yield Case(f"check-pose: URDF {label}", "urdf", ["check-pose", "--world", "empty", "--robot",
                                                         "r.urdf", "--pose", "0,0,0"], setup, quick=quick)
        yield Case(f"robot: URDF {label}", "urdf", ["robot", "r.urdf", "--srdf", "r.srdf"], setup,
                   outputs=("r.srdf",))


def bt_cases(n: int = 24) -> Iterator[Case]:
    """Byte flips and cuts of a valid .bt: read or refused on one line, never a crash."""
    rng = random.Random(16)
    data = bt_bytes()
    for i in range(n):
        b = bytearray(data)
        if i % 3 == 2:
            b = b[: rng.randrange(1, len(b))]
            label = f"cut to {len(b)} bytes"
        else:
            for _ in range(1 + i % 4):
                pos = rng.randrange(len(b))
                b[pos] ^= 1 << rng.randrange(8)
            label = f"{1 + i % 4} bit flips"
        yield Case(f"map-info: .bt {label} #{i}", "bt", ["map-info", "f.bt"], _writer("f.bt", bytes(b)),
                   codes=(0, 2), quick=i < 3)
        if i % 4 == 0:
            yield Case(f"check-pose: .bt {label} #{i}", "bt", ["check-pose", "--world", "f.bt", "--robot",
                                                               "passo-mini", "--pose", "0.4,0.4,0"],
                       _writer("f.bt", bytes(b)), codes=(0, 1, 2))


def mesh_cases(n: int = 24) -> Iterator[Case]:
    """Random meshes (degenerate, huge, tiny, NaN, out-of-range face indices, a single
    triangle): voxelized or refused on one line."""
    rng = random.Random(3)
    for i in range(n):
        nv = rng.choice([3, 4, 8, 20])
        scale = rng.choice([1e-9, 1e-3, 1.0, 1e3])
        verts = [(rng.uniform(-1, 1) * scale, rng.uniform(-1, 1) * scale, rng.uniform(-1, 1) * scale)
                 for _ in range(nv)]
        faces = [(rng.randrange(nv), rng.randrange(nv), rng.randrange(nv)) for _ in range(rng.choice([1, 5, 30]))]
        kind = i % 4
        if kind == 1:
            verts[0] = (float("nan"), 0.0, 0.0)
            faces.append((0, 1, 2 % nv))
        elif kind == 2:
            faces.append((0, 1, nv + 5))
        elif kind == 3:
            verts = [(0.0, 0.0, 0.0)] * nv
        codes = (2,) if kind in (1, 3) else (0, 2)

        def setup(d: Path, v=verts, f=faces) -> None:
            write_obj(d / "m.obj", v, f)
        yield Case(f"map: random mesh #{i} (kind {kind}, scale {scale:g})", "mesh",
                   ["map", "m.obj", "-o", "out.bt", "--resolution", "0.05"], setup, codes=codes,
                   outputs=("out.bt",) if codes == (2,) else (), quick=i < 2)


def csv_cases() -> Iterator[Case]:
    """A walk directory whose trajectory.csv is cut, edited or not UTF-8: refused before any
    simulation."""
    cuts = [("no rows", lambda rows: rows[:1]), ("199 rows", lambda rows: rows[:200]),
            ("last row cut mid-line", lambda rows: [*rows[:-1], rows[-1][: len(rows[-1]) // 2]]),
            ("half the rows", lambda rows: rows[: len(rows) // 2]), ("header only cut", lambda rows: [rows[0][:20]]),
            ("a row repeated", lambda rows: [*rows, rows[-1]]), ("NaN in a row", lambda rows: [*rows[:5], rows[5].replace(",", ",nan,", 1), *rows[6:]]),
            ("a column dropped", lambda rows: [r.rsplit(",", 1)[0] for r in rows]),
            ("times reversed", lambda rows: [rows[0], *reversed(rows[1:])]),
            ("empty file", lambda rows: [])]
    for label, cut in cuts:
        def setup(d: Path, cut: Callable[[list[str]], list[str]] = cut) -> None:
            make_walk_dir(d / "walk")
            p = d / "walk" / "trajectory.csv"
            rows = p.read_text().splitlines()
            p.write_text("\n".join(cut(rows)) + ("\n" if rows else ""))
        yield Case(f"simulate: trajectory.csv {label}", "csv", ["simulate", "walk", "--no-render"], setup,
                   outputs=("walk/sim.json",), quick=label == "199 rows")

    def latin(d: Path) -> None:
        make_walk_dir(d / "walk")
        p = d / "walk" / "trajectory.csv"
        p.write_bytes(p.read_bytes()[:3000] + "\xe9\xff".encode("latin-1") + p.read_bytes()[3000:])
    yield Case("simulate: trajectory.csv not UTF-8", "csv", ["simulate", "walk", "--no-render"], latin,
               outputs=("walk/sim.json",))


_WALK: dict[str, Path] = {}


def make_walk_dir(dest: Path) -> None:
    """A copy of one real walk directory (``passo walk`` on the empty world, made once)."""
    import shutil

    if "dir" not in _WALK:
        base = Path(tempfile.mkdtemp(prefix="passo-fuzz-walk-"))
        from passo.pipeline import run_scenario
        from passo.scenario import scenario_from_options

        sc = scenario_from_options("empty", "passo-mini", (-0.2, 0.0, 0.0), (0.2, 0.0, 0.0),
                                   out_dir=str(base / "walk"))
        run_scenario(sc, base / "walk")
        _WALK["dir"] = base / "walk"
    shutil.copytree(_WALK["dir"], dest)


def misc_cases() -> Iterator[Case]:
    """Usage errors: one line, exit 2."""
    for argv in (["nosuchcommand"], ["footsteps"], ["map"], ["check-pose", "--world", "room"],
                 ["walk", "s.toml", "--world", "room"], ["walk", "--world", "room"], ["bench"],
                 ["footsteps", *FOOT[1:], "--heuristic", "nope"], ["motion", *MOTION[1:], "--planner", "NOPE"],
                 ["motion", *MOTION[1:], "--group", "tail"], ["robot", "passo-mini", "--xacro-arg", "bad"],
                 ["map", "room", "-o", "out.bt", "--up", "x"], ["robot", "passo-mini", "--frames", "f.xyz"]):
        yield Case("usage: passo " + " ".join(argv[:1] + argv[-3:]), "usage", list(argv),
                   quick=argv[0] == "nosuchcommand")
    # the viewer would serve forever if these were accepted: a subprocess with a timeout
    for argv in (["view", "--host", "", "--world", "room"], ["view", "--port", "70000", "--world", "room"],
                 ["view", "--port", "-1", "--world", "room"]):
        yield Case("usage: passo " + " ".join(argv)[:60], "usage", list(argv), subprocess=True)


def cases() -> list[Case]:
    """The whole corpus."""
    out: list[Case] = []
    for gen in (option_cases, pose_cases, output_cases, file_cases, builtin_world_cases, toml_cases,
                urdf_cases, bt_cases, mesh_cases, csv_cases, misc_cases):
        out.extend(gen())
    names = [c.name for c in out]
    assert len(set(names)) == len(names), [n for n in names if names.count(n) > 1]
    return out


# --- running --------------------------------------------------------------------------------


@contextlib.contextmanager
def _captured_fds() -> Iterator[dict[str, str]]:
    """stdout and stderr of this process (Python and C alike) while the block runs."""
    result: dict[str, str] = {}
    sys.stdout.flush()
    sys.stderr.flush()
    saved = os.dup(1), os.dup(2)
    files = tempfile.TemporaryFile(), tempfile.TemporaryFile()
    old = sys.stdout, sys.stderr
    os.dup2(files[0].fileno(), 1)
    os.dup2(files[1].fileno(), 2)
    sys.stdout = io.TextIOWrapper(os.fdopen(os.dup(1), "wb"), write_through=True)
    sys.stderr = io.TextIOWrapper(os.fdopen(os.dup(2), "wb"), write_through=True)
    try:
        yield result
    finally:
        sys.stdout.flush()
        sys.stderr.flush()
        sys.stdout.close()
        sys.stderr.close()
        sys.stdout, sys.stderr = old
        os.dup2(saved[0], 1)
        os.dup2(saved[1], 2)
        os.close(saved[0])
        os.close(saved[1])
        for key, f in zip(("stdout", "stderr"), files):
            f.seek(0)
            result[key] = f.read().decode("utf-8", "replace")
            f.close()


def run_case(case: Case, d: Path, *, in_process: bool | None = None, timeout: float = 90) -> Outcome:
    """Run ``case`` in folder ``d`` (its inputs written first)."""
    d.mkdir(parents=True, exist_ok=True)
    (d / "cache").mkdir(exist_ok=True)
    if case.setup is not None:
        case.setup(d)
    env = {"PASSO_QUIET": "1", "PASSO_CACHE_DIR": str(d / "cache"), "MPLBACKEND": "Agg", **case.env}
    argv = [a.replace("{d}", str(d)) for a in case.argv]
    if in_process is None:
        in_process = not case.subprocess
    if not in_process:
        full = {**os.environ, **env}
        try:
            p = subprocess.run([sys.executable, "-m", "passo", *argv], cwd=d, env=full, capture_output=True,
                               text=True, timeout=timeout, errors="replace")
        except subprocess.TimeoutExpired:
            return Outcome("timeout", "", "")
        return Outcome(p.returncode, p.stdout, p.stderr)
    import passo.progress
    from passo.cli import main

    saved_env = {k: os.environ.get(k) for k in env}
    cwd = os.getcwd()
    os.environ.update(env)
    passo.progress.set_quiet(True)
    code: int | str
    try:
        os.chdir(d)
        with _captured_fds() as out:
            try:
                code = main(argv)
            except SystemExit as e:
                code = e.code if isinstance(e.code, int) else 2
            except BaseException as e:
                code = f"exception {type(e).__name__}: {e}"[:200]
    finally:
        os.chdir(cwd)
        for k, v in saved_env.items():
            if v is None:
                os.environ.pop(k, None)
            else:
                os.environ[k] = v
    return Outcome(code, out.get("stdout", ""), out.get("stderr", ""))


def problems(case: Case, outcome: Outcome, d: Path) -> list[str]:
    """How ``outcome`` breaks the contract (empty: it keeps it)."""
    bad = []
    if outcome.code not in case.codes:
        bad.append(f"exit {outcome.code!r}, expected {' or '.join(map(str, case.codes))}")
    lines = [ln for ln in outcome.stderr.splitlines() if ln.strip()]
    if outcome.code in (2, 3) and len(lines) != 1:
        bad.append(f"{len(lines)} stderr lines: {lines[:4]}")
    if "Traceback" in outcome.stderr:
        bad.append("a traceback on stderr")
    if outcome.code == 2:
        for rel in case.outputs:
            if (d / rel).exists():
                bad.append(f"{rel} was written")
    for p in d.rglob("*"):
        if p.is_relative_to(d / "cache"):
            continue
        if ".part" in p.name or p.name.endswith(".old") or p.name == "MUJOCO_LOG.TXT":
            bad.append(f"left {p.relative_to(d)}")
    return bad
