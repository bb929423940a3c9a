"""A tree of motions over a growing state array: parents, costs, lazy edge flags, removal.

Shared by the tree planners (RRT family, KPIECE family, EST, SBL). Node attributes are numpy
arrays indexed by node id so that selection and bookkeeping stay vectorized; removed nodes stay
in the arrays, masked out by :attr:`Tree.alive`.
"""

from __future__ import annotations

import numpy as np

from passo.planning.nearest import StateArray
from passo.planning.spaces.base import StateSpace


class Tree:
    """Motions rooted at ``root``.

    Attributes:
        nodes: the states (:class:`StateArray`); ``nodes.states[i]`` is node ``i``.
        parent: ``(n,)`` parent id (-1 for the root).
        cost: ``(n,)`` path length from the root.
        alive: ``(n,)`` not removed.
        checked: ``(n,)`` the edge from the parent is known valid (lazy planners).
        children: per node, its children ids.
    """

    def __init__(self, space: StateSpace, root: np.ndarray, capacity: int = 256) -> None:
        self.space = space
        self.nodes = StateArray(space, capacity)
        self.parent = np.empty(capacity, int)
        self.cost = np.empty(capacity)
        self.alive = np.empty(capacity, bool)
        self.checked = np.empty(capacity, bool)
        self.children: list[list[int]] = []
        self.add(np.asarray(root)[None], np.array([-1]))

    def __len__(self) -> int:
        return self.nodes.n

    @property
    def x(self) -> np.ndarray:
        """States of every node (removed ones included), ``(n, dim)``."""
        return self.nodes.states

    @property
    def n_alive(self) -> int:
        return int(self.alive[: self.nodes.n].sum())

    def _reserve(self, n: int) -> None:
        if n > len(self.parent):
            cap = max(n, 2 * len(self.parent))
            for name in ("parent", "cost", "alive", "checked"):
                old = getattr(self, name)
                new = np.empty(cap, old.dtype)
                new[: len(old)] = old
                setattr(self, name, new)

    def add(
        self,
        states: np.ndarray,
        parents: np.ndarray,
        *,
        checked: bool | np.ndarray = True,
    ) -> np.ndarray:
        """Add ``states (k, dim)`` as children of ``parents (k,)``; return the new ids."""
        states = np.atleast_2d(states)
        parents = np.asarray(parents, int).reshape(-1)
        n0 = self.nodes.n
        self._reserve(n0 + len(states))
        idx = self.nodes.add(states)
        self.parent[idx] = parents
        has = parents >= 0
        c = np.zeros(len(idx))
        if np.any(has):
            p = parents[has]
            c[has] = self.cost[p] + self.space.distance(self.x[p], states[has])
        self.cost[idx] = c
        self.alive[idx] = True
        self.checked[idx] = checked
        for i, p in zip(idx, parents):
            self.children.append([])
            if p >= 0:
                self.children[p].append(int(i))
        return idx

    def nearest(self, q: np.ndarray) -> np.ndarray:
        """Nearest alive node per query ``q (m, dim)``."""
        return self.nodes.nearest(q, self._mask())

    def _mask(self) -> np.ndarray | None:
        a = self.alive[: self.nodes.n]
        return None if a.all() else a

    def k_nearest(self, q: np.ndarray, k: int) -> list[np.ndarray]:
        return self.nodes.k_nearest(q, k, self._mask())

    def path_ids(self, i: int) -> list[int]:
        """Node ids from the root to ``i``."""
        out = []
        while i >= 0:
            out.append(int(i))
            i = int(self.parent[i])
        return out[::-1]

    def path(self, i: int) -> np.ndarray:
        """States from the root to node ``i``, ``(K, dim)``."""
        return self.x[self.path_ids(i)].copy()

    def subtree(self, i: int) -> list[int]:
        """``i`` and all its descendants."""
        out, stack = [], [int(i)]
        while stack:
            j = stack.pop()
            out.append(j)
            stack.extend(self.children[j])
        return out

    def remove_subtree(self, i: int) -> list[int]:
        """Remove ``i`` and its descendants; return the removed ids."""
        gone = self.subtree(i)
        self.alive[gone] = False
        p = int(self.parent[i])
        if p >= 0 and i in self.children[p]:
            self.children[p].remove(i)
        return gone

    def reparent(self, i: int, new_parent: int) -> None:
        """Make ``new_parent`` the parent of ``i`` and update the costs below ``i``."""
        old = int(self.parent[i])
        if old >= 0:
            self.children[old].remove(i)
        self.parent[i] = new_parent
        self.children[new_parent].append(i)
        delta = (
            self.cost[new_parent] + float(self.space.distance(self.x[new_parent], self.x[i]))
            - self.cost[i]
        )
        sub = self.subtree(i)
        self.cost[sub] += delta

    def unchecked_edges(self, ids: list[int]) -> list[int]:
        """Of the nodes ``ids`` (a root-to-leaf chain), those whose parent edge is unchecked."""
        return [i for i in ids if self.parent[i] >= 0 and not self.checked[i]]


def check_chain(validator: object, tree: Tree, todo: list[int]) -> list[int]:
    """Check the parent edges of ``todo`` (ordered from the root outwards) in rounds of 1, 2,
    4, … edges per batched call, stopping after the first round that finds an invalid edge
    (as OMPL's lazy planners stop at the first invalid edge from the root). Valid edges are
    marked checked; returns the invalid ones found (empty: the whole chain is valid)."""
    k, width = 0, 1
    while k < len(todo):
        part = todo[k : k + width]
        ok = validator.motions_valid(tree.x[tree.parent[part]], tree.x[part])  # type: ignore[attr-defined]
        tree.checked[np.asarray(part)[ok]] = True
        bad = [i for i, good in zip(part, ok) if not good]
        if bad:
            return bad
        k, width = k + len(part), width * 2
    return []


def join_paths(a: np.ndarray, b_reversed: np.ndarray) -> np.ndarray:
    """Concatenate a start-tree path and a goal-tree path given goal-root first (reversed)."""
    return np.concatenate([a, b_reversed[::-1]])
