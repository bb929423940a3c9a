"""The input files of the hostile-input corpus: meshes, .bt bytes, passo-mini's URDF, scenarios,
a real walk directory, and the small ``setup`` builders the cases use."""

from __future__ import annotations

import math
import tempfile
from collections.abc import Callable
from pathlib import Path

SRC_MINI = "passo_mini.urdf"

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


def box(d: Path) -> None:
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


def writer(name: str, content: str | bytes) -> Callable[[Path], None]:
    def setup(d: Path) -> None:
        p = d / name
        p.parent.mkdir(parents=True, exist_ok=True)
        if isinstance(content, bytes):
            p.write_bytes(content)
        else:
            p.write_text(content)
    return setup


def both(*fns: Callable[[Path], None] | None) -> Callable[[Path], None]:
    def setup(d: Path) -> None:
        for f in fns:
            if f is not None:
                f(d)
    return setup


def mkdir(name: str) -> Callable[[Path], None]:
    return lambda d: (d / name).mkdir(parents=True, exist_ok=True)


SCENARIO = """start = [0.4, 0.4, 0.0]
goal = [3.6, 0.4, 0.0]

[world]
source = "corridor"

[robot]
source = "passo-mini"
"""


def toml_value(v: object) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, str):
        return '"' + v + '"'
    if isinstance(v, float) and math.isnan(v):
        return "nan"
    if isinstance(v, float) and math.isinf(v):
        return "inf" if v > 0 else "-inf"
    if isinstance(v, list):
        return "[" + ", ".join(toml_value(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{" + ", ".join(f"{k} = {toml_value(x)}" for k, x in v.items()) + "}"
    return repr(v)


def scenario_with(table: str | None, key: str, value: object) -> str:
    """The corpus scenario with ``key = value`` set at the top level or in ``[table]``."""
    if table is None:
        lines = [ln for ln in SCENARIO.splitlines() if not ln.startswith(f"{key} =")]
        return f"{key} = {toml_value(value)}\n" + "\n".join(lines) + "\n"
    text = SCENARIO
    if f"[{table}]" in text:
        return text.replace(f"[{table}]\n", f"[{table}]\n{key} = {toml_value(value)}\n")
    return text + f"\n[{table}]\n{key} = {toml_value(value)}\n"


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
