"""``passo export DIR --mcap OUT.mcap [--joint-trajectory OUT.yaml]``: results for ROS 2 tools."""

from __future__ import annotations

import argparse


def register(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    p = sub.add_parser(
        "export", help="a walk directory (or path.json) as a ROS 2 bag (MCAP) and a JointTrajectory YAML",
        description="Write a walk directory (passo walk / passo demo) or a path.json (passo motion) as a "
        "ROS 2 bag in MCAP storage with standard messages (/joint_states, /tf, /tf_static, "
        "/robot_description, /footsteps, /footsteps/path, /com, /zmp, /support_polygon, /sim/… when "
        "simulated, /limb_path), readable by ros2 bag, rosbags and Foxglove; no ROS needed. "
        "OUT ending in .mcap is one MCAP file; any other OUT is a bag folder with metadata.yaml.",
    )
    p.add_argument("source", metavar="DIR", help="walk directory, or a path.json")
    p.add_argument("--mcap", metavar="OUT.mcap", help="the MCAP file to write (or a bag folder OUT without .mcap)")
    p.add_argument("--joint-trajectory", metavar="OUT.yaml",
                   help="also write a trajectory_msgs/JointTrajectory as YAML for ros2 topic pub")
    p.add_argument("--link-tf", action="store_true",
                   help="also every moving joint's transform on /tf (what robot_state_publisher would "
                   "publish): for Foxglove without ROS")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from passo.export import export_ros2

    res = export_ros2(args.source, mcap=args.mcap, joint_trajectory=args.joint_trajectory, link_tf=args.link_tf)
    if res.mcap is not None:
        from passo._io import staged_path

        bag = staged_path(res.mcap)  # published with the YAML at the end of the command
        size = sum(f.stat().st_size for f in ([bag] if bag.is_file() else bag.iterdir()))
        print(f"wrote {res.mcap}: {len(res.counts)} topics, {sum(res.counts.values())} messages, "
              f"{size / 2**20:.2f} MiB")
    if res.joint_trajectory is not None:
        print(f"wrote {res.joint_trajectory}")
    return 0
