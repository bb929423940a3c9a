"""Fixtures of the collision tests: a small biped URDF and a stand-in world of boxes.

The robot is loaded with pinocchio directly (the fields the collision package reads from a
``passo.robot.Robot``); the world is an object with ``occupied_boxes()`` and ``resolution``,
the two things the collision package reads from a ``passo.world.World``.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pinocchio as pin
import pytest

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


@pytest.fixture(scope="session")
def toy_robot() -> SimpleNamespace:
    return load_toy_robot()


@pytest.fixture(scope="session")
def box_world() -> BoxWorld:
    """A floor (top at z = 0), a wall at x ∈ [0.30, 0.40], a table-like block near the robot."""
    return BoxWorld(np.array([
        box([-1.0, -1.0, -0.04], [1.0, 1.0, 0.0]),
        box([0.30, -0.60, 0.0], [0.40, 0.60, 0.80]),
        box([-0.10, 0.20, 0.30], [0.10, 0.40, 0.40]),
    ]))
