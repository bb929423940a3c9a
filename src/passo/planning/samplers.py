"""Valid-state samplers: uniform, Gaussian (Boor, Overmars & van der Stappen, ICRA 1999) and
obstacle-based (Amato et al., WAFR 1998), batched.

Each draws candidates in batches and keeps the valid ones, so one validity call serves many
samples. ``Gaussian`` keeps a valid state whose Gaussian partner is invalid (it lies near an
obstacle); ``ObstacleBased`` walks from an invalid sample towards a valid one and keeps the
first valid state on the way out (the state just outside the obstacle surface).
"""

from __future__ import annotations

import numpy as np

from passo.planning.validity import MotionValidator


class UniformValidSampler:
    """Uniform samples that pass the validity check."""

    name = "uniform"

    def __init__(self, validator: MotionValidator, rng: np.random.Generator) -> None:
        self.v = validator
        self.rng = rng

    def sample(self, n: int, *, attempts: int = 4) -> np.ndarray:
        """Up to ``n`` valid states, ``(k, dim)`` with ``k <= n`` (``attempts`` batches)."""
        out = []
        have = 0
        for _ in range(attempts):
            x = self.v.space.sample_uniform(self.rng, max(n - have, 1) * 2)
            x = x[self.v.states_valid(x)]
            out.append(x)
            have += len(x)
            if have >= n:
                break
        return np.concatenate(out)[:n] if out else np.zeros((0, self.v.space.dim))


class GaussianValidSampler(UniformValidSampler):
    """Valid states near obstacles: pairs ``(x, x + N(0, σ))`` with exactly one valid.

    Args:
        std: σ [space units]; default 5 % of the space's extent, small enough for the pairs
            to straddle obstacle surfaces.
    """

    name = "gaussian"

    def __init__(
        self, validator: MotionValidator, rng: np.random.Generator, std: float | None = None
    ) -> None:
        super().__init__(validator, rng)
        self.std = std if std is not None else 0.05 * validator.space.max_extent

    def sample(self, n: int, *, attempts: int = 8) -> np.ndarray:
        out: list[np.ndarray] = []
        have = 0
        sp = self.v.space
        for _ in range(attempts):
            m = max(n - have, 1) * 4
            a = sp.sample_uniform(self.rng, m)
            b = sp.sample_gaussian(self.rng, a, self.std)
            ok = self.v.states_valid(np.concatenate([a, b]))
            va, vb = ok[:m], ok[m:]
            keep = np.concatenate([a[va & ~vb], b[vb & ~va]])
            out.append(keep)
            have += len(keep)
            if have >= n:
                break
        return np.concatenate(out)[:n] if out else np.zeros((0, sp.dim))


class ObstacleBasedValidSampler(UniformValidSampler):
    """Valid states just outside obstacles: from an invalid sample, step towards a valid one."""

    name = "obstacle_based"

    def sample(self, n: int, *, attempts: int = 8, steps: int = 16) -> np.ndarray:
        out: list[np.ndarray] = []
        have = 0
        sp = self.v.space
        for _ in range(attempts):
            m = max(n - have, 1) * 4
            x = sp.sample_uniform(self.rng, 2 * m)
            ok = self.v.states_valid(x)
            bad, good = x[~ok], x[ok]
            k = min(len(bad), len(good))
            if k == 0:
                continue
            bad, good = bad[:k], good[:k]
            t = np.arange(1, steps + 1) / steps
            walk = sp.interpolate(bad[:, None, :], good[:, None, :], t[None, :])
            wv = self.v.states_valid(walk.reshape(-1, sp.dim)).reshape(k, steps)
            first = np.argmax(wv, axis=1)
            keep = walk[np.arange(k), first][wv[np.arange(k), first]]
            out.append(keep)
            have += len(keep)
            if have >= n:
                break
        return np.concatenate(out)[:n] if out else np.zeros((0, sp.dim))


SAMPLERS = {
    "uniform": UniformValidSampler,
    "gaussian": GaussianValidSampler,
    "obstacle_based": ObstacleBasedValidSampler,
}
