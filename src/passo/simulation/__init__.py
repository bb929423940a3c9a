"""Physics: the walk played in MuJoCo with PD joint servos, measured instead of looked at.

Chapter 10 of the thesis put the robot into Gazebo (ODE) with a PD controller plugin (pgain,
dgain, maximum force) to see whether it keeps its balance. passo does the same in MuJoCo:

- :func:`build_sim_model` — the URDF (``package://`` resolved, meshes, inertias) on a free
  base, one PD servo per actuated joint, a ground plane with friction and the world's obstacles
  (merged octree boxes or convex pieces of the mesh); :func:`build_spec` stops before compiling.
- :func:`build_reference` — servo set-points from a :class:`~passo.trajectory.JointTrajectory`,
  with velocity and inverse-dynamics torque feed-forward.
- :func:`simulate` — play it, with an optional ankle ZMP/DCM stabilizer; a :class:`SimResult`.
- :func:`simulate_walk_dir` — all of it on a walk directory: writes ``sim.json``, plots,
  keyframes and ``summary.json["simulation"]``.

Keyframes render offscreen on the CPU: ``MUJOCO_GL`` defaults to ``osmesa`` here, set before
MuJoCo is first imported.
"""

import os

os.environ.setdefault("MUJOCO_GL", "osmesa")
if os.environ["MUJOCO_GL"] == "osmesa":
    os.environ.setdefault("PYOPENGL_PLATFORM", "osmesa")

from passo.simulation.model import SimModel, build_sim_model, build_spec
from passo.simulation.params import JointGains, SimulationParams
from passo.simulation.reference import Reference, build_reference
from passo.simulation.run import SimResult, simulate
from passo.simulation.walk_dir import simulate_trajectory, simulate_walk_dir

__all__ = [
    "JointGains",
    "Reference",
    "SimModel",
    "SimResult",
    "SimulationParams",
    "build_reference",
    "build_sim_model",
    "build_spec",
    "simulate",
    "simulate_trajectory",
    "simulate_walk_dir",
]
