"""Stand-ins the collision tests share: a small biped loaded with pinocchio, worlds of boxes.

The robot carries the fields the collision package reads from a ``passo.robot.Robot``; a
:class:`BoxWorld` has ``occupied_boxes()`` and ``resolution``, the two things it reads from a
``passo.world.World``.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pinocchio as pin

DATA = Path(__file__).parent / "data"
TOY_URDF = DATA / "toy_biped.urdf"

def load_toy_robot() -> SimpleNamespace:
    model = pin.buildModelFromUrdf(str(TOY_URDF), pin.JointModelFreeFlyer())
    geom = pin.buildGeomFromUrdf(model, str(TOY_URDF), pin.COLLISION, package_dirs=[str(DATA)])
    q = pin.neutral(model)
    q[2] = 0.43  # soles at z = 0 with straight legs
    names = [model.names[i] for i in range(2, model.njoints)]
    lower = model.lowerPositionLimit[7:].copy()
    upper = model.upperPositionLimit[7:].copy()
    return SimpleNamespace(
        name="toy_biped", urdf_path=TOY_URDF, model=model, collision_model=geom,
        q_standing=q, joint_names=names, lower=lower, upper=upper,
        new_data=model.createData,
    )


@dataclass
class BoxWorld:
    """Stand-in for passo.world.World: merged occupied boxes on a voxel grid."""

    boxes: np.ndarray
    resolution: float = 0.02
    name: str = "boxes"

    def occupied_boxes(self) -> np.ndarray:
        return np.asarray(self.boxes, dtype=float)

    @property
    def bounds(self) -> np.ndarray:
        b = self.occupied_boxes()
        return np.stack([(b[:, :3] - b[:, 3:] / 2).min(0), (b[:, :3] + b[:, 3:] / 2).max(0)])


def box(lo, hi) -> list[float]:
    lo, hi = np.asarray(lo, float), np.asarray(hi, float)
    return [*((lo + hi) / 2), *(hi - lo)]


def builtin_box_world(name: str, resolution: float = 0.02) -> BoxWorld:
    """A built-in world's boxes (``passo.world.builtin``) as a stand-in World."""
    from passo.world.builtin import builtin_world

    b = np.array(builtin_world(name).boxes, dtype=float)
    boxes = np.column_stack([(b[:, :3] + b[:, 3:]) / 2, b[:, 3:] - b[:, :3]])
    return BoxWorld(boxes, resolution, name)



def random_joint_configs(robot, n: int, rng: np.random.Generator, joints=None,
                         spread: float | None = None) -> np.ndarray:
    """``n`` standing configurations with the given (default: all) joints random.

    Uniform in the joint limits, or, with ``spread`` [rad], uniform within ±spread of the
    standing value (clipped to the limits).
    """
    Q = np.tile(robot.q_standing, (n, 1))
    idx = np.array([robot.joint_q_index(j) for j in (joints or robot.joint_names)])
    lo, hi = robot.model.lowerPositionLimit[idx], robot.model.upperPositionLimit[idx]
    if spread is None:
        Q[:, idx] = rng.uniform(lo, hi, (n, len(idx)))
    else:
        Q[:, idx] = np.clip(Q[:, idx] + rng.uniform(-spread, spread, (n, len(idx))), lo, hi)
    return Q
