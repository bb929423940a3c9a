"""The humanoid description: legs, feet, soles, arms, head, found from any URDF.

Nothing here knows a robot by its names. The legs are found from the geometry at the neutral
configuration (every joint at 0, clipped into its limits): the **feet** are the links whose
collision geometry reaches the lowest point of the robot (within 3 % of its height), reached
from the root through at least three actuated joints; exactly two such kinematic chains must
exist, one on the +y side (left) and one on the −y side (right). The **pelvis** is the
deepest link common to both legs. A **sole** is the bottom face of the foot's collision
geometry: the points within 1 mm of its lowest point give the rectangle (length along x,
width along y of the world at the neutral configuration) and its centre the sole frame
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
    "q = 0, one on the +y side (left) and one on the -y side (right); give them in an override "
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
    low = [lk for lk, p in link_points.items() if p[:, 2].min() <= zmin + tol and lk != tree.root]
    low = [lk for lk in low if len(tree.joints_between(tree.root, lk)) >= 3]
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
    if len(feet) != 2:
        found = ", ".join(sorted(feet)) or "none"
        raise NotAHumanoid(f"found {len(feet)} foot-like chain end(s) ({found}) instead of 2; "
                           + LOOKED_FOR)
    y = {lk: float(link_points[lk][:, 1].mean()) for lk in feet}
    left, right = sorted(feet, key=lambda lk: -y[lk])
    if y[left] - y[right] < 1e-3:
        raise NotAHumanoid(f"the two lowest chains ({left}, {right}) are not side by side in y; "
                           + LOOKED_FOR)
    return {"left": left, "right": right}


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


def step_limits_for(leg_length: float, foot_separation: float, sole_width: float,
                    yaw_range: tuple[float, float] | None) -> StepLimits:
    """Step limits scaled from the leg geometry (see module docstring).

    ``yaw_range`` is the (inward, outward) range [rad] of the left leg's vertical joint, or
    ``None`` when the legs cannot turn.
    """
    L = leg_length
    inward = min(foot_separation, max(sole_width + 0.01, 0.75 * foot_separation))
    turn_in, turn_out = (0.0, 0.0)
    if yaw_range is not None:
        turn_in = float(min(0.3, abs(yaw_range[0])))
        turn_out = float(min(0.5, abs(yaw_range[1])))
    return StepLimits(
        max_forward=0.35 * L, max_backward=0.18 * L, max_inward=inward,
        max_outward=foot_separation + 0.3 * L, max_turn_in=turn_in, max_turn_out=turn_out,
        max_step_up=0.2 * L, max_step_down=0.2 * L, has_yaw=yaw_range is not None,
    )
