"""Open the web viewer on the built-in room with Robovie-X, plan and walk the demo route.

Run it, open the printed URL, and press Play (or click the floor to set a new goal).
"""

from __future__ import annotations

import time

from passo.robot import load_robot
from passo.viewer import Viewer
from passo.world import builtin_world_route, load_world


def main() -> None:
    start, goal = builtin_world_route("room")
    viewer = Viewer(world=load_world("room"), robot=load_robot("robovie-x"), start=start, goal=goal)
    print("open", viewer.start())
    viewer.set_pose("goal", goal)
    viewer.set_pose("start", start)
    viewer.plan()
    viewer.build_walk()
    try:
        while True:
            time.sleep(1.0)
    except KeyboardInterrupt:
        viewer.stop()


if __name__ == "__main__":
    main()
