"""The footstep graph the search runs on: lattice states, the start and goal stances.

Nodes are placed feet (lattice state ids ``≥ 0``) plus two virtual nodes, ``START`` (the start
stance, both feet down) and ``GOAL`` (the goal stance). An edge ``t → s`` is one step: ``s``
is the swing foot placed by a footstep-set step from stance ``t`` (of the other side), its sole
free and (3D mode) flat and within the step-up/down limits.

* ``START → s``: the first step, from either start foot, onto any lattice pose inside the
  reachable region of that foot (box limits and reachability polygon), not only the set's.
* ``t → GOAL``: the exact last step from ``t`` onto the goal foot of the other side — taken
  when that foot lies in ``t``'s reachable region — followed by the closing step that brings
  the second goal foot beside it. Its cost is both steps'.
* ``START → GOAL`` directly when a start foot can step onto the goal.

Forward search expands along edges from ``START``; backward search expands the reversed
edges from ``GOAL`` (the anchor's default), on exactly the same graph, so both find the same
optimum. Successors of a lattice state are computed in one batch with numpy from the
precomputed :class:`~passo.footsteps.lattice.StepTable`.
"""

from __future__ import annotations

import math

import numpy as np

from passo.footsteps.foot_spec import FootSpec
from passo.footsteps.footstep_set import FootstepSet
from passo.footsteps.heuristics import Heuristic
from passo.footsteps.lattice import LEFT, RIGHT, Lattice, StepTable, relative_step, step_cost
from passo.footsteps.sole_check import SoleChecker

START, GOAL = -1, -2
Pose = tuple[float, float, float, float]  # x, y, yaw, z of a sole centre


class FootstepGraph:
    """Search graph between two stances (see the module docstring).

    Args:
        lattice, table, checker, spec, fset: The discretization, step tables, sole checker,
            robot figures and footstep set.
        start, goal: ``[left, right]`` sole-centre poses ``(x, y, yaw, z)``.
        heuristic: Towards the goal feet (forward) or the start feet (backward).
        forward: Search direction.
        step_cost_m, turn_cost: Edge cost terms.
        three_d: Check flatness and step height on the height map.
    """

    def __init__(self, lattice: Lattice, table: StepTable, checker: SoleChecker, spec: FootSpec,
                 fset: FootstepSet, start: list[Pose], goal: list[Pose], heuristic: Heuristic, *,
                 forward: bool, step_cost_m: float, turn_cost: float, three_d: bool) -> None:
        self.lattice, self.table, self.checker = lattice, table, checker
        self.spec, self.fset = spec, fset
        self.start, self.goal = start, goal
        self.heuristic = heuristic
        self.forward = forward
        self.step_cost_m, self.turn_cost = step_cost_m, turn_cost
        self.three_d = three_d
        self.root, self.target = (START, GOAL) if forward else (GOAL, START)
        self.z: dict[int, float] = {}
        self._sole_cache = checker.cache
        res = float(checker.res)
        cs = lattice.cell_size
        cx = lattice.origin[0] + (np.arange(lattice.nx) + 0.5) * cs
        cy = lattice.origin[1] + (np.arange(lattice.ny) + 0.5) * cs
        self._x, self._y = cx, cy
        self._mx = np.floor((cx - checker.origin[0]) / res).astype(np.int64)
        self._my = np.floor((cy - checker.origin[1]) / res).astype(np.int64)
        heuristic.bind(cx, cy, (np.arange(lattice.bins) * lattice.angle_step))
        self._ox = cx - (checker.origin[0] + (self._mx + 0.5) * res)
        self._oy = cy - (checker.origin[1] + (self._my + 0.5) * res)
        # Scalar thresholds of the circle tests on D(c), with the largest lattice-to-map-cell
        # offset (exact when the map cell is 1 or 2 lattice cells, the usual case).
        off = float(np.hypot(np.abs(self._ox).max(), np.abs(self._oy).max()))
        r_free = checker.r_in if checker.mode == "incircle" else checker.r_circ
        self._t_free = r_free + off + checker.half_cell_diag
        self._t_maybe = checker.r_in - off if checker.mode == "recursive" else np.inf
        self._margin = int(max(np.abs(t[0]).max(initial=0) for t in table.forward + table.backward)) + 1
        self._margin = max(self._margin, int(max(np.abs(t[1]).max(initial=0) for t in table.forward + table.backward)) + 1)
        self._flat_my_w = self._my * checker.shape[1]
        self._Dflat = checker.D.ravel()
        self.start_edges = self._connect(start, first=True)
        self.goal_edges = self._connect(goal, first=False)
        self.direct: tuple[float, int] | None = self._direct()
        link = self.goal_edges if forward else self.start_edges
        if link:
            ids = np.fromiter(link.keys(), dtype=np.int64, count=len(link))
            ix, iy, b, side = lattice.decode_array(ids)
            passable = None
            if getattr(heuristic, "slack", None) is not None:  # the cells whose states pass the first sole threshold
                passable = self._Dflat[self._flat_my_w[:, None] + self._mx[None, :]] >= min(self._t_maybe, self._t_free)
            heuristic.calibrate(ix, iy, b, side, np.fromiter(link.values(), float, len(link)), passable=passable)

    # --- edge pieces -------------------------------------------------------------------------

    def edge_cost(self, p0: Pose, p1: Pose, swing: int) -> float:
        """Cost of the step from stance ``p0`` to swing pose ``p1``."""
        dx, dy, dt = relative_step(p0[:3], p1[:3], swing)
        return float(step_cost(np.hypot(dx, dy), dt, self.step_cost_m, self.turn_cost))

    def step_ok(self, p0: Pose, p1: Pose, swing: int, *, polygon: bool = True) -> bool:
        """Whether the step from ``p0`` to ``p1`` respects the limits (and polygon)."""
        dx, dy, dt = relative_step(p0[:3], p1[:3], swing)
        ok = self.fset.reachable(self.spec, dx, dy, dt) if polygon else self.spec.within_limits(dx, dy, dt)
        if self.three_d:
            dz = p1[3] - p0[3]
            ok = ok & (dz <= self.spec.max_step_up + 1e-9) & (dz >= -self.spec.max_step_down - 1e-9)
        return bool(ok)

    def _connect(self, feet: list[Pose], *, first: bool) -> dict[int, float]:
        """Lattice states joined to a stance: first steps from it, or last steps onto it."""
        lat = self.lattice
        sp = self.spec
        edges: dict[int, float] = {}
        turn = max(sp.max_turn_in, sp.max_turn_out) if sp.has_yaw else 0.0
        nb = min(lat.bins // 2, math.ceil(turn / lat.angle_step) + 1)
        box = np.array([[u, v] for u in (-sp.max_backward, sp.max_forward)
                        for v in (sp.max_inward, sp.max_outward)])  # step box corners, left swing
        for side in (LEFT, RIGHT):
            foot = feet[side]
            other = feet[1 - side]
            fb = lat.discretize(foot[0], foot[1], foot[2])[2]
            # Candidate cells: the world-axis bounding box of the step box placed at the foot
            # (first steps) or inverted around it for every turn (last steps), plus a cell.
            sgn = 1.0 if (1 - side if first else side) == LEFT else -1.0
            corners = box * [1.0, sgn]
            yaws = foot[2] + (np.zeros(1) if first else np.linspace(-turn, turn, 7))
            c, s_ = np.cos(yaws)[:, None], np.sin(yaws)[:, None]
            px = c * corners[:, 0] - s_ * corners[:, 1]
            py = s_ * corners[:, 0] + c * corners[:, 1]
            if not first:
                px, py = -px, -py
            lo_x, hi_x = (math.floor((foot[0] + v - lat.origin[0]) / lat.cell_size) for v in (px.min(), px.max()))
            lo_y, hi_y = (math.floor((foot[1] + v - lat.origin[1]) / lat.cell_size) for v in (py.min(), py.max()))
            bins = np.unique((int(fb) + np.arange(-nb, nb + 1)) % lat.bins)
            ix, iy, b = (a.ravel() for a in np.meshgrid(np.arange(lo_x - 1, hi_x + 2), np.arange(lo_y - 1, hi_y + 2),
                                                        bins, indexing="ij"))
            keep = lat.inside(ix, iy)
            ix, iy, b = ix[keep], iy[keep], b[keep]
            x, y, t = (np.asarray(v, dtype=float) for v in lat.pose(ix, iy, b))
            cand_side = 1 - side
            if first:  # stance = start foot `side`, swing = candidate of the other side
                dx, dy, dt = relative_step(foot[:3], (x, y, t), cand_side)
            else:      # stance = candidate, swing = goal foot `side`
                dx, dy, dt = relative_step((x, y, t), foot[:3], side)
            ok = self.fset.reachable(self.spec, dx, dy, dt)
            if not ok.any():
                continue
            ix, iy, b = ix[ok], iy[ok], b[ok]
            x, y, t, dx, dy, dt = x[ok], y[ok], t[ok], dx[ok], dy[ok], dt[ok]
            ok = self.checker.free(x, y, t)
            z = np.zeros(len(x))
            if self.three_d:
                z, flat = self.checker.sole_height(x, y, t)
                dz = (z - foot[3]) if first else (foot[3] - z)
                ok &= flat & (dz <= self.spec.max_step_up + 1e-9) & (dz >= -self.spec.max_step_down - 1e-9)
            cost = step_cost(np.hypot(dx, dy), dt, self.step_cost_m, self.turn_cost)
            if not first:
                cost = cost + self.edge_cost(foot, other, 1 - side)
            ids = lat.encode(ix, iy, b, cand_side)
            for s, c, zz in zip(np.asarray(ids)[ok].tolist(), cost[ok].tolist(), z[ok].tolist()):
                edges[s] = c
                self.z[s] = zz
        return edges

    def _direct(self) -> tuple[float, int] | None:
        """``(cost, first swing side)`` of a plan with no lattice step, if any."""
        best: tuple[float, int] | None = None
        for a in (LEFT, RIGHT):
            stance, land, close = self.start[1 - a], self.goal[a], self.goal[1 - a]
            if self.step_ok(stance, land, a):
                c = self.edge_cost(stance, land, a) + self.edge_cost(land, close, 1 - a)
                if best is None or c < best[0]:
                    best = (c, a)
        return best

    # --- search interface ---------------------------------------------------------------------

    def heuristic_of_root(self) -> float:
        """``h`` of the root: towards the target stance, from the root stance's feet."""
        feet = self.start if self.forward else self.goal
        return float(np.min(self.heuristic.with_turn(np.array([f[0] for f in feet]), np.array([f[1] for f in feet]),
                                                     np.array([f[2] for f in feet]))))

    def expand(self, s: int) -> tuple[list[int], list[float], list[float]]:
        """All successors of ``s`` in search direction, with edge costs and heuristic values."""
        if s < 0:
            return self._expand_virtual(s)
        lat = self.lattice
        nx, B = lat.nx, lat.bins
        side = s & 1
        rest = s >> 1
        b = rest % B
        cell = rest // B
        iy, ix = divmod(cell, nx)
        if self.forward:
            new_side = 1 - side
            dix, diy, nb, cost, did = self.table.forward[b * 2 + new_side]
        else:
            new_side = 1 - side
            dix, diy, nb, cost, did = self.table.backward[b * 2 + side]
        nix = dix + ix
        niy = diy + iy
        m = self._margin
        if not (m <= ix < nx - m and m <= iy < lat.ny - m):
            ins = (nix >= 0) & (nix < nx) & (niy >= 0) & (niy < lat.ny)
            nix, niy, nb, cost, did = nix[ins], niy[ins], nb[ins], cost[ins], did[ins]
        d = self._Dflat[self._flat_my_w[niy] + self._mx[nix]]
        ok = d >= self._t_free
        und = ~ok & (d >= self._t_maybe)
        if und.any():
            self._resolve(ok, np.flatnonzero(und), cell * (2 * B) + did, nix, niy, nb)
        ck = self.checker
        ids = cell * (2 * B) + did + new_side
        if self.three_d:
            z, flat = ck.sole_height(self._x[nix], self._y[niy], nb * lat.angle_step)
            z0 = self.z.get(s, 0.0)
            dz = (z - z0) if self.forward else (z0 - z)
            ok &= flat & (dz <= self.spec.max_step_up + 1e-9) & (dz >= -self.spec.max_step_down - 1e-9)
            for k, zz in zip(ids[ok].tolist(), z[ok].tolist()):
                self.z[k] = zz
        if not ok.all():
            ids, cost, nix, niy, nb = ids[ok], cost[ok], nix[ok], niy[ok], nb[ok]
        out_ids = ids.tolist()
        out_cost = cost.tolist()
        out_h = self.heuristic.at_cells(nix, niy, nb, new_side).tolist()
        link = self.goal_edges if self.forward else self.start_edges
        c = link.get(s)
        if c is not None:
            out_ids.append(self.target)
            out_cost.append(c)
            out_h.append(0.0)
        return out_ids, out_cost, out_h

    def _resolve(self, ok: np.ndarray, u: np.ndarray, keys: np.ndarray, nix: np.ndarray,
                 niy: np.ndarray, nb: np.ndarray) -> None:
        """Recursive sole checks of the undecided successors ``u``, cached per (cell, bin)."""
        cache = self._sole_cache
        todo = []
        for k, key in zip(u.tolist(), keys[u].tolist()):
            v = cache.get(key)
            if v is None:
                todo.append(k)
            else:
                ok[k] = v
        if todo:
            t = np.array(todo)
            res = self.checker.free(self._x[nix[t]], self._y[niy[t]], nb[t] * self.lattice.angle_step)
            ok[t] = res
            cache.update(zip(keys[t].tolist(), res.tolist()))

    def heuristic_of(self, ids: list[int]) -> list[float]:
        """``h`` of states (lattice ids; the virtual root and target too)."""
        a = np.asarray(ids, dtype=np.int64)
        out = np.zeros(len(a))
        lat = a >= 0
        if lat.any():
            ix, iy, b, side = self.lattice.decode_array(a[lat])
            out[lat] = self.heuristic.at_cells(ix, iy, b, side)
        out[a == self.root] = self.heuristic_of_root()
        return out.tolist()

    def target_links(self) -> dict[int, float]:
        """States with an edge into the target (search direction), with the edge cost."""
        links = dict(self.goal_edges if self.forward else self.start_edges)
        if self.direct is not None:
            links[self.root] = self.direct[0]
        return links

    def _expand_virtual(self, s: int) -> tuple[list[int], list[float], list[float]]:
        edges = self.start_edges if s == START else self.goal_edges
        if s != self.root:
            return [], [], []
        ids = np.fromiter(edges.keys(), dtype=np.int64, count=len(edges))
        ix, iy, b, side = self.lattice.decode_array(ids)
        hs = self.heuristic.at_cells(ix, iy, b, side).tolist() if len(ids) else []
        out_ids, out_cost = ids.tolist(), list(edges.values())
        if self.direct is not None:
            out_ids.append(self.target)
            out_cost.append(self.direct[0])
            hs.append(0.0)
        return out_ids, out_cost, hs

    # --- from a path to footsteps -----------------------------------------------------------

    def footholds(self, path: list[int]) -> list[tuple[int, Pose]]:
        """``(side, pose)`` of every foot of a root → target path, start stance to goal stance."""
        order = path if self.forward else path[::-1]
        inner = [s for s in order if s >= 0]
        if inner:
            first = inner[0] & 1
            last = inner[-1] & 1
        else:
            assert self.direct is not None
            first = self.direct[1]
            last = 1 - first
        out: list[tuple[int, Pose]] = [(first, self.start[first]), (1 - first, self.start[1 - first])]
        for s in inner:
            ix, iy, b, side = self.lattice.decode(s)
            x, y, t = self.lattice.pose(ix, iy, b)
            out.append((side, (float(x), float(y), float(t), float(self.z.get(s, 0.0)))))  # type: ignore[arg-type]
        if inner:
            out += [(1 - last, self.goal[1 - last]), (last, self.goal[last])]
        else:
            out += [(first, self.goal[first]), (1 - first, self.goal[1 - first])]
        return out

    def path_cost(self, feet: list[tuple[int, Pose]]) -> float:
        """Sum of the step costs of a foothold sequence (the start stance is free)."""
        return sum(self.edge_cost(feet[i - 1][1], feet[i][1], feet[i][0]) for i in range(2, len(feet)))


def foot_poses(pose: tuple[float, float, float], separation: float) -> list[tuple[float, float, float]]:
    """``[left, right]`` sole-centre poses ``(x, y, yaw)`` of a robot pose: ``± separation / 2``."""
    x, y, t = pose
    hx, hy = -math.sin(t) * 0.5 * separation, math.cos(t) * 0.5 * separation
    return [(x + hx, y + hy, t), (x - hx, y - hy, t)]

