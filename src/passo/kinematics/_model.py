"""Resolve what the kinematics functions are given: a :class:`passo.robot.Robot` or a ``pin.Model``.

Every public function of :mod:`passo.kinematics` and :mod:`passo.balance` takes ``robot``
as either a passo ``Robot`` (anything with a ``.model`` attribute holding a ``pin.Model``)
or a bare ``pin.Model``. Pinocchio needs a ``pin.Data`` work buffer per model; one is kept per
model here so that callers need not carry it around (pass ``data=`` to use your own, e.g. one
per thread).
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pinocchio as pin

from passo.errors import FrameNotFound, InvalidArgument

_DATA: dict[int, tuple[pin.Model, pin.Data]] = {}


def model_of(robot: Any) -> pin.Model:
    """The ``pin.Model`` of a passo ``Robot`` or the model itself."""
    if isinstance(robot, pin.Model):
        return robot
    model = getattr(robot, "model", None)
    if isinstance(model, pin.Model):
        return model
    raise InvalidArgument(
        f"expected a passo Robot or a pinocchio Model, got {type(robot).__name__}; "
        "load one with passo.robot.load_robot(...)"
    )


def data_of(model: pin.Model, data: pin.Data | None = None) -> pin.Data:
    """A cached ``pin.Data`` for ``model`` (or ``data`` when given)."""
    if data is not None:
        return data
    entry = _DATA.get(id(model))
    if entry is None or entry[0] is not model:
        if len(_DATA) > 64:
            _DATA.clear()
        entry = (model, model.createData())
        _DATA[id(model)] = entry
    return entry[1]


def frame_id(model: pin.Model, frame: str | int) -> int:
    """The index of a frame given by name or index; :class:`FrameNotFound` otherwise."""
    if isinstance(frame, (int, np.integer)):
        if 0 <= int(frame) < model.nframes:
            return int(frame)
        raise FrameNotFound(str(frame), [f.name for f in model.frames])
    if not model.existFrame(frame):
        raise FrameNotFound(frame, [f.name for f in model.frames])
    return int(model.getFrameId(frame))


def joint_id(model: pin.Model, name: str) -> int:
    """The index of a joint by name; :class:`FrameNotFound` (kind ``joint``) otherwise."""
    if not model.existJointName(name):
        raise FrameNotFound(name, list(model.names)[1:], kind="joint")
    return int(model.getJointId(name))


def check_q(model: pin.Model, q: Any) -> np.ndarray:
    """``q`` as a float array of length ``model.nq``; :class:`InvalidArgument` otherwise."""
    arr = np.asarray(q, dtype=float).reshape(-1)
    if arr.shape[0] != model.nq:
        raise InvalidArgument(f"q has {arr.shape[0]} entries, the model needs nq = {model.nq}")
    if not np.all(np.isfinite(arr)):
        raise InvalidArgument("q contains NaN or infinite values")
    return arr


def check_v(model: pin.Model, v: Any, what: str = "v") -> np.ndarray:
    """``v`` (or an acceleration) as a float array of length ``model.nv``."""
    arr = np.asarray(v, dtype=float).reshape(-1)
    if arr.shape[0] != model.nv:
        raise InvalidArgument(f"{what} has {arr.shape[0]} entries, the model needs nv = {model.nv}")
    if not np.all(np.isfinite(arr)):
        raise InvalidArgument(f"{what} contains NaN or infinite values")
    return arr


def has_free_flyer(model: pin.Model) -> bool:
    """Whether joint 1 is a free flyer (``nq`` 7, ``nv`` 6)."""
    return model.njoints > 1 and model.joints[1].nq == 7 and model.joints[1].nv == 6


class JointTable:
    """Per-joint index arrays of a model (pinocchio's ``model.joints`` is slow to walk)."""

    def __init__(self, model: pin.Model) -> None:
        joints = list(model.joints)
        self.names = list(model.names)
        self.by_name = {n: i for i, n in enumerate(self.names)}
        self.idx_q = np.array([j.idx_q for j in joints], dtype=int)
        self.idx_v = np.array([j.idx_v for j in joints], dtype=int)
        self.nq = np.array([j.nq for j in joints], dtype=int)
        self.nv = np.array([j.nv for j in joints], dtype=int)


_TABLES: dict[int, tuple[pin.Model, JointTable]] = {}


def joint_table(model: pin.Model) -> JointTable:
    """The cached :class:`JointTable` of ``model``."""
    entry = _TABLES.get(id(model))
    if entry is None or entry[0] is not model:
        if len(_TABLES) > 64:
            _TABLES.clear()
        entry = (model, JointTable(model))
        _TABLES[id(model)] = entry
    return entry[1]
