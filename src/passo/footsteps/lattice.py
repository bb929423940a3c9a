"""The state lattice: footholds ``(ix, iy, yaw bin, side)`` as integers, and step tables.

A state is a placed foot: the sole centre in cell ``(ix, iy)`` of a grid of ``cell_size``
(lattice origin = the floor map's origin; the state's position is the cell centre), heading
``b · 2π / num_angle_bins``, and its side (0 left, 1 right). States are encoded as one integer
``((iy · nx + ix) · B + b) · 2 + side`` so the search keeps them in dicts and heaps cheaply.

Because the state position is a cell centre, the cell offset of a step taken from a stance foot
depends only on the stance heading bin, not on its cell: the footstep set is precomputed once
per ``(bin, swing side)`` into integer offsets ``(Δix, Δiy, new bin)`` and an edge cost. Each
discretized step is checked against the step limits *as discretized* (the exact relative pose
between the two lattice poses): when rounding pushes a step out of the limits, the nearest
lattice pose inside them (within one cell and one bin) replaces it. Backward tables are the exact
inverse of the forward ones, so forward and backward search explore the same graph.

Edge cost (Hornung et al. 2012, plus a turning term): ``c = |Δp| + step_cost + turn_cost·|Δθ|``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from passo.errors import InvalidArgument, Unreachable
from passo.footsteps.foot_spec import FootSpec
from passo.footsteps.footstep_set import FootstepSet

LEFT, RIGHT = 0, 1


def wrap_angle(a: NDArray[np.float64] | float) -> NDArray[np.float64]:
    """Angles wrapped to ``[-π, π)``."""
    return (np.asarray(a, dtype=float) + math.pi) % (2 * math.pi) - math.pi


@dataclass(frozen=True)
class Lattice:
    """Discretization of foot poses.

    Attributes:
        origin: World xy [m] of the grid corner (the floor map's origin).
        cell_size: Cell size [m].
        nx, ny: Number of cells along x and y.
        bins: Number of heading bins.
    """

    origin: tuple[float, float]
    cell_size: float
    nx: int
    ny: int
    bins: int

    @classmethod
    def over_map(cls, floor_map: object, cell_size: float, bins: int) -> Lattice:
        """The lattice covering a floor map's area."""
        if not (math.isfinite(cell_size) and cell_size > 0):
            raise InvalidArgument(f"lattice cell size must be positive, got {cell_size!r}")
        if bins < 4 or bins % 2:
            raise InvalidArgument(f"number of angle bins must be an even number ≥ 4, got {bins!r}")
        res = float(floor_map.resolution)  # type: ignore[attr-defined]
        h, w = floor_map.shape  # type: ignore[attr-defined]
        nx = max(1, math.floor(w * res / cell_size + 1e-9))
        ny = max(1, math.floor(h * res / cell_size + 1e-9))
        o = floor_map.origin  # type: ignore[attr-defined]
        return cls((float(o[0]), float(o[1])), float(cell_size), nx, ny, int(bins))

    @property
    def angle_step(self) -> float:
        """Heading bin width [rad]."""
        return 2 * math.pi / self.bins

    def encode(self, ix: object, iy: object, b: object, side: object) -> object:
        """State id(s) of cells, bins and sides (ints or integer arrays)."""
        return ((iy * self.nx + ix) * self.bins + b) * 2 + side  # type: ignore[operator]

    def decode(self, s: int) -> tuple[int, int, int, int]:
        """``(ix, iy, b, side)`` of a state id."""
        rest, side = divmod(s, 2)
        rest, b = divmod(rest, self.bins)
        iy, ix = divmod(rest, self.nx)
        return ix, iy, b, side

    def decode_array(self, s: NDArray[np.int64]) -> tuple[NDArray[np.int64], ...]:
        """Vectorized :meth:`decode`."""
        side = s % 2
        rest = s // 2
        b = rest % self.bins
        rest //= self.bins
        return rest % self.nx, rest // self.nx, b, side

    def pose(self, ix: object, iy: object, b: object) -> tuple[object, object, object]:
        """World ``(x, y, yaw)`` of lattice cells and bins."""
        x = self.origin[0] + (np.asarray(ix) + 0.5) * self.cell_size
        y = self.origin[1] + (np.asarray(iy) + 0.5) * self.cell_size
        return x, y, wrap_angle(np.asarray(b) * self.angle_step)

    def discretize(self, x: object, y: object, yaw: object) -> tuple[NDArray[np.int64], ...]:
        """Cells and bins ``(ix, iy, b)`` of world poses."""
        ix = np.floor((np.asarray(x, float) - self.origin[0]) / self.cell_size).astype(np.int64)
        iy = np.floor((np.asarray(y, float) - self.origin[1]) / self.cell_size).astype(np.int64)
        b = np.round(np.asarray(yaw, float) / self.angle_step).astype(np.int64) % self.bins
        return ix, iy, b

    def inside(self, ix: NDArray[np.int64], iy: NDArray[np.int64]) -> NDArray[np.bool_]:
        """Whether cells lie on the lattice."""
        return (ix >= 0) & (ix < self.nx) & (iy >= 0) & (iy < self.ny)


def relative_step(p0: tuple[object, object, object], p1: tuple[object, object, object],
                  swing: object) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """Step from stance pose ``p0`` to swing pose ``p1`` in the left-swing convention."""
    x0, y0, t0 = (np.asarray(v, float) for v in p0)
    x1, y1, t1 = (np.asarray(v, float) for v in p1)
    c, s = np.cos(t0), np.sin(t0)
    dx = c * (x1 - x0) + s * (y1 - y0)
    dy = -s * (x1 - x0) + c * (y1 - y0)
    dt = wrap_angle(t1 - t0)
    sign = np.where(np.asarray(swing) == LEFT, 1.0, -1.0)
    return dx, dy * sign, dt * sign


def step_cost(dist: NDArray[np.float64], dtheta: NDArray[np.float64], step_cost: float,
              turn_cost: float) -> NDArray[np.float64]:
    """Edge cost ``|Δp| + step_cost + turn_cost·|Δθ|``."""
    return dist + step_cost + turn_cost * np.abs(dtheta)


class StepTable:
    """Forward and backward successor offsets per ``(heading bin, swing side)``.

    ``forward[b * 2 + swing]`` holds, for a stance foot in bin ``b`` whose next swing foot is
    ``swing``, arrays ``(Δix, Δiy, new_bin, cost)``. ``backward[b * 2 + side]`` holds, for a
    placed foot of ``side`` in bin ``b``, the offsets ``(Δix, Δiy, bin, cost)`` of the stance
    states it can be reached from (the stance side is ``1 - side``).
    """

    def __init__(self, lattice: Lattice, spec: FootSpec, fset: FootstepSet, *,
                 step_cost_m: float, turn_cost: float) -> None:
        self.lattice = lattice
        B, cs = lattice.bins, lattice.cell_size
        grid = np.array([-1, 0, 1])
        off = np.stack(np.meshgrid(grid, grid, grid, indexing="ij"), -1).reshape(-1, 3)  # (27, 3)
        fwd: list[list[tuple[int, int, int, float]]] = [[] for _ in range(2 * B)]
        bwd: list[list[tuple[int, int, int, float]]] = [[] for _ in range(2 * B)]
        for swing in (LEFT, RIGHT):
            steps = fset.mirrored("left" if swing == LEFT else "right")
            for b in range(B):
                t0 = b * lattice.angle_step
                c, s = math.cos(t0), math.sin(t0)
                tx = 0.5 * cs + c * steps[:, 0] - s * steps[:, 1]
                ty = 0.5 * cs + s * steps[:, 0] + c * steps[:, 1]
                tt = t0 + steps[:, 2]
                base = np.stack([np.floor(tx / cs), np.floor(ty / cs), np.round(tt / lattice.angle_step)], -1)
                cand = base[:, None, :] + off[None, :, :]  # (N, 27, 3)
                cx = (cand[..., 0] + 0.5) * cs
                cy = (cand[..., 1] + 0.5) * cs
                ct = cand[..., 2] * lattice.angle_step
                dx, dy, dt = relative_step((0.5 * cs, 0.5 * cs, t0), (cx, cy, ct), swing)
                ok = spec.within_limits(dx, dy, dt)
                err = np.hypot(cx - tx[:, None], cy - ty[:, None]) + 0.1 * np.abs(wrap_angle(ct - tt[:, None]))
                err = np.where(ok, err, np.inf)
                pick = np.argmin(err, axis=1)
                seen = set()
                for j in range(len(steps)):
                    k = pick[j]
                    if not np.isfinite(err[j, k]):
                        continue
                    dix, diy, nb = (int(v) for v in cand[j, k])
                    nb %= B
                    if (dix, diy, nb) in seen:
                        continue
                    seen.add((dix, diy, nb))
                    cost = float(step_cost(np.hypot(cx[j, k] - 0.5 * cs, cy[j, k] - 0.5 * cs),
                                           dt[j, k], step_cost_m, turn_cost))
                    fwd[b * 2 + swing].append((dix, diy, nb, cost))
                    bwd[nb * 2 + swing].append((-dix, -diy, b, cost))
        if not any(fwd):
            raise Unreachable("no step of the footstep set fits the step limits once discretized; "
                              "use a finer lattice (cell size, angle bins) or larger steps")
        self.forward = [self._pack(e, B) for e in fwd]
        self.backward = [self._pack(e, B) for e in bwd]
        self.max_cost = max(float(t[3].max()) for t in self.forward if len(t[3]))
        self.max_step = max(float(np.hypot(t[0], t[1]).max()) for t in self.forward if len(t[0])) * cs

    def _pack(self, entries: list[tuple[int, int, int, float]], B: int) -> tuple[NDArray[np.int64], ...]:
        a = np.array(entries, dtype=float).reshape(-1, 4)
        dix, diy, nb = (a[:, k].astype(np.int64) for k in range(3))
        # Offset of the state id without the side bit: id = ((iy*nx + ix)*B + b)*2 + side.
        did = (diy * self.lattice.nx + dix) * (2 * B) + nb * 2
        return dix, diy, nb, a[:, 3].copy(), did  # type: ignore[return-value]
