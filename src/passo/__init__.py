"""passo: humanoid robot motion planning.

From a mesh of the world and a URDF of the robot to a collision-free footstep plan, a
dynamically balanced whole-body walk, limb motions planned around obstacles and a physics
simulation that shows the robot stays on its feet.

Conventions (see ``docs/conventions.md``): SI units; world frame z up; yaw counter-clockwise
from +x; pinocchio's floating base layout ``q = [x, y, z, qx, qy, qz, qw, joints…]``.
"""

from passo.errors import PassoError

__version__ = "0.1.0"

__all__ = ["PassoError", "__version__"]
