"""What a collision check answers: data, not prints.

``CollisionReport`` says whether a configuration is in collision and which link pairs touch
(``"world"`` stands for the octree). ``DistanceReport`` is I-COLLIDE's answer for the pairs that
do not touch: the separation distance and the closest points, per pair (Cohen, Lin, Manocha &
Ponamgi, "I-COLLIDE", 1995).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

#: The name a report gives the world's octree in a pair.
WORLD = "world"


@dataclass(frozen=True)
class CollisionReport:
    """Outcome of an exact collision check at one configuration.

    Attributes:
        in_collision: True when at least one tested pair touches.
        pairs: colliding pairs ``(link_a, link_b)``; ``link_b == "world"`` for the octree.
        links: the robot links in any colliding pair, sorted.
    """

    in_collision: bool
    pairs: tuple[tuple[str, str], ...] = ()
    links: tuple[str, ...] = ()

    @classmethod
    def from_pairs(cls, pairs: list[tuple[str, str]]) -> CollisionReport:
        uniq = tuple(sorted(set(pairs)))
        links = tuple(sorted({n for p in uniq for n in p if n != WORLD}))
        return cls(bool(uniq), uniq, links)

    @property
    def self_pairs(self) -> tuple[tuple[str, str], ...]:
        """The colliding pairs between two robot links."""
        return tuple(p for p in self.pairs if WORLD not in p)

    @property
    def world_pairs(self) -> tuple[tuple[str, str], ...]:
        """The colliding pairs between a robot link and the world."""
        return tuple(p for p in self.pairs if WORLD in p)

    def __bool__(self) -> bool:  # a report is truthy when something collides
        return self.in_collision


@dataclass(frozen=True)
class PairDistance:
    """Separation of one geometry pair.

    Attributes:
        link_a, link_b: link names (``link_b`` may be ``"world"``).
        distance: separation [m]; ≤ 0 when the pair touches (coal reports a penetration
            estimate, or 0).
        p_world_a, p_world_b: closest points on each body, world frame [m].
    """

    link_a: str
    link_b: str
    distance: float
    p_world_a: np.ndarray = field(repr=False)
    p_world_b: np.ndarray = field(repr=False)


@dataclass(frozen=True)
class DistanceReport:
    """Distances of every tested pair at one configuration, closest first.

    Attributes:
        pairs: one :class:`PairDistance` per tested geometry pair, sorted by distance.
    """

    pairs: tuple[PairDistance, ...]

    @property
    def min_distance(self) -> float:
        """The smallest separation [m] (``inf`` when nothing is tested)."""
        return self.pairs[0].distance if self.pairs else float("inf")

    @property
    def closest(self) -> PairDistance | None:
        """The closest pair, or ``None`` when nothing is tested."""
        return self.pairs[0] if self.pairs else None

    def between(self, link_a: str, link_b: str) -> PairDistance:
        """The closest geometry pair between two links (``"world"`` allowed)."""
        hits = [p for p in self.pairs if {p.link_a, p.link_b} == {link_a, link_b}]
        if not hits:
            from passo.errors import InvalidArgument

            raise InvalidArgument(f"the pair ({link_a}, {link_b}) is not tested by this checker")
        return hits[0]
