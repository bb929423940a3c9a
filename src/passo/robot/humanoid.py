"""The humanoid description: legs, feet, soles, arms, head, found from any URDF.

Nothing here knows a robot by its names. The legs are found from the geometry at the neutral
configuration (every joint at 0, clipped into its limits): the **feet** are the links whose
collision geometry reaches the lowest point of the robot (within 3 % of its height), reached
from the root through at least three actuated joints; exactly two such kinematic chains must
exist, side by side (which is left follows from the robot's heading,
:mod:`passo.robot.leg_analysis`: whatever way the root frame's axes point). The **pelvis** is the
deepest link common to both legs. A **sole** is the bottom face of the foot's collision
geometry: the points within 1 mm of its lowest point give the rectangle (length along the
robot's heading, width across it, at the neutral configuration) and its centre the sole frame
``T_foot_sole``; that face must span at least half the foot's footprint each way (a sphere
or a rounded foot has no sole: give it in the override file). The **arms** and **head** are the actuated joints that drive only the rigid
end links of one side (left, right, or the middle, for the head) — see :func:`find_limbs`.

Step limits are scaled from the leg length after the footstep planner for the Nao (Garimort
& Hornung 2011: forward 0.08 m, backward 0.04 m for a leg of about 0.22 m), and turning is
allowed only when each leg has a joint whose axis is vertical at the neutral configuration.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
import pinocchio as pin

from passo.errors import NotAHumanoid

SIDES = ("left", "right")


@dataclass(frozen=True)
class StepLimits:
    """How far one step may go, relative to the stance foot (sole centres) [m, rad]."""

    max_forward: float
    max_backward: float
    max_inward: float
    max_outward: float
    max_turn_in: float
    max_turn_out: float
    max_step_up: float
    max_step_down: float
    has_yaw: bool

    def to_dict(self) -> dict[str, float | bool]:
        return dict(self.__dict__)


@dataclass(frozen=True)
class LegSpec:
    """One leg: its joints (hip → ankle), hip and foot frames and the sole."""

    side: str
    joints: tuple[str, ...]
    hip_frame: str
    foot_frame: str
    T_foot_sole: pin.SE3
    sole_size: tuple[float, float]

    @property
    def sole(self) -> np.ndarray:
        """``(4, 2)`` sole rectangle corners around the sole centre, counter-clockwise [m]."""
        lx, ly = self.sole_size[0] / 2, self.sole_size[1] / 2
        return np.array([[lx, ly], [-lx, ly], [-lx, -ly], [lx, -ly]])


@dataclass(frozen=True)
class HumanoidSpec:
    """What the walking stack needs to know of a humanoid (see ``docs/interfaces.md``)."""

    pelvis: str
    legs: dict[str, LegSpec]
    arms: dict[str, tuple[str, ...]]
    head: tuple[str, ...]
    foot_separation: float
    leg_length: float
    height: float
    mass: float
    standing: dict[str, float]
    step_limits: StepLimits
    chains: dict[str, tuple[str, str]] = field(default_factory=dict)  # group → (base link, tip link)
    # how close the feet may come for the legs' collision geometry: a
    # passo.robot.leg_clearance.LegClearance (measured on first use; None: soles only)
    leg_clearance: Any = field(default=None, compare=False, repr=False)

    def feet(self) -> dict[str, dict[str, object]]:
        """``{"left": {"frame", "sole": [[x, y], …]}, "right": …}`` as the walk files write it."""
        return {side: {"frame": leg.foot_frame, "sole": leg.sole.tolist()} for side, leg in self.legs.items()}


# --- finding the parts ----------------------------------------------------------------------

LOOKED_FOR = (
    "passo looks for two legs: kinematic chains from the root link with at least 3 actuated "
    "joints, ending in links whose collision geometry reaches the lowest point of the robot at "
    "q = 0, side by side; give them in an override "
    "file ([legs.left] joints/foot_frame) if the URDF cannot show them"
)


@dataclass
class Tree:
    """The link tree, from the URDF description: parent joint and children of each link."""

    root: str
    parent: dict[str, str]  # link → parent link
    parent_joint: dict[str, str]  # link → joint name
    children: dict[str, list[str]]
    actuated: set[str]  # joint names that move (not fixed)
    origin: dict[str, np.ndarray] = field(default_factory=dict)  # link → its frame's position at q = 0 (world)

    def ancestors(self, link: str) -> list[str]:
        """The links from ``link`` up to the root (``link`` first)."""
        out = [link]
        while out[-1] in self.parent:
            out.append(self.parent[out[-1]])
        return out

    def joints_between(self, top: str, link: str) -> list[str]:
        """Actuated joints on the path from ``top`` down to ``link`` (top first)."""
        out: list[str] = []
        for lk in self.ancestors(link):
            if lk == top:
                return out[::-1]
            j = self.parent_joint[lk]
            if j in self.actuated:
                out.append(j)
        raise ValueError(f"{top} is not above {link}")

    def subtree(self, link: str) -> list[str]:
        out, stack = [], [link]
        while stack:
            lk = stack.pop()
            out.append(lk)
            stack.extend(self.children.get(lk, []))
        return out


def find_feet(tree: Tree, link_points: dict[str, np.ndarray]) -> dict[str, str]:
    """The left and right foot links (see module docstring); raises :class:`NotAHumanoid`."""
    if not link_points:
        raise NotAHumanoid("the robot has no collision geometry; " + LOOKED_FOR)
    zmin = min(float(p[:, 2].min()) for p in link_points.values())
    zmax = max(float(p[:, 2].max()) for p in link_points.values())
    tol = max(0.003, 0.03 * (zmax - zmin))
    lowest = [lk for lk, p in link_points.items() if p[:, 2].min() <= zmin + tol and lk != tree.root]
    low = [lk for lk in lowest if len(tree.joints_between(tree.root, lk)) >= 3]
    if lowest and not low:
        counts = sorted({len(tree.joints_between(tree.root, lk)) for lk in lowest})
        raise NotAHumanoid(f"the lowest links ({', '.join(sorted(lowest))}) hang from the root link through "
                           f"{' or '.join(map(str, counts))} actuated joint(s); a leg needs at least 3 (hip, knee, "
                           "ankle); give the legs in an override file ([legs.left] joints/foot_frame) if they "
                           "are there")
    # one foot per chain: the lowest candidate, or, within 2 mm of it, the one nearest the
    # root (a toe below a foot belongs to that foot; a shin above an ankle does not)
    bottom = {lk: float(link_points[lk][:, 2].min()) for lk in low}
    feet = []
    for lk in low:
        chain = [o for o in low if o == lk or o in tree.ancestors(lk) or lk in tree.ancestors(o)]
        z_low = min(bottom[o] for o in chain)
        near = [o for o in chain if bottom[o] <= z_low + 0.002]
        best = min(near, key=lambda o: len(tree.ancestors(o)))
        if best not in feet:
            feet.append(best)
    if len(feet) == 1:
        _raise_if_out_of_reach(tree, link_points, feet[0], zmin)
    if len(feet) != 2:
        found = ", ".join(sorted(feet)) or "none"
        raise NotAHumanoid(f"found {len(feet)} foot-like chain end(s) ({found}) instead of 2; "
                           + LOOKED_FOR)
    xy = {lk: link_points[lk][:, :2].mean(axis=0) for lk in feet}
    left, right = sorted(feet, key=lambda lk: -xy[lk][1])
    if float(np.linalg.norm(xy[left] - xy[right])) < 1e-3:
        raise NotAHumanoid(f"the two lowest chains ({left}, {right}) are not side by side; "
                           + LOOKED_FOR)
    return {"left": left, "right": right}  # by root y: the heading decides the sides


def _raise_if_out_of_reach(tree: Tree, link_points: dict[str, np.ndarray], foot: str, zmin: float) -> None:
    """Raise when the chain end nearest the ground besides ``foot``'s chain cannot reach the
    ground at any configuration (its links, stretched out, are shorter than its first joint's
    height above the ground ``zmin``)."""
    chain = set(tree.ancestors(foot)) | set(tree.subtree(foot))
    others = [lk for lk in link_points if lk not in chain and len(tree.joints_between(tree.root, lk)) >= 3]
    if not others:
        return
    other = min(others, key=lambda lk: float(link_points[lk][:, 2].min()))
    top = common_ancestor(tree, foot, other)
    path = tree.ancestors(other)[: tree.ancestors(other).index(top) + 1][::-1]  # top … other
    origins = [tree.origin[lk] for lk in path[1:] if lk in tree.origin]
    if len(origins) < 2:
        return
    pts = np.asarray(origins)
    reach = float(np.sum(np.linalg.norm(np.diff(pts, axis=0), axis=1)))
    reach += float(np.max(np.linalg.norm(link_points[other] - pts[-1], axis=1)))
    height = float(pts[0][2] - zmin)
    if reach < height - 1e-3:
        raise NotAHumanoid(
            f"found 1 foot-like chain end ({foot}) instead of 2: the chain to {other!r} reaches at most {reach:.3f} m from its "
            f"first joint, which is {height:.3f} m above the ground, so the two feet cannot both touch the "
            "ground at any configuration; check the URDF's leg lengths")


def common_ancestor(tree: Tree, a: str, b: str) -> str:
    """The deepest link above both ``a`` and ``b``."""
    above_b = set(tree.ancestors(b))
    return next(lk for lk in tree.ancestors(a) if lk in above_b)


def sole_from_points(points_world: np.ndarray, T_world_foot: pin.SE3, R_world_sole: np.ndarray, *,
                     link: str) -> tuple[pin.SE3, tuple[float, float]]:
    """The sole frame ``T_foot_sole`` and size (length, width) from the foot's world points.

    ``R_world_sole`` is the sole frame's orientation at the neutral configuration: z up, x the
    robot's forward direction; the rectangle is taken along its axes.
    """
    z0 = float(points_world[:, 2].min())
    local = points_world @ R_world_sole  # coordinates along the sole's axes
    bottom = local[points_world[:, 2] <= z0 + 1e-3]
    lo, hi = bottom[:, :2].min(axis=0), bottom[:, :2].max(axis=0)
    size = (float(hi[0] - lo[0]), float(hi[1] - lo[1]))
    extent = local[:, :2].max(axis=0) - local[:, :2].min(axis=0)
    if min(size) < 0.005 or size[0] < 0.5 * extent[0] or size[1] < 0.5 * extent[1]:
        raise NotAHumanoid(f"foot link {link!r} has no flat bottom face (its lowest face is "
                           f"{size[0]:.3f} x {size[1]:.3f} m); give the sole size in an override "
                           "file ([legs.left] sole = [length, width])")
    centre = R_world_sole @ np.array([(lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, 0.0])
    centre[2] = z0
    return T_world_foot.actInv(pin.SE3(R_world_sole, centre)), size


def lowest_point_sole(points_world: np.ndarray, T_world_foot: pin.SE3, R_world_sole: np.ndarray) -> pin.SE3:
    """``T_foot_sole`` at the middle of the foot's lowest points (for a sole size given by hand)."""
    z0 = float(points_world[:, 2].min())
    bottom = points_world[points_world[:, 2] <= z0 + 1e-3]
    centre = np.array([*bottom[:, :2].mean(axis=0), z0])
    return T_world_foot.actInv(pin.SE3(R_world_sole, centre))


def side_of(y: float, half_width: float) -> str:
    """``left`` (+y), ``right`` (−y) or ``middle`` for a lateral position [m]."""
    if y > half_width:
        return "left"
    if y < -half_width:
        return "right"
    return "middle"


def find_limbs(
    tree: Tree, legs: dict[str, list[str]], pelvis: str, link_y: dict[str, float], half_width: float,
    link_z: dict[str, float] | None = None,
) -> tuple[dict[str, tuple[str, ...]], tuple[str, ...], dict[str, tuple[str, str]]]:
    """Arms (left, right) and head joints, and the (base, tip) link of each limb chain.

    The upper body's branch link ``B`` is the deepest link above every non-leg end link (a
    link moved by an actuated joint with nothing actuated below it), moved up while it has a
    single limb. Each child subtree of ``B`` that holds actuated joints is a limb; its side
    is that of the mean lateral position of its links; its chain goes from ``B`` to the
    deepest link above all its end links (the hand above the fingers, the head above the
    eyes). The left and right limbs with most joints are the arms, the highest middle limb
    is the head.
    """
    link_z = link_z or {}
    leg_joints = {j for js in legs.values() for j in js}
    leg_links: set[str] = set()
    for lk, j in tree.parent_joint.items():
        if j in leg_joints:
            leg_links.update(tree.subtree(lk))

    def actuated_below(lk: str) -> bool:
        return any(tree.parent_joint.get(c) in tree.actuated for c in tree.subtree(lk) if c != lk)

    ends = [lk for lk, j in tree.parent_joint.items()
            if lk not in leg_links and j in tree.actuated and not actuated_below(lk)]
    arms: dict[str, tuple[str, ...]] = {"left": (), "right": ()}
    if not ends:
        return arms, (), {}
    branch = ends[0]
    for e in ends[1:]:
        branch = common_ancestor(tree, branch, e)

    def limbs_of(b: str) -> list[str]:
        return [c for c in tree.children.get(b, []) if c not in leg_links
                and (tree.parent_joint[c] in tree.actuated or actuated_below(c))]

    while len(limbs_of(branch)) < 2 and branch != pelvis and branch in tree.parent:
        branch = tree.parent[branch]
    found: dict[str, list[tuple[int, float, tuple[str, ...], str]]] = {"left": [], "right": [], "middle": []}
    for child in limbs_of(branch):
        sub = tree.subtree(child)
        tips = [e for e in ends if e in sub] or [child]
        tip = tips[0]
        for t in tips[1:]:
            tip = common_ancestor(tree, tip, t)
        joints = tuple(tree.joints_between(branch, tip))
        if not joints:
            continue
        ys = [link_y[lk] for lk in sub if lk in link_y]
        side = side_of(float(np.mean(ys)) if ys else 0.0, half_width)
        found[side].append((len(joints), link_z.get(tip, 0.0), joints, tip))
    chains: dict[str, tuple[str, str]] = {}
    for side in ("left", "right"):
        if found[side]:
            _, _, joints, tip = max(found[side], key=lambda f: f[0])
            arms[side] = joints
            chains[f"{side}_arm"] = (branch, tip)
    head: tuple[str, ...] = ()
    if found["middle"]:
        _, _, head, tip = max(found["middle"], key=lambda f: f[1])
        chains["head"] = (branch, tip)
    return arms, head, chains


LEAN_SHARE = 1.0
"""The share of a leg's lean range the widest step may use (1: the far leg at its roll limit
when the CoM is over the other foot; the length-scaled limit binds first on the built-ins and on
the example-robot-data humanoids, whose rolls reach ±0.5 rad)."""
NO_LEAN_ROLL = 0.35
"""[rad] the pelvis roll that the narrowest step of a leg without ankle roll leaves room for."""
NO_LEAN_STANCE = 0.2
"""[rad] the pelvis turn that the stances of legs without ankle roll leave room for: they stand
and walk with the soles ``cos(0.2)`` of the hips' separation apart (:func:`walking_separation`)."""


def walking_separation(standing_separation: float, lateral_tilt: tuple[float, float] | None) -> float:
    """The lateral sole distance a robot stands and walks at [m]: the standing pose's, or, for
    legs that cannot lean with a flat sole, :data:`NO_LEAN_STANCE`'s narrower one (with the
    soles a hip width apart the pelvis could neither roll nor shift sideways in double support,
    :mod:`passo.walking.pelvis_trade`)."""
    if lateral_tilt is not None and min(lateral_tilt) < 1e-6:
        return float(standing_separation * np.cos(NO_LEAN_STANCE))
    return float(standing_separation)


def step_limits_for(leg_length: float, foot_separation: float, sole_width: float,
                    yaw_range: tuple[float, float] | None, *,
                    lateral_tilt: tuple[float, float] | None = None) -> StepLimits:
    """Step limits scaled from the leg geometry (see module docstring).

    ``yaw_range`` is the (inward, outward) range [rad] of the left leg's vertical joint, or
    ``None`` when the legs cannot turn. ``lateral_tilt`` is how far a leg can lean (inward,
    outward) [rad] with its sole flat (hip roll and ankle roll together,
    :func:`lateral_tilt_of`), ``None`` when unknown: when the CoM comes over one foot the other
    leg leans out by ``asin((w − s/2) / L)`` for a step width ``w`` and a standing separation
    ``s``, so the width stays below ``s/2 + L sin(¾ tilt)``; a leg that cannot lean with a flat
    sole (no ankle roll) keeps every step at the standing separation.
    """
    L = leg_length
    inward = min(foot_separation, max(sole_width + 0.01, 0.75 * foot_separation))
    outward = foot_separation + 0.3 * L
    if lateral_tilt is not None:
        t_in, t_out = lateral_tilt
        outward = max(foot_separation, min(outward, 0.5 * foot_separation + L * np.sin(LEAN_SHARE * t_out)))
        if t_in < 1e-6 or t_out < 1e-6:  # the pelvis rolls and yaws instead: a little narrower only
            inward, outward = foot_separation * np.cos(NO_LEAN_ROLL), foot_separation
    turn_in, turn_out = (0.0, 0.0)
    if yaw_range is not None:
        turn_in = float(min(0.3, abs(yaw_range[0])))
        turn_out = float(min(0.5, abs(yaw_range[1])))
    return StepLimits(
        max_forward=0.35 * L, max_backward=0.18 * L, max_inward=float(inward),
        max_outward=float(outward), max_turn_in=turn_in, max_turn_out=turn_out,
        max_step_up=0.2 * L, max_step_down=0.2 * L, has_yaw=yaw_range is not None,
    )


def lateral_tilt_of(axes: list[np.ndarray], lower: list[float], upper: list[float], values: list[float],
                    forward: np.ndarray, side_sign: float) -> tuple[float, float]:
    """How far a leg can lean inward and outward [rad] with its sole flat.

    ``axes`` are the world axes of the leg's joints (hip first) at the neutral configuration,
    ``forward`` the heading, ``side_sign`` +1 for the left leg, −1 for the right. The roll
    joints (axes along the heading) nearest the hip and nearest the foot lean the leg and turn
    the sole back: the lean is the smaller of their ranges in the two senses; a leg with fewer
    than two roll joints cannot lean with a flat sole (0, 0).
    """
    roll = [k for k, a in enumerate(axes) if abs(float(np.asarray(a) @ forward)) > 0.9]
    if len(roll) < 2:
        return 0.0, 0.0

    def room(k: int, sense: float) -> float:  # range of joint k turning the leg by sense about forward
        d = sense * float(np.sign(np.asarray(axes[k]) @ forward))
        return float(upper[k] - values[k]) if d > 0 else float(values[k] - lower[k])

    hip, ankle = roll[0], roll[-1]
    out = min(room(hip, side_sign), room(ankle, -side_sign))  # left leg out: + about forward
    inn = min(room(hip, -side_sign), room(ankle, side_sign))
    return max(0.0, inn), max(0.0, out)
