"""Generated bipeds with random geometry, and random configurations, for the kinematics tests.

The generated biped has arbitrary joint names, random link offsets and random small frame
rotations (so no joint axis is aligned with the pelvis axes), with intersecting hip axes and
intersecting ankle axes — the structure Kajita's analytic IK needs. Variants drop the hip yaw
(5-DoF legs) or offset the hip yaw axis (no closed form: numerical fallback).
"""

from __future__ import annotations

from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pinocchio as pin

SIDES = {"left": 1.0, "right": -1.0}


def _inertial(rng: np.random.Generator) -> str:
    m = rng.uniform(0.2, 2.0)
    c = rng.uniform(-0.03, 0.03, 3)
    i = rng.uniform(1e-3, 5e-3, 3)
    return (
        f'<inertial><origin xyz="{c[0]} {c[1]} {c[2]}"/><mass value="{m}"/>'
        f'<inertia ixx="{i[0]}" iyy="{i[1]}" izz="{i[2]}" ixy="0" ixz="0" iyz="0"/></inertial>'
    )


def _rpy(rng: np.random.Generator, tilt: float) -> str:
    r = rng.uniform(-tilt, tilt, 3)
    return f"{r[0]} {r[1]} {r[2]}"


def biped_urdf(
    seed: int,
    *,
    dof: int = 6,
    hip_offset: float = 0.0,
    tilt: float = 0.3,
    hip_order: tuple[int, ...] = (0, 1, 2),
    ankle_order: tuple[int, int] = (0, 1),
) -> str:
    """URDF text of a biped with random geometry (see module docstring).

    ``hip_order`` permutes the hip's yaw/roll/pitch axes (6-DoF), ``ankle_order`` the ankle's
    pitch/roll axes: any order still has intersecting hip and ankle axes.
    """
    rng = np.random.default_rng(seed)
    links = [
        f'<link name="basin">{_inertial(rng)}</link>',
        f'<link name="chest">{_inertial(rng)}</link>',
    ]
    joints = [
        '<joint name="twist" type="revolute"><parent link="basin"/><child link="chest"/>'
        '<origin xyz="0 0 0.1"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="10" velocity="5"/></joint>'
    ]
    A, B = rng.uniform(0.18, 0.3), rng.uniform(0.18, 0.3)
    for side, sy in SIDES.items():
        knee_sign = rng.choice([-1.0, 1.0])
        spec = [  # name, xyz, axis, lower, upper
            (
                "yaw",
                (rng.uniform(-0.03, 0.03), sy * rng.uniform(0.05, 0.1), -rng.uniform(0.02, 0.08)),
                (0, 0, 1),
                -0.8,
                0.8,
            ),
            ("roll", (hip_offset, 0, 0), (1, 0, 0), -0.5, 0.5),
            ("pitch", (0, 0, 0), (0, 1, 0), -1.8, 0.6),
            (
                "kn",
                (rng.uniform(-0.03, 0.03), sy * rng.uniform(0, 0.02), -A),
                (0, knee_sign, 0),
                0.0,
                2.3,
            ),
            ("ap", (rng.uniform(-0.03, 0.03), sy * rng.uniform(0, 0.02), -B), (0, 1, 0), -1.2, 1.2),
            ("ar", (0, 0, 0), (1, 0, 0), -0.6, 0.6),
        ]
        hip = [(spec[k][0], *spec[k][2:]) for k in hip_order]  # (name, axis, lower, upper)
        spec[0:3] = [(h[0], spec[i][1], h[1], h[2], h[3]) for i, h in enumerate(hip)]
        ank = [spec[4 + k] for k in ankle_order]
        spec[4:6] = [
            (ank[0][0], spec[4][1], ank[0][2], ank[0][3], ank[0][4]),
            (ank[1][0], spec[5][1], ank[1][2], ank[1][3], ank[1][4]),
        ]
        if dof == 5:
            spec = spec[1:]
            spec[0] = (
                "roll",
                (rng.uniform(-0.03, 0.03), sy * rng.uniform(0.05, 0.1), -0.05),
                (1, 0, 0),
                -0.5,
                0.5,
            )
        parent = "basin"
        for k, (name, xyz, axis, lo, hi) in enumerate(spec):
            child = f"{side}_seg{k}"
            links.append(f'<link name="{child}">{_inertial(rng)}</link>')
            tilt_k = 0.0 if name == "yaw" else tilt
            joints.append(
                f'<joint name="{side[0]}{name}_{k}" type="revolute"><parent link="{parent}"/>'
                f'<child link="{child}"/><origin xyz="{xyz[0]} {xyz[1]} {xyz[2]}" rpy="{_rpy(rng, tilt_k)}"/>'
                f'<axis xyz="{axis[0]} {axis[1]} {axis[2]}"/>'
                f'<limit lower="{lo}" upper="{hi}" effort="20" velocity="6"/></joint>'
            )
            parent = child
        links.append(f'<link name="{side}_sole_link"/>')
        joints.append(
            f'<joint name="{side}_sole_fix" type="fixed"><parent link="{parent}"/><child link="{side}_sole_link"/>'
            f'<origin xyz="{rng.uniform(-0.02, 0.02)} 0 -0.03"/></joint>'
        )
    return f'<robot name="biped{seed}">' + "".join(links) + "".join(joints) + "</robot>"


def biped(tmp_dir: Path, seed: int, **kw: object) -> SimpleNamespace:
    """A stand-in for ``passo.robot.Robot`` built from :func:`biped_urdf`."""
    tag = "_".join(f"{k}{v}" for k, v in sorted(kw.items())).replace(" ", "")
    path = tmp_dir / f"biped_{seed}_{tag}.urdf"
    path.write_text(biped_urdf(seed, **kw))  # type: ignore[arg-type]
    model = pin.buildModelFromUrdf(str(path), pin.JointModelFreeFlyer())
    legs = {}
    for side in SIDES:
        names = [
            n
            for n in model.names[1:]
            if n.startswith(side[0])
            and n[1:].split("_")[0] in ("yaw", "roll", "pitch", "kn", "ap", "ar")
        ]
        last = f"{side}_seg{len(names) - 1}"
        legs[side] = SimpleNamespace(
            side=side,
            joints=tuple(names),
            foot_frame=last,
            hip_frame=names[0],
            T_foot_sole=pin.SE3(np.eye(3), np.array([0.0, 0.0, -0.03])),
        )
    humanoid = SimpleNamespace(pelvis="basin", legs=legs, standing={})
    return SimpleNamespace(name=f"biped{seed}", model=model, humanoid=humanoid, urdf_path=path)


def random_q(model: pin.Model, rng: np.random.Generator) -> np.ndarray:
    """A random configuration inside the joint limits, with a random base pose."""
    q = pin.neutral(model)
    lo, hi = model.lowerPositionLimit[7:], model.upperPositionLimit[7:]
    q[7:] = rng.uniform(np.maximum(lo, -3.0), np.minimum(hi, 3.0))
    q[:3] = rng.uniform(-1, 1, 3)
    quat = rng.normal(size=4)
    q[3:7] = quat / np.linalg.norm(quat)
    return q
