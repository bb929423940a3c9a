"""Batched sphere check vs the exact check: whole-robot configurations per second.

The robot stands at the built-in room's start; configurations vary (1) the arm joints
uniformly in their limits — the limb-planning case — and (2) every joint uniformly in its limits.
``SphereCollisionChecker.check_batch`` (spheres against the room's distance field, box–box and
sphere–sphere self pairs under the robot's self-collision matrix) is timed on 100,000
configurations at once; the exact check ``RobotCollisionChecker.is_free`` (coal through
pinocchio, the anchor) on a sample of them, one by one, in the same run. Every configuration the
sphere check calls free is also checked to be free under the exact check (misses must be 0).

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


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--robot", default="robovie-x")
    ap.add_argument("--n", type=int, default=100_000)
    ap.add_argument("--exact", type=int, default=3000)
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args()
    robot = load_robot(args.robot)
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
          f"{fast.field.cell * 1000:.1f} mm built in {build:.2f} s")
    arms = [j for side in robot.humanoid.arms.values() for j in side]
    worst_rate, worst_ratio = np.inf, np.inf
    for label, joints in (("arms", arms), ("whole body", robot.joint_names)):
        rng = np.random.default_rng(args.seed)
        Q = configurations(robot, start, joints, args.n, rng)
        fast.check_batch(Q[:1000])  # warm-up
        t0 = time.perf_counter()
        maybe = fast.check_batch(Q)
        rate = args.n / (time.perf_counter() - t0)
        S = Q[: args.exact]
        t0 = time.perf_counter()
        free = np.array([exact.is_free(q) for q in S])
        exact_rate = len(S) / (time.perf_counter() - t0)
        misses = int(np.sum(~maybe[: len(S)] & ~free))
        false_alarms = int(np.sum(maybe[: len(S)] & free))
        print(f"[{label}] sphere: {rate:,.0f}/s; exact: {exact_rate:,.0f}/s; "
              f"ratio {rate / exact_rate:.1f}; exact free {free.mean():.1%}, sphere free "
              f"{(~maybe[: len(S)]).mean():.1%}, false alarms {false_alarms}, misses {misses}")
        assert misses == 0, "the sphere check called a colliding configuration free"
        worst_rate = min(worst_rate, rate)
        worst_ratio = min(worst_ratio, rate / exact_rate)
    print(f"RESULT sphere check {worst_rate:,.0f} configurations/s (target {TARGET_RATE:,.0f}, "
          f"ratio {worst_rate / TARGET_RATE:.2f}); vs exact x{worst_ratio:.1f} (target x{TARGET_RATIO:.0f})")


if __name__ == "__main__":
    main()
