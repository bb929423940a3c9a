"""Batched sphere check vs the exact check: whole-robot configurations per second.

The robot stands at the built-in room's start; configurations vary (1) the arm joints
uniformly in their limits — the limb-planning case — and (2) every joint uniformly in its limits.
``SphereCollisionChecker.check_batch`` (spheres against the room's distance field, box–box and
sphere–sphere self pairs under the robot's self-collision matrix) is timed on 100,000
configurations at once; the exact check ``RobotCollisionChecker.is_free`` (coal through
pinocchio, the anchor; it stops at the first colliding pair) on the first 3,000 of them, one by
one, in the same run. Both are timed as the best of ``--repeats`` runs, in wall and CPU time
(the machine may be shared: CPU time is the steadier figure). Every configuration the sphere
check calls free is also checked to be free under the exact check (misses must be 0). Both
built-in robots by default (``--robot NAME`` for one).

Targets (issue #3): ≥ 100,000 configurations/s and ≥ 20× the exact check's rate.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from passo.collision import RobotCollisionChecker, SphereCollisionChecker, WorldGeometry
from passo.robot import load_robot
from passo.world.builtin import builtin_world, builtin_world_route

TARGET_RATE = 100_000.0
TARGET_RATIO = 20.0


def room(resolution: float) -> WorldGeometry:
    b = np.array(builtin_world("room").boxes, dtype=float)
    boxes = np.column_stack([(b[:, :3] + b[:, 3:]) / 2, b[:, 3:] - b[:, :3]])
    return WorldGeometry.from_boxes(boxes, resolution, "room")


def configurations(robot, base, joints, n, rng):
    Q = np.tile(robot.q_from(base), (n, 1))
    idx = np.array([robot.joint_q_index(j) for j in joints])
    lo, hi = robot.model.lowerPositionLimit[idx], robot.model.upperPositionLimit[idx]
    Q[:, idx] = rng.uniform(lo, hi, (n, len(idx)))
    return Q


def best_rate(fn, n: int, repeats: int) -> tuple[float, float]:
    """``(wall, cpu)`` rates [1/s] of ``fn`` over ``n`` items: the best of ``repeats`` runs
    (the machine is shared: the best run is the least disturbed one)."""
    wall = cpu = np.inf
    for _ in range(repeats):
        t0, c0 = time.perf_counter(), time.process_time()
        fn()
        wall = min(wall, time.perf_counter() - t0)
        cpu = min(cpu, time.process_time() - c0)
    return n / wall, n / max(cpu, 1e-9)


def bench_robot(name: str, args: argparse.Namespace) -> list[tuple[str, float, float, float]]:
    """Arms and whole-body rates of one robot; returns ``(case, rate, wall ratio, cpu ratio)``."""
    robot = load_robot(name)
    world = room(0.02)
    start, _ = builtin_world_route("room")
    start = (start[0] - 0.45, start[1], start[2])  # close to the wall, arms within reach of it
    reach = robot.humanoid.height
    x, y, _ = start
    region = (np.array([x - reach, y - reach, -0.05]), np.array([x + reach, y + reach, 1.5 * reach]))
    exact = RobotCollisionChecker(robot, world, floor_z=0.0)
    t0 = time.perf_counter()
    fast = SphereCollisionChecker(robot, world, floor_z=0.0, region=region)
    build = time.perf_counter() - t0
    print(f"{robot.name}: {len(fast.spheres)} spheres on {len(fast.spheres.link_names)} links, "
          f"{len(fast.link_pairs)} self pairs; distance field {fast.field.shape} cells of "
          f"{fast.field.cell * 1000:.1f} mm; checker built in {build:.2f} s "
          f"({'compiled' if fast.compiled is not None else 'numpy'} path)")
    arms = [j for side in robot.humanoid.arms.values() for j in side]
    out = []
    for label, joints in (("arms", arms), ("whole body", robot.joint_names)):
        rng = np.random.default_rng(args.seed)
        Q = configurations(robot, start, joints, args.n, rng)
        fast.check_batch(Q[:1000])  # warm-up (the test order is learnt on it)
        maybe = fast.check_batch(Q)
        rate, rate_cpu = best_rate(lambda Q=Q: fast.check_batch(Q), args.n, args.repeats)
        S = Q[: args.exact]
        exact.is_free(S[0])
        free = np.array([exact.is_free(q) for q in S])
        exact_rate, exact_cpu = best_rate(lambda S=S: [exact.is_free(q) for q in S], len(S),
                                          args.repeats)
        misses = int(np.sum(~maybe[: len(S)] & ~free))
        false_alarms = int(np.sum(maybe[: len(S)] & free))
        print(f"  [{label}] sphere {rate:,.0f}/s (CPU {rate_cpu:,.0f}/s); exact {exact_rate:,.0f}/s "
              f"(CPU {exact_cpu:,.0f}/s); ratio x{rate / exact_rate:.1f} (CPU x{rate_cpu / exact_cpu:.1f}); "
              f"exact free {free.mean():.1%}, sphere free {(~maybe[: len(S)]).mean():.1%}, "
              f"false alarms {false_alarms}, misses {misses}")
        met = rate_cpu >= TARGET_RATE and rate_cpu / exact_cpu >= TARGET_RATIO
        print(f"  [{label}] target >= {TARGET_RATE:,.0f}/s and >= x{TARGET_RATIO:.0f} the exact "
              f"check: {'met' if met else 'NOT met'} (CPU time)")
        assert misses == 0, "the sphere check called a colliding configuration free"
        out.append((f"{robot.name} {label}", rate, rate / exact_rate, rate_cpu / exact_cpu))
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--robot", action="append", help="robot(s) to run (default: both built-in)")
    ap.add_argument("--n", type=int, default=100_000)
    ap.add_argument("--exact", type=int, default=3000)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args()
    rows = [r for name in (args.robot or ["robovie-x", "passo-mini"]) for r in bench_robot(name, args)]
    rate = min(r[1] for r in rows)
    wall = min(rows, key=lambda r: r[2])
    cpu = min(rows, key=lambda r: r[3])
    print(f"RESULT sphere check {rate:,.0f} configurations/s at worst (target {TARGET_RATE:,.0f}, "
          f"ratio {rate / TARGET_RATE:.2f}); vs exact at worst x{cpu[3]:.1f} CPU ({cpu[0]}), "
          f"x{wall[2]:.1f} wall ({wall[0]}) (target x{TARGET_RATIO:.0f})")


if __name__ == "__main__":
    main()
