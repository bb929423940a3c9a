"""Example 10: physics — play a planned walk in MuJoCo and measure whether the robot stays up.

Run: ``.venv/bin/python examples/10_simulate.py [ROBOT] [--stabilizer off|zmp|dcm] [-o DIR]``
(default ``passo-mini``). Plans a straight walk of 8 steps with ``passo.walking``, writes it as
a walk directory (``trajectory.csv``, ``com_zmp.csv``, ``footsteps.json``, ``summary.json``),
simulates it with :func:`passo.simulation.simulate_walk_dir` (PD servos with torque limits and
inverse-dynamics feed-forward, free base, floor with friction) and prints ``sim.json``; the plots
``sim_base.png``, ``sim_cop_zmp.png`` and the keyframes ``sim_keyframes.png`` land in DIR.
Then both ankles of the same robot are pitched by 0.8 rad, which tips it over: a fall.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

from passo.robot import load_robot
from passo.simulation import SimulationParams, simulate_trajectory, simulate_walk_dir
from passo.simulation.scenarios import leaning, straight_walk


def write_walk_dir(out: Path, robot, walk) -> None:
    """The files of a walk directory (DESIGN.md) that the simulator reads."""
    out.mkdir(parents=True, exist_ok=True)
    walk.trajectory.to_csv(out / "trajectory.csv")
    cz = walk.com_zmp
    np.savetxt(out / "com_zmp.csv", np.column_stack([cz["time"], cz["com"], cz["zmp"]]), delimiter=",",
               header="time,com_x,com_y,com_z,zmp_x,zmp_y", comments="", fmt="%.9g")
    half = robot.humanoid.foot_separation / 2
    x, y = walk.final_stance
    goal = [{"side": "left", "x": x, "y": y + half, "z": 0.0, "yaw": 0.0},
            {"side": "right", "x": x, "y": y - half, "z": 0.0, "yaw": 0.0}]
    (out / "footsteps.json").write_text(json.dumps({"status": "exact", "footsteps": goal}))
    (out / "summary.json").write_text(json.dumps({"robot_urdf": str(robot.urdf_path), "phases": walk.phases}))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("robot", nargs="?", default="passo-mini", help="URDF/xacro file or built-in name")
    ap.add_argument("--stabilizer", default="off", choices=("off", "zmp", "dcm"))
    ap.add_argument("-o", "--out", default="example-simulate", help="walk directory to write")
    args = ap.parse_args()

    robot = load_robot(args.robot)
    walk = straight_walk(robot, n_steps=8, step_length=0.05)
    out = Path(args.out)
    write_walk_dir(out, robot, walk)
    result = simulate_walk_dir(out, SimulationParams(stabilizer=args.stabilizer), robot=robot)
    record = json.loads((out / "sim.json").read_text())
    record.pop("params")
    print(json.dumps(record, indent=2))
    print(f"walk: {'FELL' if result.fell else 'stayed up'}, final stance {100 * result.goal_error_m:.1f} cm "
          f"from the plan, CoP-ZMP RMS {100 * result.cop_zmp_rms_m:.2f} cm, {result.realtime_factor:.0f}x realtime")

    fall, _ = simulate_trajectory(robot, leaning(robot, 0.8), SimulationParams(keyframes=0))
    verdict = f"fell at t = {fall.fall_time_s:.2f} s" if fall.fell else "stayed up"
    print(f"ankles pitched by 0.8 rad: {verdict}, tilt {np.degrees(fall.max_tilt_rad):.0f} deg")


if __name__ == "__main__":
    main()
