"""A scene as files one can re-run alone: ``scene.toml`` (a scenario) and ``world.obj``.

The generated boxes (and their floor slab) are one OBJ mesh beside the scenario, loaded with
``fill = true`` (the boxes are solid, as the built-in worlds' are); an existing world keeps its
own source. ``passo walk scene.toml`` walks the scene exactly as the sweep did.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from passo.sweep.scenes import Scene

WORLD_FILE = "world.obj"
SCENE_FILE = "scene.toml"


def _value(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if not math.isfinite(v):
            raise ValueError(f"TOML has no value for {v}")
        return repr(v)
    if isinstance(v, str):
        return '"' + v.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_value(x) for x in v) + "]"
    if isinstance(v, Mapping):
        return "{" + ", ".join(f"{_key(k)} = {_value(x)}" for k, x in v.items()) + "}"
    raise ValueError(f"TOML has no value for {v!r}")


def _key(k: str) -> str:
    return k if k.replace("_", "").replace("-", "").isalnum() else _value(k)


def toml_dumps(doc: Mapping[str, Any]) -> str:
    """TOML text of a document of plain values, one ``[table]`` per nested mapping."""
    head = [f"{_key(k)} = {_value(v)}" for k, v in doc.items() if not isinstance(v, Mapping)]
    out = "\n".join(head) + "\n"
    for k, v in doc.items():
        if isinstance(v, Mapping):
            out += f"\n[{_key(k)}]\n" + "".join(f"{_key(a)} = {_value(b)}\n" for a, b in v.items())
    return out


def scene_document(scene: Scene, robot: str, *, name: str, seed: int, footsteps: Mapping[str, Any],
                   walking: Mapping[str, Any], simulation: Mapping[str, Any] | None,
                   world_resolution: float = 0.05) -> dict[str, Any]:
    """The scenario (as TOML data) of ``robot`` walking ``scene``."""
    if scene.boxes is not None:
        world: dict[str, Any] = {"source": WORLD_FILE, "fill": True, "resolution": world_resolution}
    else:
        world = {"source": str(scene.world)}
    doc: dict[str, Any] = {"name": name, "seed": int(seed), "start": list(scene.start), "goal": list(scene.goal),
                           "world": world, "robot": {"source": robot}, "footsteps": dict(footsteps),
                           "walking": dict(walking)}
    if simulation is not None:
        doc["simulation"] = dict(simulation)
    doc["output"] = {"dir": "passo-walk", "plots": False, "report": False}
    return doc


def world_obj(scene: Scene) -> str | None:
    """The OBJ text of a generated scene's floor and boxes (``None`` for an existing world)."""
    if scene.boxes is None:
        return None
    from passo.world.builtin import boxes_to_mesh

    text = boxes_to_mesh(scene.mesh_boxes()).export(file_type="obj")
    assert isinstance(text, str)
    return text


def write_scene_files(directory: Path, scenario_toml: str, obj: str | None) -> Path:
    """Write ``scene.toml`` (and ``world.obj``) into ``directory``; returns the scenario's path."""
    from passo._io import write_text

    directory.mkdir(parents=True, exist_ok=True)
    if obj is not None:
        write_text(directory / WORLD_FILE, obj)
    write_text(directory / SCENE_FILE, scenario_toml)
    return directory / SCENE_FILE
