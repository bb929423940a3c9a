"""Example 12: a Gazebo world in, a ROS 2 bag out.

Writes the built-in room as a Gazebo model folder, a world file that includes it
(``model://room``) with a crate placed by its pose, walks the built-in robot through it, and
exports the walk as a ROS 2 bag (MCAP) — then reads the bag back with rosbags, as
``ros2 bag info`` would.

Run: ``.venv/bin/python examples/12_gazebo_and_ros2.py [-o OUT_DIR]``; open ``OUT_DIR/walk.mcap``
in Foxglove, or ``ros2 bag play OUT_DIR/walk_bag``.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from passo.export import export_ros2
from passo.pipeline import run_scenario
from passo.scenario import scenario_from_dict
from passo.world import load_world
from passo.world.builtin import builtin_world
from passo.world.sdf import write_boxes_sdf

CRATE = """<?xml version="1.0"?>
<sdf version="1.9"><model name="crate"><static>true</static>
  <link name="body"><pose>0 0 0.1 0 0 0</pose>
    <collision name="box"><geometry><box><size>0.2 0.2 0.2</size></box></geometry></collision>
  </link></model></sdf>
"""

WORLD = """<?xml version="1.0"?>
<sdf version="1.9"><world name="room_with_crate">
  <include><uri>model://room</uri></include>
  <include><uri>model://crate</uri><pose>3.75 1.5 0 0 0 0.4</pose></include>
</world></sdf>
"""


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("-o", "--out", default="example-gazebo-ros2", help="output folder")
    args = ap.parse_args()
    out = Path(args.out).resolve()
    models = out / "models"
    write_boxes_sdf(builtin_world("room").boxes, models / "room", name="room")
    (models / "crate").mkdir(parents=True, exist_ok=True)
    (models / "crate" / "model.sdf").write_text(CRATE)
    world_file = out / "room_with_crate.world"
    world_file.write_text(WORLD)

    world = load_world(world_file, resolution=0.02, model_path=[models])
    for m in world.models:
        x, y, z, *_, yaw = m["pose"]
        print(f"model {m['name']:6s} at ({x:.2f}, {y:.2f}, {z:.2f}) yaw {yaw:.2f}: {m['geometries']} shapes")

    room = builtin_world("room")
    scenario = scenario_from_dict({"start": list(room.start), "goal": list(room.goal),
                                   "world": {"source": str(world_file), "model_path": [str(models)],
                                             "resolution": 0.02},
                                   "robot": {"source": "passo-mini"},
                                   "footsteps": {"until_first_solution": True, "time_limit": 20.0}})  # as passo demo
    outcome = run_scenario(scenario, out / "walk")
    print(f"walk: {outcome.summary['steps']} steps, {outcome.summary['duration_s']:.1f} s, "
          f"status {outcome.summary['status']}")

    res = export_ros2(out / "walk", mcap=out / "walk.mcap")
    export_ros2(out / "walk", mcap=out / "walk_bag")
    print(f"wrote {res.mcap} and {out / 'walk_bag'}/")

    from rosbags.highlevel import AnyReader

    with AnyReader([out / "walk_bag"]) as reader:
        for c in reader.connections:
            print(f"  {c.topic:22s} {c.msgtype:36s} {c.msgcount} messages")


if __name__ == "__main__":
    main()
