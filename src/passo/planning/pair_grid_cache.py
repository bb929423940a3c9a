"""The pair certificates of :class:`~passo.planning.pair_grid.PairDistanceGrid` kept on disk.

Tabulating the certificates costs seconds of coal calls at set-up (Talos' arm: ~8 s), and they
depend only on the robot reduced to the group (joint placements, limits, axes), its collision
geometry, its sphere model, the candidate pairs, the margin and the grid options. The tables
are saved under a SHA-256 of all of these, so a second set-up of the same limb (another
query, another process) loads them instead; any change to the model gives another key. Each
file carries a SHA-256 of its content and is validated on load (:func:`check_tables`); one
found wrong is discarded, reported in one line and tabulated again, never trusted. Written
here because neither coal nor pinocchio caches anything on disk.
"""

from __future__ import annotations

import hashlib
import io
import os
from pathlib import Path
from typing import Any

import numpy as np

from passo._cache import discarded, private_dir, seal, unseal
from passo._io import write_bytes
from passo.collision.sphere_model import shape_vertices

#: Bumped when the tables' contents, their computation or the file's layout change.
VERSION = 2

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


def check_tables(tables: list[dict[str, Any]], names: list[tuple[str, str]], *, nq: int,
                 links: list[str], max_joints: int = 3) -> str | None:
    """What is wrong with loaded tables (``None``: nothing): every field of the right shape,
    dtype and range — joint indices within the ``nq`` coordinates, pair indices within
    ``links`` and matching the names, grid sizes ≥ 1 with the strides they imply, ``D`` of
    ``prod(n)`` finite values, finite limits, positive steps, finite reaches ≥ 0. A table
    that passes cannot make the compiled queries read outside their arrays."""
    if len(tables) != len(names):
        return f"{len(tables)} tables for {len(names)} pair names"
    for t, (na, nb) in zip(tables, names):
        iq, lo, h, n, strides, D, rho = (np.asarray(t[f]) for f in ("iq", "lo", "h", "n", "strides", "D", "rho"))
        K = iq.shape[0] if iq.ndim == 1 else -1
        if not 1 <= K <= max_joints:
            return f"a table over {K} joints"
        for name, a in (("iq", iq), ("n", n), ("strides", strides)):
            if a.shape != (K,) or a.dtype.kind not in "iu":
                return f"{name} of shape {a.shape} and type {a.dtype}"
        for name, a in (("lo", lo), ("h", h), ("rho", rho)):
            if a.shape != (K,) or a.dtype.kind != "f" or not np.all(np.isfinite(a)):
                return f"{name} not {K} finite numbers"
        if np.any(iq < 0) or np.any(iq >= nq):
            return f"joint index outside 0 … {nq - 1}"
        if np.any(h <= 0) or np.any(rho < 0):
            return "a grid step ≤ 0 or a negative reach"
        if np.any(n < 1) or int(np.prod(n.astype(np.float64))) > 1 << 26:
            return f"grid sizes {n.tolist()}"
        expect = [*np.cumprod(n[::-1])[::-1][1:].tolist(), 1]
        if strides.tolist() != expect:
            return "strides that do not match the grid"
        if D.ndim != 1 or D.dtype.kind != "f" or D.shape[0] != int(np.prod(n)) or not np.all(np.isfinite(D)):
            return "a distance table of the wrong size or with non-finite values"
        pair = t["pair"]
        if len(pair) != 2 or not all(0 <= int(v) < len(links) for v in pair) or pair[0] == pair[1]:
            return f"link pair {pair}"
        if (links[int(pair[0])], links[int(pair[1])]) != (na, nb):
            return f"pair {na}–{nb} stored against links {pair}"
    return None


def _path(directory: str | os.PathLike[str], key: str) -> Path:
    return Path(directory) / f"pair_grid_{key}.npz"


def load_tables(directory: str | os.PathLike[str], key: str, *, nq: int | None = None,
                links: list[str] | None = None) -> tuple[list[dict[str, Any]], list[tuple[str, str]]] | None:
    """The saved ``(tables, pairs)`` under ``key``, or ``None`` (absent, or found wrong: then
    discarded with one line on stderr, and the caller tabulates again). An entry is trusted only
    when its checksum matches (:func:`passo._cache.unseal`) and :func:`check_tables` finds
    nothing wrong (``nq``, ``links``: the reduced model's coordinates and link names); the folder
    must be private to the user (:func:`passo._cache.private_dir`)."""
    if private_dir(directory) is None:
        return None
    path = _path(directory, key)
    if not path.is_file():
        return None
    try:
        payload = unseal(path.read_bytes())
        if payload is None:
            discarded(path, "its checksum does not match its content")
            return None
        with np.load(io.BytesIO(payload), allow_pickle=False) as z:
            T = int(z["count"])
            names = [(str(a), str(b)) for a, b in z["pairs"].tolist()]
            tables = [{f: z[f"{i}_{f}"] for f in _FIELDS} for i in range(T)]
        for t in tables:
            t["pair"] = (int(t["pair"][0]), int(t["pair"][1]))
    except Exception as e:
        discarded(path, f"unreadable: {type(e).__name__}")
        return None
    if nq is not None and links is not None:
        why = check_tables(tables, names, nq=nq, links=links)
        if why is not None:
            discarded(path, why)
            return None
    return tables, names


def save_tables(directory: str | os.PathLike[str], key: str, tables: list[dict[str, Any]],
                pairs: list[tuple[str, str]]) -> None:
    """Save ``tables`` (and the pairs' names) under ``key``, atomically, with a checksum, in a
    folder private to the user (nothing is saved when it is not)."""
    d = private_dir(directory)
    if d is None:
        return
    arrays: dict[str, Any] = {"count": np.array(len(tables)),
                              "pairs": np.array(pairs, dtype=str).reshape(len(pairs), 2)}
    for i, t in enumerate(tables):
        for f in _FIELDS:
            arrays[f"{i}_{f}"] = np.asarray(t[f])
    buf = io.BytesIO()
    np.savez(buf, **arrays)
    write_bytes(_path(d, key), seal(buf.getvalue()), alone=True)  # a cache entry is not an output
