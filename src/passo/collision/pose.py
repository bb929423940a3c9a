"""Is the robot, standing at ``(x, y, yaw)`` on a world, in collision? (thesis §5.9)

The thesis clicked a pose in Rviz and drew the robot green or red. Here the robot takes its
standing configuration (``Robot.q_from((x, y, yaw))``: feet flat, soles at z = 0), is lifted
onto the floor under its soles — the top of the highest surface voxel under the sole corners
between ``STAND_DEPTH`` below the world's floor and ``max_step`` above it (the floor's own
height, :attr:`passo.world.World.floor_z`, which a building's slab puts above z = 0; as the
floor map's standing surfaces) — and checked exactly (:class:`RobotCollisionChecker`) against
the world without the voxels below the sole plane (the floor it stands on) and against itself
under the self-collision matrix.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
import pinocchio as pin

from passo.collision.checker import RobotCollisionChecker
from passo.collision.report import CollisionReport
from passo.collision.world_geometry import WorldGeometry
from passo.errors import NotAHumanoid
from passo.poses import pose2d
from passo.world.floor_projection import STAND_DEPTH


@dataclass(frozen=True)
class PoseCheck:
    """Outcome of a pose check.

    Attributes:
        pose: ``(x, y, yaw)`` [m, m, rad].
        q: the configuration checked (standing, on the floor).
        floor_z: height of the floor under the soles [m].
        report: the exact :class:`CollisionReport` (pairs and links).
        soles: ``{"left": (4, 3), "right": (4, 3)}`` sole corners in the world [m].
    """

    pose: tuple[float, float, float]
    q: np.ndarray
    floor_z: float
    report: CollisionReport
    soles: dict[str, np.ndarray]

    @property
    def free(self) -> bool:
        """True when nothing collides."""
        return not self.report.in_collision

    @property
    def links(self) -> tuple[str, ...]:
        """The colliding links."""
        return self.report.links


def sole_corners(robot: Any, q: np.ndarray) -> dict[str, np.ndarray]:
    """World corners ``(4, 3)`` of each sole at configuration ``q``."""
    spec = getattr(robot, "humanoid", None)
    if spec is None or not getattr(spec, "legs", None):
        raise NotAHumanoid(f"robot {getattr(robot, 'name', '?')!r} has no legs and feet to stand on")
    data = robot.model.createData()
    pin.framesForwardKinematics(robot.model, data, q)
    out = {}
    for side, leg in spec.legs.items():
        M = data.oMf[robot.model.getFrameId(leg.foot_frame)] * leg.T_foot_sole
        c = np.column_stack([leg.sole, np.zeros(len(leg.sole))])
        out[side] = c @ M.rotation.T + M.translation
    return out


def support_height(world: WorldGeometry, xy: np.ndarray, max_step: float, floor_z: float = 0.0) -> float:
    """The floor under the points ``xy (K, 2)``: the highest surface voxel top in
    ``[floor_z − STAND_DEPTH, floor_z + max_step]``.

    A surface voxel is an occupied voxel with free space right above it (a voxel inside a
    wall is no floor; the inside bottom of a hollow slab is, but lies under its top). Returns
    ``floor_z`` when there is none (nothing under the soles: checked on the floor's plane).
    """
    r = world.resolution
    xy = np.asarray(xy, dtype=float)
    lo, hi = xy.min(axis=0) - r, xy.max(axis=0) + r
    c = world.centers
    c = c[np.all((c[:, :2] >= lo) & (c[:, :2] <= hi), axis=1)]
    if len(c) == 0:
        return float(floor_z)
    keys = np.floor(c / r).astype(np.int64)
    kmin = keys.min(axis=0) - 1
    span = keys.max(axis=0) - kmin + 2
    code = ((keys[:, 0] - kmin[0]) * span[1] + (keys[:, 1] - kmin[1])) * span[2] + (keys[:, 2] - kmin[2])
    surface = ~np.isin(code + 1, code)  # the voxel above is free
    cells = np.unique(np.floor(xy / r).astype(np.int64), axis=0)
    under = (keys[:, None, :2] == cells[None]).all(axis=2).any(axis=1)
    tops = c[under & surface, 2] + r / 2
    tops = tops[(tops <= floor_z + max_step + 1e-9) & (tops >= floor_z - STAND_DEPTH - 1e-9)]
    return float(tops.max()) if len(tops) else float(floor_z)


def standing_configuration(robot: Any, world: WorldGeometry, pose: Any, *, max_step: float | None = None,
                           floor_z: float | None = None) -> tuple[np.ndarray, float, dict[str, np.ndarray]]:
    """The robot standing at ``pose`` on the world's floor: ``(q, floor_z, soles)``.

    ``floor_z`` is the world's floor height [m] the support is sought around (default: the
    world's own, ``world.floor_z``, else 0).
    """
    x, y, yaw = pose2d(pose)
    q = np.asarray(robot.q_from((x, y, yaw)), dtype=float).copy()
    soles = sole_corners(robot, q)
    if max_step is None:
        leg = float(getattr(robot.humanoid, "leg_length", 0.2))
        max_step = 0.5 * leg
    pts = np.vstack([s[:, :2] for s in soles.values()] + [s[:, :2].mean(axis=0, keepdims=True) for s in soles.values()])
    if floor_z is None:
        floor_z = getattr(world, "floor_z", None)
    z = support_height(world, pts, max_step, 0.0 if floor_z is None else float(floor_z))
    q[2] += z
    soles = {k: v + np.array([0.0, 0.0, z]) for k, v in soles.items()}
    return q, z, soles


def check_pose(robot: Any, world: Any, pose: Any, *, acm: Any = None,
               max_step: float | None = None, floor_z: float | None = None) -> PoseCheck:
    """Check the robot standing at ``pose = (x, y, yaw)`` on ``world``.

    Args:
        robot: a :class:`passo.robot.Robot`.
        world: a :class:`passo.world.World` or :class:`WorldGeometry`.
        pose: ``(x, y, yaw)`` [m, m, rad].
        acm: the self-collision matrix (default: the robot's own).
        max_step: highest floor the robot may stand on, above the world's floor [m] (default
            half the leg length).
        floor_z: the world's floor height [m] (default: ``world.floor_z``, else 0).

    Returns:
        A :class:`PoseCheck`; ``.free`` and ``.links`` say the answer.

    Raises:
        InvalidArgument: a pose that is not three finite numbers.
        NotAHumanoid: a robot without legs.
    """
    x, y, _ = pose2d(pose)
    reach = 2.0 * float(getattr(getattr(robot, "humanoid", None), "height", 1.0) or 1.0)
    wg = WorldGeometry.from_world(world)
    wg = wg.within(np.array([x - reach, y - reach, -np.inf]), np.array([x + reach, y + reach, np.inf]))
    q, z, soles = standing_configuration(robot, wg, pose, max_step=max_step, floor_z=floor_z)
    checker = RobotCollisionChecker(robot, wg, acm, floor_z=z)
    report = checker.check(q)
    return PoseCheck(pose2d(pose), q, z, report, soles)
