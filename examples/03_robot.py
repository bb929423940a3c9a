"""Example 3: a robot — load it, read its humanoid description, frames, planning description.

Run: ``.venv/bin/python examples/03_robot.py [ROBOT] [-o OUT_DIR]`` (default ``passo-mini``);
writes ``frames.png`` (the frame tree, like tf's view_frames) and ``ROBOT.srdf`` (groups,
standing state, virtual joint, self-collision matrix) into OUT_DIR.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from passo.robot import load_robot
from passo.robot.frames import transform, write_frame_tree
from passo.robot.srdf import planning_description, write_srdf


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("robot", nargs="?", default="passo-mini", help="URDF/xacro file or built-in name")
    ap.add_argument("-o", "--out", default="example-robot", help="output folder")
    args = ap.parse_args()
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)

    robot = load_robot(args.robot)
    h = robot.humanoid
    assert h is not None
    print(f"{robot.name}: {len(robot.joint_names)} joints, {h.mass:.2f} kg, {h.height:.3f} m tall")
    for side, leg in h.legs.items():
        print(f"  {side} leg {leg.joints}; foot {leg.foot_frame}, sole {leg.sole_size[0]:.3f} x {leg.sole_size[1]:.3f} m")
    print(f"  arms {h.arms}; head {h.head}; feet {h.foot_separation:.3f} m apart")
    print(f"  step limits {h.step_limits}")

    # the robot standing 1 m ahead, turned left by 30 degrees: where is its left foot?
    q = robot.q_from((1.0, 0.0, np.deg2rad(30.0)))
    left = h.legs["left"]
    T_world_sole = transform(robot, q, "world", left.foot_frame) * left.T_foot_sole
    print(f"  left sole centre in the world: {np.round(T_world_sole.translation, 4)}")
    T_pelvis_foot = transform(robot, q, h.pelvis, left.foot_frame)
    print(f"  left foot seen from the pelvis: {np.round(T_pelvis_foot.translation, 4)}")

    write_frame_tree(robot, out / "frames.png")
    pd = planning_description(robot, samples=10_000, rng=np.random.default_rng(0))
    write_srdf(out / f"{robot.name}.srdf", pd)
    print(f"  self-collision matrix: {pd.matrix.counts()}")
    print(f"wrote {out / 'frames.png'} and {out / (robot.name + '.srdf')}")


if __name__ == "__main__":
    main()
