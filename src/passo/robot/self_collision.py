"""The self-collision matrix, computed as MoveIt's Setup Assistant does.

Following ``compute_default_collisions`` of the MoveIt Setup Assistant (Arm Navigation
Wizard's successor), over the links that have collision geometry:

1. **Adjacent** — links joined by a joint, or joined through links without geometry (each
   geometry-less link makes all its neighbours mutually adjacent, repeated to a fixpoint);
2. **Default** — in collision at the default configuration (each joint at 0, or at the middle
   of its range when 0 is outside it);
3. **Always** — rounds of 200 random configurations (uniform within the joint limits); a
   pair in collision in more than 95 % of a round is disabled; rounds repeat until one
   disables nothing;
4. **Never** — never seen in collision in ``samples`` random configurations (default 10,000),
   counting the configurations of step 3.

Every remaining pair is checked. Each sample is one C++ call (pinocchio's
``computeCollisions`` with coal's dynamic AABB tree as broad phase and coal's exact narrow
phase) over only the pairs still undecided: a pair seen in collision is switched off at once,
so most samples find nothing, and per-pair results are read only for the samples in which
something collided. The same ``rng`` seed gives the same matrix.
"""

from __future__ import annotations

import itertools
from collections.abc import Iterable
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np
import pinocchio as pin

from passo.errors import InvalidArgument

if TYPE_CHECKING:
    from passo.robot.robot import Robot

REASONS = ("Adjacent", "Default", "Always", "Never", "User")

Pair = tuple[str, str]


def pair(a: str, b: str) -> Pair:
    """A link pair in MoveIt's order (alphabetical)."""
    return (a, b) if a < b else (b, a)


@dataclass
class SelfCollisionMatrix:
    """Which link pairs need no self-collision check, and why (MoveIt's allowed collision matrix).

    Attributes:
        links: the links with collision geometry.
        disabled: ``(link_a, link_b)`` (alphabetical) → reason (``Adjacent``, ``Default``,
            ``Always``, ``Never`` or ``User``).
        samples: random configurations used (0 when read from a file without that figure).
        always_rounds: how many rounds the ``Always`` step took (not kept in SRDF files).
    """

    links: tuple[str, ...]
    disabled: dict[Pair, str] = field(default_factory=dict)
    samples: int = 0
    always_rounds: int = 0  # rounds of the Always step (each ``always_round`` samples)

    def is_disabled(self, a: str, b: str) -> bool:
        """True when the pair ``a``–``b`` is never checked."""
        return pair(a, b) in self.disabled

    def reason(self, a: str, b: str) -> str | None:
        """Why a pair is disabled, or ``None`` when it is checked."""
        return self.disabled.get(pair(a, b))

    def enabled_pairs(self) -> list[Pair]:
        """The link pairs that must be checked, alphabetical."""
        return [p for p in itertools.combinations(sorted(self.links), 2) if p not in self.disabled]

    def counts(self) -> dict[str, int]:
        """How many pairs per reason, and how many stay enabled (``Enabled``)."""
        out = {r: 0 for r in REASONS}
        for r in self.disabled.values():
            out[r] = out.get(r, 0) + 1
        out["Enabled"] = len(self.enabled_pairs())
        return out


def _connection_graph(robot: Robot) -> dict[str, set[str]]:
    desc = robot.description
    graph: dict[str, set[str]] = {n: set() for n in desc.links}
    for j in desc.joints.values():
        graph[j.parent].add(j.child)
        graph[j.child].add(j.parent)
    has_geom = {n for n, lk in desc.links.items() if lk.n_collision > 0}
    changed = True
    while changed:
        changed = False
        for link, nbrs in graph.items():
            if link in has_geom:
                continue
            for a, b in itertools.permutations(sorted(nbrs), 2):
                if b not in graph[a]:
                    graph[a].add(b)
                    changed = True
    return graph


def adjacent_pairs(robot: Robot) -> set[Pair]:
    """Pairs of links with geometry that are adjacent (directly or through geometry-less links)."""
    graph = _connection_graph(robot)
    geom_links = set(robot.geometry_link())
    return {pair(a, b) for a, nbrs in graph.items() for b in nbrs
            if a in geom_links and b in geom_links and a != b}


def default_configuration(robot: Robot) -> np.ndarray:
    """MoveIt's default state: each joint at 0, or mid-range when 0 is outside its limits."""
    q = pin.neutral(robot.model)
    for name, lo, hi in zip(robot.joint_names, robot.lower, robot.upper, strict=True):
        i = robot.joint_q_index(name)
        q[i] = 0.0 if lo <= 0.0 <= hi else 0.5 * (lo + hi)
    return q


def random_configurations(robot: Robot, n: int, rng: np.random.Generator) -> np.ndarray:
    """``(n, nq)`` configurations, joints uniform within their limits, root at identity."""
    Q = np.tile(pin.neutral(robot.model), (n, 1))
    idx = np.array([robot.joint_q_index(j) for j in robot.joint_names], dtype=int)
    Q[:, idx] = rng.uniform(robot.lower, robot.upper, size=(n, len(idx)))
    return Q


class _PairChecker:
    """coal checks of a shrinking set of link pairs, behind coal's dynamic AABB tree.

    Every geometry pair of every link pair that may be asked about is a collision pair of one
    pinocchio geometry model, built once; :meth:`set_pairs` only switches pairs on and off
    (``GeometryData.setActiveCollisionPairs``). :meth:`colliding` runs forward kinematics,
    the broad phase and the narrow phase in one C++ call and reads per-pair results only when
    that call found a collision.
    """

    def __init__(self, robot: Robot, pairs: Iterable[Pair] | None = None) -> None:
        self.robot = robot
        self.model = robot.model
        self.data = robot.model.createData()
        self.geom_link = robot.geometry_link()
        self.by_link: dict[str, list[int]] = {}
        for k, lk in enumerate(self.geom_link):
            self.by_link.setdefault(lk, []).append(k)
        self.gm = pin.GeometryModel()
        for obj in robot.collision_model.geometryObjects:
            self.gm.addGeometryObject(obj)
        links = sorted(self.by_link)
        universe = list(pairs) if pairs is not None else list(itertools.combinations(links, 2))
        self.index: dict[Pair, list[int]] = {}
        self.pair_of: list[Pair] = []
        for a, b in universe:
            p = pair(a, b)
            for i in self.by_link.get(a, []):
                for j in self.by_link.get(b, []):
                    self.gm.addCollisionPair(pin.CollisionPair(min(i, j), max(i, j)))
                    self.index.setdefault(p, []).append(len(self.pair_of))
                    self.pair_of.append(p)
        self.gd = pin.GeometryData(self.gm)
        self.manager = pin.BroadPhaseManager_DynamicAABBTreeCollisionManager(self.model, self.gm, self.gd)
        self.ends = [(int(cp.first), int(cp.second)) for cp in self.gm.collisionPairs]
        self.set_pairs([])

    def set_pairs(self, pairs: Iterable[Pair]) -> None:
        """Check only ``pairs`` (link pairs) from now on."""
        n = len(self.gm.geometryObjects)
        active = np.zeros((n, n), dtype=bool)
        self.active: list[int] = []
        for p in pairs:
            for k in self.index.get(pair(*p), []):
                i, j = self.ends[k]
                active[i, j] = active[j, i] = True
                self.active.append(k)
        self.gd.setActiveCollisionPairs(self.gm, active)

    def colliding(self, q: np.ndarray) -> set[Pair]:
        """The link pairs (of the current set) in collision at ``q``."""
        if not self.active:
            return set()
        if not pin.computeCollisions(self.model, self.data, self.manager, q, False):
            return set()
        res = self.gd.collisionResults
        hit = [k for k in self.active if res[k].isCollision()]
        for k in hit:  # the broad phase leaves untested pairs' old results: clear what was read
            res[k].clear()
        return {self.pair_of[k] for k in hit}


def compute_self_collision_matrix(
    robot: Robot,
    *,
    samples: int = 10_000,
    rng: np.random.Generator | None = None,
    always_fraction: float = 0.95,
    always_round: int = 200,
    include_never: bool = True,
) -> SelfCollisionMatrix:
    """The self-collision matrix of ``robot`` (see the module docstring for the steps).

    Args:
        robot: the robot.
        samples: random configurations for the ``Never`` step (MoveIt's default 10,000).
        rng: the random generator (``numpy.random.default_rng(0)`` when ``None``).
        always_fraction: a pair in collision in more than this fraction of a round is ``Always``.
        always_round: configurations per ``Always`` round (MoveIt: 200).
        include_never: run the ``Never`` step.
    """
    if samples < 0 or not 0.0 < always_fraction <= 1.0 or always_round < 1:
        raise InvalidArgument(f"samples must be ≥ 0, always_fraction in (0, 1], always_round ≥ 1 "
                              f"(got {samples}, {always_fraction}, {always_round})")
    rng = rng if rng is not None else np.random.default_rng(0)
    links = tuple(sorted(set(robot.geometry_link())))
    m = SelfCollisionMatrix(links=links, samples=samples if include_never else 0)
    for p in sorted(adjacent_pairs(robot)):
        m.disabled[p] = "Adjacent"
    checker = _PairChecker(robot, m.enabled_pairs())
    checker.set_pairs(m.enabled_pairs())
    for p in sorted(checker.colliding(default_configuration(robot))):
        m.disabled[p] = "Default"
    seen: set[Pair] = set()
    limit = int(always_round * always_fraction)
    while True:
        m.always_rounds += 1
        checker.set_pairs(m.enabled_pairs())
        count: dict[Pair, int] = {}
        for q in random_configurations(robot, always_round, rng):
            for p in checker.colliding(q):
                count[p] = count.get(p, 0) + 1
        seen.update(count)
        found = [p for p, c in count.items() if c > limit]
        for p in sorted(found):
            m.disabled[p] = "Always"
        if not found:
            break
    if include_never:
        todo = [p for p in m.enabled_pairs() if p not in seen]
        checker.set_pairs(todo)
        remaining = set(todo)
        for q in random_configurations(robot, samples, rng):
            hit = checker.colliding(q)
            if hit:
                remaining -= hit
                checker.set_pairs(sorted(remaining))
                if not remaining:
                    break
        for p in sorted(remaining):
            m.disabled[p] = "Never"
    return m
