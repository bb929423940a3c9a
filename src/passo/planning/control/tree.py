"""A tree of control motions: each node a state reached from its parent by a control held for
a number of propagation steps; the propagated steps of the motion are kept (PDST splits
motions, plots draw them)."""

from __future__ import annotations

import numpy as np

from passo.planning.control.phase_space import PhaseSpace
from passo.planning.nearest import StateArray


class ControlTree:
    """Motions rooted at ``root``.

    Attributes:
        nodes: the states (:class:`StateArray`).
        parent, steps: ``(n,)`` parent id (-1 for the root) and duration in steps.
        control: ``(n, m)`` the control from the parent.
        cost: ``(n,)`` time from the root [s].
        alive: ``(n,)`` not pruned (SST).
        segment: per node, the ``(steps, dim)`` propagated states of its motion.
    """

    def __init__(self, space: PhaseSpace, root: np.ndarray, control_dim: int, dt: float,
                 capacity: int = 256) -> None:
        self.space = space
        self.dt = float(dt)
        self.nodes = StateArray(space, capacity)
        self.parent = np.empty(capacity, int)
        self.steps = np.empty(capacity, int)
        self.cost = np.empty(capacity)
        self.alive = np.empty(capacity, bool)
        self.n_children = np.empty(capacity, int)
        self.control = np.empty((capacity, control_dim))
        self.segment: list[np.ndarray] = []
        self.add(np.asarray(root, float), -1, np.zeros(control_dim), 0, np.asarray(root, float)[None])

    def __len__(self) -> int:
        return self.nodes.n

    @property
    def x(self) -> np.ndarray:
        """States of every node, ``(n, dim)``."""
        return self.nodes.states

    def _reserve(self, n: int) -> None:
        if n <= len(self.parent):
            return
        cap = max(n, 2 * len(self.parent))
        for name in ("parent", "steps", "cost", "alive", "n_children", "control"):
            old = getattr(self, name)
            new = np.empty((cap, *old.shape[1:]), old.dtype)
            new[: len(old)] = old
            setattr(self, name, new)

    def add(self, x: np.ndarray, parent: int, u: np.ndarray, steps: int,
            segment: np.ndarray) -> int:
        """Add the motion ``parent --u, steps--> x``; return the new node id."""
        self._reserve(self.nodes.n + 1)
        i = int(self.nodes.add(x[None])[0])
        self.parent[i], self.steps[i] = parent, steps
        self.control[i] = u
        self.cost[i] = (self.cost[parent] if parent >= 0 else 0.0) + steps * self.dt
        self.alive[i] = True
        self.n_children[i] = 0
        if parent >= 0:
            self.n_children[parent] += 1
        self.segment.append(np.asarray(segment, float))
        return i

    def mask(self) -> np.ndarray | None:
        a = self.alive[: len(self)]
        return None if a.all() else a

    def nearest(self, q: np.ndarray) -> np.ndarray:
        """Nearest alive node per query ``(m, dim)``."""
        return self.nodes.nearest(q, self.mask())

    def path_ids(self, i: int) -> list[int]:
        """Node ids from the root to ``i``."""
        out = []
        while i >= 0:
            out.append(int(i))
            i = int(self.parent[i])
        return out[::-1]

    def plan(self, i: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(states (K, dim), controls (K-1, m), durations (K-1,))`` from the root to ``i``."""
        ids = self.path_ids(i)
        return self.x[ids].copy(), self.control[ids[1:]].copy(), self.steps[ids[1:]].copy()

    def remove(self, i: int) -> None:
        """Prune leaf ``i`` (SST)."""
        self.alive[i] = False
        p = int(self.parent[i])
        if p >= 0:
            self.n_children[p] -= 1
