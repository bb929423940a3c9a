"""Benchmark: the self-collision matrix with 10,000 random samples (target ≤ 10 s per robot).

Anchor, measured in the same run: the same MoveIt Setup Assistant steps done the plain way —
every sample checks every pair still undecided after the Adjacent/Default/Always steps,
and every pair's result is read (what ``disableNeverInCollision`` does per thread), with
pinocchio's plain all-pairs narrow phase. passo's version puts coal's dynamic AABB tree in
front, switches a pair off as soon as it is seen in collision and reads per-pair results only
in samples where something collided. Both must give the same matrix (checked here).

Run: ``.venv/bin/python benchmarks/bench_robot_self_collision.py [--samples N]``.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np
import pinocchio as pin

from passo.robot import load_robot
from passo.robot.self_collision import (
    _PairChecker,
    compute_self_collision_matrix,
    random_configurations,
)

TARGET_S = 10.0


def plain_never(robot, matrix, samples: int, seed: int) -> tuple[set, float]:  # type: ignore[no-untyped-def]
    """The anchor: all undecided pairs checked in every sample (same samples as passo's run)."""
    rng = np.random.default_rng(seed)
    decided = {p for p, r in matrix.disabled.items() if r != "Never"}
    rounds = matrix.always_rounds
    # replay the Always rounds' draws so that the Never samples are the very same configurations
    Q_always = random_configurations(robot, 200 * rounds, rng)
    Q = random_configurations(robot, samples, rng)
    todo = matrix.enabled_pairs() + [p for p, r in matrix.disabled.items() if r == "Never"]
    todo = sorted(set(todo) - decided)
    checker = _PairChecker(robot, todo)
    checker.set_pairs(todo)
    seen: set = set()
    t0 = time.perf_counter()
    for q in np.vstack([Q_always, Q]):
        pin.computeCollisions(robot.model, checker.data, checker.gm, checker.gd, q, False)
        res = checker.gd.collisionResults
        for k, p in enumerate(checker.pair_of):
            if res[k].isCollision():
                seen.add(p)
    return set(todo) - seen, time.perf_counter() - t0


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--samples", type=int, default=10_000)
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args()
    print(f"self-collision matrix, {args.samples} samples (machine shared: timings are noisy)")
    robots: list[tuple[str, str | Path, list[Path]]] = [(n, n, []) for n in ("robovie-x", "passo-mini")]
    for p in map(Path, sys.path):  # a big humanoid with meshes, when example-robot-data is installed
        erd = p / "cmeel.prefix" / "share" / "example-robot-data" / "robots"
        if (erd / "talos_data" / "robots" / "talos_reduced.urdf").is_file():
            robots.append(("talos", erd / "talos_data" / "robots" / "talos_reduced.urdf", [erd]))
            break
    for name, source, pkgs in robots:
        robot = load_robot(source, package_paths=pkgs)
        t0 = time.perf_counter()
        m = compute_self_collision_matrix(robot, samples=args.samples, rng=np.random.default_rng(args.seed))
        t_passo = time.perf_counter() - t0
        never_anchor, t_anchor = plain_never(robot, m, args.samples, args.seed)
        never = {p for p, r in m.disabled.items() if r == "Never"}
        same = "same" if never_anchor == never else f"DIFFERENT ({len(never ^ never_anchor)} pairs)"
        c = m.counts()
        print(f"  {name:<11} {t_passo:6.2f} s  (target ≤ {TARGET_S:.0f} s: {t_passo / TARGET_S:.3f} of it)   "
              f"anchor (all undecided pairs every sample) {t_anchor:6.2f} s  → {t_anchor / t_passo:5.1f}× faster; "
              f"Never set {same}")
        print("              " + ", ".join(f"{k} {v}" for k, v in c.items()))


if __name__ == "__main__":
    main()
