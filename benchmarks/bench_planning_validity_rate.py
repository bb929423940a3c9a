"""The batched validity rate against one-state-at-a-time checking.

States per second of: the passo-mini left-arm problem's batched sphere check (one call for N
states) against its exact coal check called once per state; and a vectorized analytic check
(the SE(3) rod) against the same function called once per state (the way OMPL's Python
callback calls it). Target: batched > one-at-a-time; the anchor is the one-at-a-time rate
measured in the same run.

Run: ``.venv/bin/python benchmarks/bench_planning_validity_rate.py``
"""

from __future__ import annotations

import time

import numpy as np

from passo.planning.benchmark import load_problem
from passo.planning.limb import LimbSetup


def rate(fn, x: np.ndarray, batched: bool) -> float:
    t0 = time.perf_counter()
    if batched:
        fn(x)
    else:
        for s in x:
            fn(s[None])
    return len(x) / (time.perf_counter() - t0)


def main() -> None:
    rng = np.random.default_rng(0)
    arm = load_problem("arm_box")
    setup: LimbSetup = arm.problem.is_valid.__self__  # the LimbSetup behind the exact check
    x = arm.problem.space.sample_uniform(rng, 2000)
    spheres_only = lambda s: ~setup.spheres.check_batch(s)  # noqa: E731  (reduced model: q = group state)
    for n in (1, 10, 100, 2000):
        r_b = rate(spheres_only, x[:n], True) if n > 1 else rate(spheres_only, x[:200], False)
        print(f"arm spheres, {n:5d} states per call: {r_b:10.0f} states/s")
    r_exact = rate(setup.valid_exact, x[:500], False)
    r_sph = rate(spheres_only, x, True)
    r_hyb = rate(setup.valid_spheres, x, True)
    print(f"arm exact one at a time: {r_exact:10.0f} states/s (anchor)")
    print(f"arm spheres batched (2000): {r_sph:10.0f} states/s, ratio {r_sph / r_exact:.1f}x "
          f"(target > 1)")
    print(f"arm spheres + exact on flagged (passo default): {r_hyb:10.0f} states/s, "
          f"ratio {r_hyb / r_exact:.1f}x")
    rod = load_problem("rod_hole")
    y = rod.problem.space.sample_uniform(rng, 20000)
    r1 = rate(rod.problem.is_valid, y[:2000], False)
    rb = rate(rod.problem.is_valid, y, True)
    print(f"rod analytic one at a time: {r1:10.0f} states/s (anchor); batched: {rb:10.0f} "
          f"states/s, ratio {rb / r1:.0f}x (target > 1)")


if __name__ == "__main__":
    main()
