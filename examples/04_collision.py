"""Collision checking: exact pairs and distances, the pose check, a batch of configurations.

Run: ``.venv/bin/python examples/04_collision.py [-o OUT_DIR]``; writes ``pose.png`` (top and
side views, the robot red against the wall) into OUT_DIR (default ``example-collision``).
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

from passo.collision import RobotCollisionChecker, SphereCollisionChecker, check_pose
from passo.collision.pose_plot import render_pose_check
from passo.robot import load_robot
from passo.world import builtin_world_route, load_world


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("-o", "--out", default="example-collision", help="output folder")
    args = ap.parse_args()
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    robot = load_robot("robovie-x")
    world = load_world("room", resolution=0.02)
    start, _ = builtin_world_route("room")

    # 1. the pose check (thesis 5.9): standing at the route's start, and against a wall
    for pose in (start, (0.03, 0.7, 0.3)):
        res = check_pose(robot, world, pose)
        print(f"pose {pose}: " + ("free" if res.free else "in collision: " + ", ".join(res.links)))
    render_pose_check(robot, world, res, out / "pose.png")
    print(f"wrote {out / 'pose.png'}")

    # 2. exact checks and distances at the start (the floor under the soles dropped)
    exact = RobotCollisionChecker(robot, world, floor_z=0.0)
    q = robot.q_from(start)
    closest = exact.distance(q).closest
    print(f"closest pair at the start: {closest.link_a} – {closest.link_b}, "
          f"{1000 * closest.distance:.1f} mm")

    # 3. a batch of arm configurations near the wall: spheres first, the exact check for the
    #    doubtful ones
    x, y = 0.12, start[1]
    q = robot.q_from((x, y, 0.0))
    h = robot.humanoid.height
    fast = SphereCollisionChecker(robot, world, floor_z=0.0,
                                  region=(np.array([x - h, y - h, -0.05]), np.array([x + h, y + h, 1.5 * h])))
    arms = [robot.joint_q_index(j) for side in robot.humanoid.arms.values() for j in side]
    rng = np.random.default_rng(0)
    Q = np.tile(q, (20_000, 1))
    lo, hi = robot.model.lowerPositionLimit[arms], robot.model.upperPositionLimit[arms]
    Q[:, arms] = rng.uniform(lo, hi, (len(Q), len(arms)))
    t0 = time.perf_counter()
    maybe = fast.check_batch(Q)
    t1 = time.perf_counter()
    free = ~maybe
    free[maybe] = [exact.is_free(qq) for qq in Q[maybe]]
    t2 = time.perf_counter()
    print(f"{len(Q)} arm configurations: {np.sum(~maybe)} surely free by spheres in {t1 - t0:.3f} s, "
          f"{maybe.sum()} re-checked exactly in {t2 - t1:.3f} s; {free.sum()} free in all")


if __name__ == "__main__":
    main()
