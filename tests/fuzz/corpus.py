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

import random
from collections.abc import Iterator

from tests.fuzz.corpus_geometry import bt_cases, csv_cases, mesh_cases, urdf_cases
from tests.fuzz.inputs import (
    SCENARIO,
    both,
    box,
    box_obj,
    mini_urdf_text,
    mkdir,
    scenario_with,
    toml_value,
    write_obj,
    writer,
)
from tests.fuzz.runner import Case, Outcome, problems, run_case

__all__ = ["Case", "Outcome", "cases", "problems", "run_case", "write_obj"]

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
        ("map", MAP, box, ("--resolution", "--scale", "--floor-resolution"), ("0", "-1"), ("out.bt",)),
        ("map-info", ["map-info", "box.obj"], box, ("--resolution",), ("0", "-0.05"), ()),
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
    yield Case("simulate --timestep 0", "option", ["simulate", "walkdir", "--timestep", "0"], mkdir("walkdir"))
    yield Case("simulate --kp -1", "option", ["simulate", "walkdir", "--kp=-1"], mkdir("walkdir"))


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
        ("map", MAP, "-o", box, "out.bt"),
        ("footsteps", FOOT, "-o", None, "plan.json"),
        ("check-pose", [*CHECK, "--png", "p.png"], "--png", None, "p.png"),
        ("motion", MOTION, "-o", None, "path.json"),
        ("robot", ["robot", "passo-mini", "--srdf", "r.srdf"], "--srdf", None, "r.srdf"),
        ("bench", ["bench", "--problem", "narrow_passage", "--planners", "RRT", "--runs", "1", "-o", "b.log"],
         "-o", None, "b.log"),
    ]
    for cmd, argv, opt, setup, name in targets:
        yield Case(f"{cmd} {opt} is a folder", "output", _with(argv, opt, "adir"),
                   both(setup, mkdir("adir")), quick=True)
        yield Case(f"{cmd} {opt} in a missing folder", "output", _with(argv, opt, f"nope/{name}"), setup,
                   outputs=("nope",))
        yield Case(f"{cmd} {opt} with a trailing slash", "output", _with(argv, opt, "newdir/"), setup,
                   outputs=("newdir",))
    yield Case("map -o not .bt", "output", _with(MAP, "-o", "out.txt"), box, outputs=("out.txt",))
    yield Case("map --png names a file", "output", [*MAP, "--png", "afile"], both(box, writer("afile", "x")),
               outputs=("out.bt",), quick=True)
    yield Case("footsteps --png not .png", "output", [*FOOT, "--png", "p.jpg"], outputs=("plan.json", "p.jpg"))
    yield Case("walk -o onto a file", "output", ["walk", "--world", "corridor", "--robot", "passo-mini",
                                                 "--start", "0.4,0.4,0", "--goal", "1,0.4,0", "-o", "afile"],
               writer("afile", "keep"), quick=True)
    yield Case("demo -o onto a file", "output", ["demo", "-o", "afile", "--world-only"], writer("afile", "keep"))
    yield Case("simulate DIR is a file", "output", ["simulate", "afile"], writer("afile", "x"))
    yield Case("simulate DIR missing", "output", ["simulate", "nowhere"])


def file_cases() -> Iterator[Case]:
    """Input files that are missing, empty, binary, not UTF-8 or not what they say."""
    garbage = bytes(random.Random(7).randrange(256) for _ in range(600))
    latin = "start = [0.4, 0.4, 0.0] # caf\xe9\n".encode("latin-1")
    for label, content in (("empty", b""), ("binary", garbage), ("not UTF-8", latin),
                           ("truncated XML", mini_urdf_text()[:900].encode())):
        yield Case(f"robot: {label} URDF", "file", ["robot", "r.urdf", "--json"], writer("r.urdf", content),
                   quick=label == "binary")
        yield Case(f"map: {label} mesh", "file", ["map", "m.obj", "-o", "out.bt"], writer("m.obj", content),
                   outputs=("out.bt",))
        yield Case(f"map-info: {label} .bt", "file", ["map-info", "m.bt"], writer("m.bt", content))
        yield Case(f"walk: {label} scenario", "file", ["walk", "s.toml", "-o", "w"], writer("s.toml", content),
                   outputs=("w",))
        yield Case(f"footsteps: {label} --footstep-set", "file", [*FOOT, "--footstep-set", "set.json"],
                   writer("set.json", content), outputs=("plan.json", "plan.png"), quick=label == "not UTF-8")
        yield Case(f"bench: {label} problem file", "file", ["bench", "--problem", "p.json", "-o", "b.log"],
                   writer("p.json", content), outputs=("b.log",))
        yield Case(f"motion: {label} --joint-limits", "file", [*MOTION, "--joint-limits", "jl.yaml"],
                   writer("jl.yaml", content), outputs=("path.json",))
    for cmd, argv in (("map", ["map", "missing.obj", "-o", "out.bt"]), ("map-info", ["map-info", "missing.bt"]),
                      ("robot", ["robot", "missing.urdf"]), ("walk", ["walk", "missing.toml"]),
                      ("check-pose", _with(CHECK, "--world", "missing.stl"))):
        yield Case(f"{cmd}: missing file", "file", argv)
    yield Case("world: unknown format", "file", _with(CHECK, "--world", "w.xyz"), writer("w.xyz", "1 2 3"))
    yield Case("world: unknown name", "file", _with(CHECK, "--world", "atlantis"))
    yield Case("robot: unknown name", "file", ["robot", "r2d2"])
    for label, text in (("not a list", '{"a": 1}'), ("wrong types", '{"world": 5, "robot": [], "pose": "x", '
                        '"group": 1, "start": "a", "goal": null}'), ("a list", "[1, 2, 3]"),
                        ("pose of strings", '{"world": "empty", "robot": "passo-mini", "pose": ["a", 0, 0], '
                         '"group": "left_arm", "start": [0, 0, 0], "goal": [0.1, 0.1, 0.1]}'),
                        ("goal nan", '{"world": "empty", "robot": "passo-mini", "pose": [0, 0, 0], '
                         '"group": "left_arm", "start": [0, 0, 0], "goal": [NaN, 0, 0]}')):
        yield Case(f"bench: problem file {label}", "file", ["bench", "--problem", "p.json", "-o", "b.log"],
                   writer("p.json", text), outputs=("b.log",), quick=label == "wrong types")
    # a mesh of only zero-area triangles; a crop that holds no geometry
    yield Case("map: zero-area triangles", "mesh", ["map", "z.obj", "-o", "out.bt"],
               lambda d: write_obj(d / "z.obj", [(0, 0, 0), (1, 0, 0), (2, 0, 0)], [(0, 1, 2)]),
               outputs=("out.bt",), quick=True)
    yield Case("map: bbox without geometry", "mesh", [*MAP, "--bbox", "5", "5", "5", "6", "6", "6"], box,
               outputs=("out.bt",))
    yield Case("map: bbox inverted", "mesh", [*MAP, "--bbox", "1", "1", "1", "0", "0", "0"], box,
               outputs=("out.bt",))
    yield Case("map: bbox with nan", "mesh", [*MAP, "--bbox", "0", "0", "0", "nan", "1", "1"], box,
               outputs=("out.bt",))
    yield Case("map: resolution too fine for the mesh", "memory", [*MAP, "--resolution", "1e-6"],
               lambda d: box_obj(d / "box.obj", 100.0), outputs=("out.bt",))


def builtin_world_cases() -> Iterator[Case]:
    """Options that only shape a mesh import, given for a built-in world."""
    for opt in (["--scale", "2"], ["--scale", "0.5"], ["--up", "y"], ["--fill"]):
        yield Case(f"map room {' '.join(opt)}", "builtin", ["map", "room", "-o", "out.bt", *opt],
                   outputs=("out.bt",), quick=opt[0] == "--scale")
    for key, value in (("scale", 2.0), ("up", "y"), ("fill", True), ("fill", False)):
        yield Case(f"walk: [world] {key} = {toml_value(value)} for a built-in", "builtin", ["walk", "s.toml", "-o", "w"],
                   writer("s.toml", scenario_with("world", key, value)), outputs=("w",))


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
        yield Case(f"walk: {where}{key} = {toml_value(value)}", "toml", ["walk", "s.toml", "-o", "w"],
                   writer("s.toml", scenario_with(table, key, value)), outputs=("w",),
                   quick=(table, key) in (("world", "bbox"), (None, "seed"), ("robot", "overrides")),
                   hazard=key == "num_angle_bins" and value == 4096 * 1024)
    # a table given as a value, a value given as a table
    for table in ("world", "robot", "footsteps", "walking", "output"):
        yield Case(f"walk: {table} = 5", "toml", ["walk", "s.toml", "-o", "w"],
                   writer("s.toml", SCENARIO.replace(f"[{table}]", f"[{table}_x]") + f"\n{table} = 5\n"
                           if table in ("world", "robot") else f"{table} = 5\n" + SCENARIO), outputs=("w",))
    overrides = [("legs", 5), ("legs", "left"), ("standing", 5), ("standing", {"l_knee_pitch": "bent"}),
                 ("standing", {"l_knee_pitch": 100.0}), ("standing", {"no_such_joint": 0.1}),
                 ("feet", [1, 2]), ("soles", "big")]
    for key, value in overrides:
        yield Case(f"robot --overrides {key} = {toml_value(value)}", "toml",
                   ["robot", "passo-mini", "--overrides", "o.toml", "--json"],
                   writer("o.toml", f"{key} = {toml_value(value)}\n"), quick=key == "legs" and value == 5)
    yield Case("simulate --config: [simulation] = 5", "toml", ["simulate", "walkdir", "--config", "c.toml"],
               both(mkdir("walkdir"), writer("c.toml", "simulation = 5\n")))
    yield Case("simulate --config: not TOML", "toml", ["simulate", "walkdir", "--config", "c.toml"],
               both(mkdir("walkdir"), writer("c.toml", "[[[")))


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
