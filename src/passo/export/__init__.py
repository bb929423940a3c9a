"""passo's results for other tools: ROS 2 bags (MCAP) with standard messages, JointTrajectory YAML.

``export_ros2(walk_dir, mcap="walk.mcap", joint_trajectory="walk.yaml")`` — what
``passo export DIR --mcap OUT.mcap --joint-trajectory OUT.yaml`` and ``passo walk … --mcap OUT``
do. No ROS installation is needed: rosbags writes the bag (:mod:`passo.export.ros2_bag`).
A live Foxglove WebSocket bridge is not provided: open the bag in Foxglove instead.
"""

from passo.export.export import ExportResult, export_ros2
from passo.export.joint_trajectory_yaml import joint_trajectory_yaml
from passo.export.ros2_bag import Topic, path_json_topics, walk_topics, write_bag

__all__ = ["ExportResult", "Topic", "export_ros2", "joint_trajectory_yaml", "path_json_topics", "walk_topics",
           "write_bag"]
