"""Footstep sets: the discrete steps the planner may take, and the reachable region.

A footstep set is a list of swing-foot displacements ``(dx, dy, dθ)`` in the stance sole's
frame, written for a left swing foot and mirrored ``(dx, -dy, -dθ)`` for the right one
(Chestnutt et al. 2005; Hornung's ``footstep_planner``). A **reachability polygon** in the
``(dx, dy)`` plane (the anchor's ``step_range``) narrows the box of the step limits; the last
step onto a goal foot may be any pose inside it, not only one of the set.

Files follow the anchor's layout, as JSON (or YAML when PyYAML is installed)::

    {"footsteps": {"x": [...], "y": [...], "theta": [...]},
     "step_range": {"x": [...], "y": [...]}}            # optional polygon
"""

from __future__ import annotations

import json
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.path import Path as MplPath
from numpy.typing import ArrayLike, NDArray

from passo.errors import FileMissing, InvalidArgument, Unreachable, UnsupportedFormat
from passo.footsteps.foot_spec import FootSpec

# The anchor's NAO set and step range (footstep_planner/config/footsteps_nao.yaml).
NAO_FOOTSTEPS = np.array([
    [0.00, 0.16, 0.00], [0.08, 0.09, 0.00], [-0.04, 0.09, 0.00], [0.00, 0.12, 0.00],
    [0.05, 0.14, 0.00], [0.01, 0.13, -0.50], [0.015, 0.10, 0.50], [0.04, 0.12, 0.30],
    [-0.03, 0.12, 0.50], [0.06, 0.12, 0.00], [0.04, 0.10, 0.00], [-0.02, 0.12, 0.00],
])
NAO_STEP_RANGE = np.array([
    [0.00, 0.15], [0.01, 0.15], [0.02, 0.15], [0.03, 0.14], [0.05, 0.13], [0.06, 0.13],
    [0.07, 0.12], [0.07, 0.09], [-0.03, 0.09], [-0.03, 0.13], [-0.02, 0.14], [-0.01, 0.15],
])


@dataclass(frozen=True, eq=False)
class FootstepSet:
    """Swing-foot displacements (left-swing convention) and an optional reachability polygon.

    Attributes:
        steps: ``(N, 3)`` displacements ``dx, dy [m], dθ [rad]``.
        reach_polygon: ``(M, 2)`` polygon in ``(dx, dy)`` [m], or ``None`` (box limits only).
    """

    steps: NDArray[np.float64]
    reach_polygon: NDArray[np.float64] | None = None

    def __post_init__(self) -> None:
        s = np.asarray(self.steps, dtype=float)
        if s.ndim != 2 or s.shape[1] != 3 or len(s) == 0:
            raise InvalidArgument(
                f"a footstep set needs at least one step (dx, dy, dθ), got shape {s.shape}; "
                "give footsteps x, y and theta lists of equal, non-zero length")
        if not np.all(np.isfinite(s)):
            raise InvalidArgument("footstep set values must be finite numbers")
        object.__setattr__(self, "steps", s)
        if self.reach_polygon is not None:
            p = np.asarray(self.reach_polygon, dtype=float)
            if p.ndim != 2 or p.shape[1] != 2 or len(p) < 3 or not np.all(np.isfinite(p)):
                raise InvalidArgument(f"a step range polygon needs ≥ 3 finite (x, y) points, got {p.shape}")
            object.__setattr__(self, "reach_polygon", p)

    def __len__(self) -> int:
        return len(self.steps)

    def mirrored(self, side: str) -> NDArray[np.float64]:
        """``(N, 3)`` displacements for a ``side`` swing foot."""
        if side == "left":
            return self.steps.copy()
        return self.steps * np.array([1.0, -1.0, -1.0])

    def reachable(self, spec: FootSpec, dx: ArrayLike, dy: ArrayLike, dtheta: ArrayLike,
                  *, tol: float = 1e-9) -> NDArray[np.bool_]:
        """Whether steps (left-swing convention) are inside the limits and the polygon."""
        ok = spec.within_limits(dx, dy, dtheta, tol=tol)
        if self.reach_polygon is not None and ok.any():
            pts = np.stack(np.broadcast_arrays(np.asarray(dx, float), np.asarray(dy, float)), -1)
            inside = MplPath(self.reach_polygon).contains_points(pts.reshape(-1, 2), radius=1e-6)
            inside |= MplPath(self.reach_polygon).contains_points(pts.reshape(-1, 2), radius=-1e-6)
            ok &= inside.reshape(ok.shape)
        return ok

    def validate(self, spec: FootSpec) -> FootstepSet:
        """Check every step against ``spec``'s box limits; returns ``self``.

        The polygon only bounds the exact last step onto a goal foot (as in the anchor, whose
        NAO set itself reaches outside its ``step_range``).

        Raises:
            Unreachable: naming the first step outside the limits or the polygon.
        """
        # soles are rectangles here; a set made for rounder feet (the anchor's NAO set turns a
        # 0.16 m foot by 0.5 rad at 0.1 m) may overlap them: the lattice drops such steps
        ok = spec.within_limits(self.steps[:, 0], self.steps[:, 1], self.steps[:, 2], tol=1e-6,
                                allow_overlap=True)
        if not ok.all():
            i = int(np.flatnonzero(~ok)[0])
            dx, dy, dt = self.steps[i]
            raise Unreachable(
                f"footstep {i} (dx={dx:g}, dy={dy:g}, dθ={dt:g}) is outside what {spec.name} can "
                f"reach (dx ∈ [{-spec.max_backward:g}, {spec.max_forward:g}], dy ∈ "
                f"[{spec.max_inward:g}, {spec.max_outward:g}], dθ ∈ [{-spec.max_turn_in:g}, "
                f"{spec.max_turn_out:g}]{'' if spec.has_yaw else ' (no hip yaw: dθ must be 0)'}"
                f"{', and the step range polygon' if self.reach_polygon is not None else ''}); "
                "remove or shrink that step")
        return self

    def to_dict(self) -> dict[str, Any]:
        """The anchor's file layout."""
        d: dict[str, Any] = {"footsteps": {"x": self.steps[:, 0].tolist(), "y": self.steps[:, 1].tolist(),
                                           "theta": self.steps[:, 2].tolist()}}
        if self.reach_polygon is not None:
            d["step_range"] = {"x": self.reach_polygon[:, 0].tolist(), "y": self.reach_polygon[:, 1].tolist()}
        return d


def nao_footstep_set() -> FootstepSet:
    """The anchor's NAO footstep set (12 steps) with its step range polygon."""
    return FootstepSet(NAO_FOOTSTEPS.copy(), NAO_STEP_RANGE.copy())


def footstep_set_from_limits(spec: FootSpec) -> FootstepSet:
    """A default set of about a dozen steps spanning ``spec``'s limits.

    Forward, half-forward, backward, sideways out and in, and (with hip yaw) turns in place
    and while walking. A robot without hip yaw gets no rotation at all.
    """
    f, b, s = spec.max_forward, spec.max_backward, spec.separation
    o, i = spec.max_outward, spec.max_inward
    steps = [(f, s, 0.0), (0.5 * f, s, 0.0), (-b, s, 0.0), (0.0, o, 0.0), (0.5 * f, o, 0.0),
             (0.5 * f, 0.5 * (s + o), 0.0), (-0.5 * b, o, 0.0), (0.0, i, 0.0), (0.5 * f, i, 0.0)]
    if spec.has_yaw:
        tout, tin = spec.max_turn_out, spec.max_turn_in
        steps += [(0.0, s, tout), (0.0, s, -tin), (0.5 * f, s, 0.5 * tout), (0.5 * f, s, -0.5 * tin),
                  (0.0, 0.5 * (s + o), tout)]
    arr = _clear_of_stance(spec, np.array(steps))
    arr = np.unique(np.round(arr, 9), axis=0)
    moving = ~((np.abs(arr[:, 0]) < 1e-9) & (np.abs(arr[:, 1] - s) < 1e-9) & (np.abs(arr[:, 2]) < 1e-9))
    return FootstepSet(arr[moving]).validate(spec)


def _clear_of_stance(spec: FootSpec, steps: NDArray[np.float64]) -> NDArray[np.float64]:
    """Move each step whose sole would land on the stance sole or nearer than the legs allow (a
    turn at the standing separation) outward to the nearest clear lateral offset; drop it when
    none is in reach."""
    dy_grid = np.linspace(spec.max_inward, spec.max_outward, 257)
    out = []
    for dx, dy, dt in steps:
        if not spec.too_close(dx, dy, dt):
            out.append((dx, dy, dt))
            continue
        cand = dy_grid[dy_grid >= dy]
        clear = cand[~spec.too_close(dx, cand, dt)]
        if len(clear):
            out.append((dx, float(clear[0]), dt))
    return np.array(out, dtype=float).reshape(-1, 3)


def _read_mapping(path: Path) -> Any:
    text = path.read_text()
    if path.suffix.lower() == ".json":
        try:
            return json.loads(text)
        except json.JSONDecodeError as e:
            raise InvalidArgument(f"{path} is not valid JSON: {e}") from e
    if path.suffix.lower() in (".yaml", ".yml"):
        try:
            import yaml
        except ImportError as e:  # pragma: no cover - PyYAML is usually present
            raise UnsupportedFormat(path, [".json"], "footstep set") from e
        try:
            return yaml.safe_load(text)
        except yaml.YAMLError as e:
            raise InvalidArgument(f"{path} is not valid YAML: {e}") from e
    raise UnsupportedFormat(path, [".json", ".yaml", ".yml"], "footstep set")


def load_footstep_set(path: str | os.PathLike[str], spec: FootSpec | None = None) -> FootstepSet:
    """Read a footstep set file (see the module docstring); validated against ``spec`` if given.

    Raises:
        FileMissing: the file does not exist.
        InvalidArgument: the file lacks ``footsteps`` x/y/theta lists of equal length.
        Unreachable: a step lies outside ``spec``'s limits.
    """
    p = Path(path)
    if not p.is_file():
        raise FileMissing(p, "footstep set file")
    data = _read_mapping(p)
    try:
        fs = data["footsteps"]
        x, y, t = (np.asarray(fs[k], dtype=float).reshape(-1) for k in ("x", "y", "theta"))
    except (KeyError, TypeError, ValueError) as e:
        raise InvalidArgument(f"{p}: expected footsteps: {{x: [...], y: [...], theta: [...]}} ({e})") from e
    if not len(x) == len(y) == len(t):
        raise InvalidArgument(f"{p}: footsteps x, y and theta have different lengths "
                              f"({len(x)}, {len(y)}, {len(t)})")
    poly = None
    if isinstance(data, dict) and data.get("step_range") is not None:
        try:
            poly = np.stack([np.asarray(data["step_range"][k], dtype=float) for k in ("x", "y")], -1)
        except (KeyError, TypeError, ValueError) as e:
            raise InvalidArgument(f"{p}: step_range needs x and y lists of equal length ({e})") from e
    fset = FootstepSet(np.stack([x, y, t], -1) if len(x) else np.zeros((0, 3)), poly)
    return fset.validate(spec) if spec is not None else fset
