"""The pair certificates of :class:`~passo.planning.pair_grid.PairDistanceGrid` kept on disk.

Tabulating the certificates costs seconds of coal calls at set-up (Talos' arm: ~8 s), and they
depend only on the robot reduced to the group (joint placements, limits, axes), its collision
geometry, its sphere model, the candidate pairs, the margin and the grid options. The tables
are saved under a SHA-256 of all of these, so a second set-up of the same limb (another
query, another process) loads them instead; any change to the model gives another key. Written
here because neither coal nor pinocchio caches anything on disk.
"""

from __future__ import annotations

import hashlib
import os
from pathlib import Path
from typing import Any

import numpy as np

from passo._io import atomic_path
from passo.collision.sphere_model import shape_vertices

#: Bumped when the tables' contents or their computation change.
VERSION = 1

_FIELDS = ("iq", "lo", "h", "n", "strides", "D", "rho", "pair")


def _geometry_bytes(geom: Any) -> bytes:
    """What a coal geometry is: its vertices, or its type and size parameters."""
    v = shape_vertices(geom)
    out = type(geom).__name__.encode()
    if v is not None:
        return out + np.ascontiguousarray(v, dtype=float).tobytes()
    for name in ("halfSide", "radius", "halfLength", "radii"):
        if hasattr(geom, name):
            out += name.encode() + np.asarray(getattr(geom, name), dtype=float).tobytes()
    return out


def certificate_key(model: Any, geom_model: Any, spheres: Any, pairs: list[tuple[str, str]],
                    options: dict[str, float]) -> str:
    """SHA-256 (hex) of everything the certificates of ``pairs`` depend on."""
    h = hashlib.sha256(f"passo-pair-grid-{VERSION}".encode())
    h.update(repr(sorted(options.items())).encode())
    h.update(repr(list(pairs)).encode())
    for j in range(1, model.njoints):
        h.update(model.joints[j].shortname().encode())
        h.update(model.jointPlacements[j].homogeneous.tobytes())
        h.update(str(int(model.parents[j])).encode())
    h.update(np.asarray(model.lowerPositionLimit, dtype=float).tobytes())
    h.update(np.asarray(model.upperPositionLimit, dtype=float).tobytes())
    for f in model.frames:
        h.update(f"{f.name}:{f.parentJoint}".encode())
    for go in geom_model.geometryObjects:
        h.update(model.frames[go.parentFrame].name.encode())
        h.update(go.placement.homogeneous.tobytes())
        h.update(_geometry_bytes(go.geometry))
    for name in ("center_joint", "radius", "link", "geometry", "joint"):
        h.update(np.ascontiguousarray(getattr(spheres, name)).tobytes())
    h.update(repr(list(spheres.link_names)).encode())
    return h.hexdigest()


def load_tables(directory: str | os.PathLike[str], key: str) -> tuple[list[dict[str, Any]], list[tuple[str, str]]] | None:
    """The saved ``(tables, pairs)`` under ``key``, or ``None`` (absent or unreadable)."""
    path = Path(directory) / f"pair_grid_{key}.npz"
    if not path.is_file():
        return None
    try:
        with np.load(path, allow_pickle=False) as z:
            T = int(z["count"])
            names = [tuple(p) for p in z["pairs"].tolist()]
            tables = [{f: z[f"{i}_{f}"] for f in _FIELDS} for i in range(T)]
    except (OSError, KeyError, ValueError):
        return None
    for t in tables:
        t["pair"] = (int(t["pair"][0]), int(t["pair"][1]))
    return tables, names  # type: ignore[return-value]


def save_tables(directory: str | os.PathLike[str], key: str, tables: list[dict[str, Any]],
                pairs: list[tuple[str, str]]) -> None:
    """Save ``tables`` (and the pairs' names) under ``key``, atomically."""
    d = Path(directory)
    d.mkdir(parents=True, exist_ok=True)
    arrays: dict[str, Any] = {"count": np.array(len(tables)),
                              "pairs": np.array(pairs, dtype=str).reshape(len(pairs), 2)}
    for i, t in enumerate(tables):
        for f in _FIELDS:
            arrays[f"{i}_{f}"] = np.asarray(t[f])
    with atomic_path(d / f"pair_grid_{key}.npz") as tmp, open(tmp, "wb") as fh:
        np.savez(fh, **arrays)
