"""How close the feet may come: the lateral distance the legs' collision geometry needs.

The footstep planner sees soles; the legs above them are wider (an ankle's housing, a shank's
knee guard, a thigh turned by the hip yaw), so a step that keeps the soles apart can still
bring a foot into the other shank or a thigh into the pelvis. This module measures, for the
robot itself, the smallest lateral distance ``dy`` between the sole centres at which the two
legs stay ``clearance`` apart — as a table over the step's forward offset ``dx`` and turn ``dθ``
(the footstep convention of :mod:`passo.footsteps.foot_spec`: the swing sole's pose in the
stance sole's frame, for a left swing foot).

Each entry comes from whole configurations: the feet placed at the step, the pelvis at the
walk's CoM height with the mean yaw of the feet (as :class:`~passo.walking.WholeBodyIK` holds
it) and the legs from their inverse kinematics; the pelvis over the middle of the feet and over
either foot (the CoM sways between them in double support) for the **ground** table, over the
stance foot with the swing foot lifted by the step height for the **swing** table. The
distance is coal's GJK between the convex hulls of the leg links' geometry (a hull holds the
mesh, so it errs on the safe side) for every pair of links of different legs and every pair
of a leg link and the pelvis that the self-collision matrix tests. Both mirror images (left
and right swing) are measured and the larger need kept. Along ``dy`` the distance is sampled
on a grid and the crossing of ``clearance`` found by linear interpolation; a combination that
does not clear even well outside the standing stance is ``inf`` (forbidden).

Each pair keeps :data:`LEG_CLEARANCE`, or half its own distance in the walk's standing pose
when that is less (so that the standing stance, and a step back into it, stays allowed);
pairs whose hulls touch when standing are not judged.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
import pinocchio as pin
from numpy.typing import ArrayLike, NDArray

LEG_CLEARANCE = 0.01
"""How far apart [m] the planned walk keeps the legs (each other and the pelvis)."""

_GRID_DX, _GRID_TURN, _GRID_DY, _GRID_OUT = 7, 7, 6, 2


@dataclass(frozen=True, eq=False)
class LegClearanceTable:
    """The smallest lateral sole-centre distance the legs allow, over ``(dx, dθ)``.

    Attributes:
        dx: ``(nx,)`` forward offsets [m] (increasing).
        dtheta: ``(nt,)`` turns [rad] (increasing; one value 0 for legs without yaw).
        ground: ``(nx, nt)`` least ``dy`` [m] with both feet on the floor (``inf``: never).
        swing: ``(nx, nt)`` least ``dy`` [m] with the swing foot lifted by ``lift``.
        clearance: the distance kept between the legs [m].
        lift: the swing foot's height for ``swing`` [m].
        standing_distance: the legs' distance in the standing stance [m].
        pair_need, pair_used: per measured pair, the distance kept [m] and whether it is judged
            (what :meth:`LegClearance.slack` applies again on a copy).
    """

    dx: NDArray[np.float64]
    dtheta: NDArray[np.float64]
    ground: NDArray[np.float64]
    swing: NDArray[np.float64]
    clearance: float
    lift: float
    standing_distance: float
    pair_need: NDArray[np.float64] | None = None
    pair_used: NDArray[np.bool_] | None = None

    def min_lateral(self, dx: ArrayLike, dtheta: ArrayLike, *, swing: bool = False) -> NDArray[np.float64]:
        """Least lateral distance ``dy`` [m] for steps ``(dx, dθ)`` (left-swing convention),
        bilinear between the grid values (``inf`` next to a forbidden one); outside the grid
        the nearest edge holds."""
        table = self.swing if swing else self.ground
        dx, dt = np.broadcast_arrays(np.asarray(dx, dtype=float), np.asarray(dtheta, dtype=float))
        i, u = _cell(self.dx, dx)
        j, v = _cell(self.dtheta, dt)
        i1 = np.minimum(i + 1, len(self.dx) - 1)
        j1 = np.minimum(j + 1, len(self.dtheta) - 1)
        a, b, c, d = table[i, j], table[i1, j], table[i, j1], table[i1, j1]
        with np.errstate(invalid="ignore"):
            out = (1 - u) * (1 - v) * a + u * (1 - v) * b + (1 - u) * v * c + u * v * d
        inf = ~np.isfinite(a) | ~np.isfinite(b) | ~np.isfinite(c) | ~np.isfinite(d)
        return np.where(inf, np.inf, out)

    def to_dict(self) -> dict[str, Any]:
        return {"dx": self.dx.tolist(), "dtheta": self.dtheta.tolist(),
                "ground": np.where(np.isfinite(self.ground), self.ground, -1.0).round(5).tolist(),
                "swing": np.where(np.isfinite(self.swing), self.swing, -1.0).round(5).tolist(),
                "clearance": self.clearance, "lift": self.lift, "standing_distance": self.standing_distance}


def _cell(grid: NDArray[np.float64], x: NDArray[np.float64]) -> tuple[NDArray[np.int64], NDArray[np.float64]]:
    """Lower grid index and fraction of each ``x`` (clamped into the grid)."""
    if len(grid) == 1:
        return np.zeros(x.shape, dtype=np.int64), np.zeros(x.shape)
    xc = np.clip(x, grid[0], grid[-1])
    i = np.clip(np.searchsorted(grid, xc, side="right") - 1, 0, len(grid) - 2)
    return i, (xc - grid[i]) / (grid[i + 1] - grid[i])


class LegClearance:
    """The robot's :class:`LegClearanceTable`, measured on first use (``.table``).

    A :class:`~passo.robot.HumanoidSpec` carries one (``leg_clearance``) so that everything
    built from the spec — the footstep limits, the swing paths — knows it; measuring takes
    ~0.1 s for a robot of boxes, ~1 s for one of meshes, so it waits until a walk asks.
    """

    def __init__(self, robot: Any) -> None:
        self._robot: Any = robot
        self._table: LegClearanceTable | None = None
        self._parts: tuple[Any, _LegHulls] | None = None

    def _measuring(self) -> tuple[Any, _LegHulls] | None:
        if self._parts is None and self._robot is not None:
            self._parts = _measuring_parts(self._robot)
            t = self._table
            if t is not None and t.pair_need is not None and t.pair_used is not None \
                    and len(t.pair_need) == len(self._parts[1].need):  # a copy: the needs measured
                self._parts[1].need, self._parts[1].used = t.pair_need.copy(), t.pair_used.copy()
        return self._parts

    @property
    def table(self) -> LegClearanceTable:
        """The table, measured on the first call."""
        if self._table is None:
            self._table = measure_leg_clearance(self._robot, parts=self._measuring())
        return self._table

    def slack(self, feet: dict[str, NDArray[np.float64]], com: NDArray[np.float64],
              yaw: NDArray[np.float64]) -> NDArray[np.float64]:
        """``(N,)`` least ``distance − need`` [m] of every judged pair (pelvis included) with the
        soles at ``feet[side]`` ``(N, 4)`` poses ``x, y, z, yaw``, the CoM at ``com (N, 3)`` and
        the pelvis turned by ``yaw (N,)`` as the walk holds it."""
        self.table  # noqa: B018 - sets the pairs' needs
        parts = self._measuring()
        if parts is None:
            return np.full(len(com), np.inf)
        wb, hulls = parts
        T = {}
        for s, f in feet.items():
            f = np.asarray(f, dtype=float)
            M = np.zeros((len(f), 4, 4))
            c, si = np.cos(f[:, 3]), np.sin(f[:, 3])
            M[:, 0, 0], M[:, 0, 1], M[:, 1, 0], M[:, 1, 1], M[:, 2, 2], M[:, 3, 3] = c, -si, si, c, 1, 1
            M[:, :3, 3] = f[:, :3]
            T[s] = M @ wb.T_sole_foot[s]
        q = wb.configurations(_pelvis_at(wb, np.asarray(com, dtype=float), np.asarray(yaw, dtype=float)),
                              np.asarray(yaw, dtype=float), T)[0]
        return hulls.slack(q)[0]

    def __getstate__(self) -> dict[str, Any]:
        # a copy carries the table once measured (and the robot to pose, the hulls rebuilt
        # on demand), else the robot to measure it with
        return {"table": self._table, "robot": self._robot}

    def __setstate__(self, state: dict[str, Any]) -> None:
        self._robot = state["robot"]
        self._parts = None
        self._table = state["table"]

    def __repr__(self) -> str:
        return f"LegClearance({'measured' if self._table is not None else 'not measured yet'})"


def leg_links(model: pin.Model, spec: Any) -> dict[str, set[str]]:
    """``{side: links}``: the links moved by each leg's first joint, and ``"pelvis"``: the
    links rigidly attached to the pelvis."""
    out: dict[str, set[str]] = {}
    for side in ("left", "right"):
        top = model.getJointId(spec.legs[side].joints[0])
        out[side] = {f.name for f in model.frames
                     if f.type == pin.FrameType.BODY and top in model.supports[f.parentJoint]}
    pelvis_joint = model.frames[model.getFrameId(spec.pelvis)].parentJoint
    out["pelvis"] = {f.name for f in model.frames if f.type == pin.FrameType.BODY
                     and f.parentJoint == pelvis_joint}
    return out


class _LegHulls:
    """The leg and pelvis geometry as convex hulls, with the pairs to measure."""

    def __init__(self, robot: Any) -> None:
        from passo.collision.acm import disabled_link_pairs, geometry_links, robot_acm

        model, gm = robot.model, robot.collision_model
        groups = leg_links(model, robot.humanoid)
        links = geometry_links(model, gm)
        disabled = disabled_link_pairs(robot_acm(robot, None), model, gm)
        self.geom = pin.GeometryModel()
        kind: list[str] = []
        names: list[str] = []
        for obj, link in zip(gm.geometryObjects, links, strict=True):
            group = next((g for g, ls in groups.items() if link in ls), None)
            if group is None:
                continue
            o = obj.copy()
            g = o.geometry
            if hasattr(g, "buildConvexRepresentation"):  # a mesh: its hull (GJK, not a BVH walk)
                g.buildConvexRepresentation(False)
                o.geometry = g.convex
            self.geom.addGeometryObject(o)
            kind.append(group)
            names.append(link)
        legs_only = []
        for i in range(len(kind)):
            for j in range(i + 1, len(kind)):
                if kind[i] == kind[j] or frozenset((names[i], names[j])) in disabled:
                    continue
                legs_only.append("pelvis" not in (kind[i], kind[j]))
                self.geom.addCollisionPair(pin.CollisionPair(i, j))
        self.legs_only = np.array(legs_only, dtype=bool)
        self.data = self.geom.createData()
        self.model = model
        self.mdata = model.createData()
        self.need = np.zeros(len(legs_only))  # per pair: the distance to keep [m]
        self.used = np.ones(len(legs_only), dtype=bool)

    def distances(self, q: NDArray[np.float64]) -> NDArray[np.float64]:
        """Every pair's distance [m] at ``q``."""
        pin.computeDistances(self.model, self.mdata, self.geom, self.data, q)
        return np.fromiter((r.min_distance for r in self.data.distanceResults), float,
                           len(self.data.distanceResults))

    def keep(self, q_standing: NDArray[np.float64], clearance: float) -> float:
        """Set each pair's distance to keep from standing configurations ``(K, nq)``:
        ``clearance``, or half the pair's least standing distance when that is less; pairs
        whose hulls already touch when standing (a hull fills a link's hollows) are not judged.
        Returns the least standing distance of the pairs judged [m]."""
        if not len(self.used):
            return float("inf")
        d = np.min([self.distances(q) for q in q_standing], axis=0)
        self.used = d > 1e-4
        self.need = np.minimum(clearance, 0.5 * d)
        return float(d[self.used].min()) if self.used.any() else float("inf")

    def slack(self, Q: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """``(N,)`` least ``distance − need`` [m] over the pairs judged, all of them and the
        leg–leg ones (``inf``: none)."""
        every, legs = np.full(len(Q), np.inf), np.full(len(Q), np.inf)
        mask_all, mask_legs = self.used, self.used & self.legs_only
        if not mask_all.any():
            return every, legs
        for k, q in enumerate(Q):
            s = self.distances(q) - self.need
            every[k] = s[mask_all].min()
            if mask_legs.any():
                legs[k] = s[mask_legs].min()
        return every, legs


def _measuring_parts(robot: Any) -> tuple[Any, _LegHulls]:
    """The walk's whole-body posing (default parameters) and the legs' hulls."""
    from passo.walking.whole_body import WholeBodyIK

    return WholeBodyIK(robot), _LegHulls(robot)


def _pelvis_at(wb: Any, com: NDArray[np.float64], yaw: NDArray[np.float64]) -> NDArray[np.float64]:
    """Pelvis positions for CoM positions ``(N, 3)`` and yaws, as the standing pose offsets them."""
    c, si = np.cos(yaw), np.sin(yaw)
    off = wb.pelvis_minus_com
    return com + np.stack([c * off[0] - si * off[1], si * off[0] + c * off[1], np.full(len(yaw), off[2])], -1)


def measure_leg_clearance(robot: Any, *, clearance: float = LEG_CLEARANCE, params: Any = None,
                          parts: tuple[Any, _LegHulls] | None = None) -> LegClearanceTable:
    """Measure the robot's :class:`LegClearanceTable` (see the module docstring)."""
    from passo.walking.params import WalkingParams

    spec = robot.humanoid
    lim = spec.step_limits
    params = params or WalkingParams()
    wb, hulls = parts or _measuring_parts(robot)
    sep = float(spec.foot_separation)
    leg = float(spec.leg_length)
    lift = float(params.step_height or 0.12 * leg)
    z_c = wb.default_com_height()

    def configurations(dx: NDArray[np.float64], dy: NDArray[np.float64], dt: NDArray[np.float64],
                       pelvis: float, z: float) -> list[NDArray[np.float64]]:
        """The whole-body configurations of steps ``(dx, dy, dθ)`` (left-swing convention), for
        a left and for a right swing foot: the stance sole at the origin, the swing sole at
        height ``z``, the CoM at the walk's height over the stance foot (``pelvis`` 0), the
        swing foot (1) or between, the pelvis turned by the mean yaw of the feet."""
        n = len(dx)
        out = []
        for sign, stance, swing in ((1.0, "right", "left"), (-1.0, "left", "right")):
            poses = {stance: np.zeros((n, 4)), swing: np.stack([dx, sign * dy, np.full(n, z), sign * dt], -1)}
            T = {}
            for s, f in poses.items():
                M = np.zeros((n, 4, 4))
                c, si = np.cos(f[:, 3]), np.sin(f[:, 3])
                M[:, 0, 0], M[:, 0, 1], M[:, 1, 0], M[:, 1, 1], M[:, 2, 2], M[:, 3, 3] = c, -si, si, c, 1, 1
                M[:, :3, 3] = f[:, :3]
                T[s] = M @ wb.T_sole_foot[s]
            yaw = 0.5 * sign * dt
            com = np.zeros((n, 3))
            com[:, :2] = pelvis * poses[swing][:, :2]
            com[:, 2] = wb.sole_z + z_c
            out.append(wb.configurations(_pelvis_at(wb, com, yaw), yaw, T)[0])
        return out

    def slack(dx: NDArray[np.float64], dy: NDArray[np.float64], dt: NDArray[np.float64],
              pelvis: float, z: float) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Least slack (all pairs, leg–leg pairs) of both mirror images."""
        every, legs = np.full(len(dx), np.inf), np.full(len(dx), np.inf)
        for q in configurations(dx, dy, dt, pelvis, z):
            e, g = hulls.slack(q)
            every, legs = np.minimum(every, e), np.minimum(legs, g)
        return every, legs

    q_stand = [q[0] for pelvis in (0.5, 0.0, 1.0) for q in configurations(np.zeros(1), np.array([sep]),
                                                                         np.zeros(1), pelvis, 0.0)]
    standing = hulls.keep(np.array(q_stand), clearance)
    DX = _through_zero(-lim.max_backward, lim.max_forward, _GRID_DX)
    DT = _through_zero(-lim.max_turn_in, lim.max_turn_out, _GRID_TURN) if lim.has_yaw else np.zeros(1)
    lo = min(float(spec.legs["left"].sole_size[1]), float(lim.max_inward))
    hi = sep + 0.5 * max(0.0, float(lim.max_outward) - sep)
    DY = np.r_[np.linspace(lo, sep, _GRID_DY), np.linspace(sep, hi, _GRID_OUT + 1)[1:]]
    g = np.stack(np.meshgrid(DX, DT, DY, indexing="ij"), -1).reshape(-1, 3)
    shape = (len(DX), len(DT), len(DY))
    ground = np.full(len(g), np.inf)
    for pelvis in (0.5, 0.0, 1.0):  # the CoM sways from foot to foot in double support
        ground = np.minimum(ground, slack(g[:, 0], g[:, 2], g[:, 1], pelvis, 0.0)[0])
    # in the air only the other leg is what a wider path avoids (a thigh lifted into the
    # pelvis is the step's length, not its width)
    swing = np.full(len(g), np.inf)
    for z in (0.5 * lift, lift):
        swing = np.minimum(swing, slack(g[:, 0], g[:, 2], g[:, 1], 0.0, z)[1])
    k = _GRID_DY - 1
    return LegClearanceTable(DX, DT, _crossing(DY, ground.reshape(shape), k),
                             _crossing(DY, swing.reshape(shape), k), float(clearance), lift, standing,
                             hulls.need.copy(), hulls.used.copy())


def _through_zero(lo: float, hi: float, n: int) -> NDArray[np.float64]:
    """``n`` increasing values from ``lo ≤ 0`` to ``hi ≥ 0``, 0 among them (the standing stance's
    own entry is exact), spaced evenly on each side."""
    if hi - lo < 1e-12:
        return np.zeros(1)
    k = int(np.clip(round((n - 1) * -lo / (hi - lo)), 1 if lo < 0 else 0, n - 2 if hi > 0 else n - 1))
    return np.unique(np.r_[np.linspace(lo, 0.0, k + 1), np.linspace(0.0, hi, n - k)])


def _crossing(dy: NDArray[np.float64], d: NDArray[np.float64], k_sep: int) -> NDArray[np.float64]:
    """Per ``(dx, dθ)`` the least lateral distance with a non-negative slack ``d``, sampled at
    ``dy`` (``dy[k_sep]`` the standing separation), by linear interpolation between samples.

    Where the standing separation clears, the answer is the least ``dy`` from which every
    sample up to it clears (``dy[0]`` when all do); where it does not (a turn whose heel
    swings into the other foot), the first wider ``dy`` that clears, ``inf`` when none does.
    Wider steps are the outward limit's business: a leg spread into the pelvis there does not
    forbid the narrower ones.
    """
    out = np.full(d.shape[:2], np.inf)
    for i in range(d.shape[0]):
        for j in range(d.shape[1]):
            row = d[i, j]
            if row[k_sep] >= 0.0:
                bad = np.flatnonzero(row[:k_sep] < 0.0)
                if not len(bad):
                    out[i, j] = dy[0]
                    continue
                k = int(bad[-1])  # row[k] < 0 <= row[k + 1]
            else:
                good = np.flatnonzero(row[k_sep:] >= 0.0)
                if not len(good):
                    continue
                k = k_sep + int(good[0]) - 1
            a, b = row[k], row[k + 1]
            u = -a / (b - a) if b > a else 1.0
            out[i, j] = dy[k] + float(np.clip(u, 0.0, 1.0)) * (dy[k + 1] - dy[k])
    return out
