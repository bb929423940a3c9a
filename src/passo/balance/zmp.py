"""Zero-moment point: multibody (from the centroidal momentum rate) and point-mass (Kajita ch. 3).

Multibody ZMP (thesis eq. 8.22–8.23; Kajita et al. 2014, §3.3). With ``P`` the linear and
``L`` the angular momentum about the CoM ``c`` (pinocchio's centroidal momentum ``h_G`` and its
rate ``ḣ_G``, from ``computeCentroidalMomentumTimeVariation``), the contact wrench is

    f = Ṗ − M g⃗,     n_G = L̇,        g⃗ = (0, 0, −g),

and the ZMP is the point ``p`` on the floor ``z = z_f`` about which its horizontal moment
``n_G + (c − p) × f`` vanishes:

    p_x = c_x − (L̇_y + (c_z − z_f) f_x) / f_z,
    p_y = c_y + (L̇_x − (c_z − z_f) f_y) / f_z.

(Kajita writes the same with ``P`` and ``L`` about the world origin:
``p_x = (M g x + p_z Ṗ_x − L̇_y)/(M g + Ṗ_z)``.) When ``f_z ≤ 0`` the robot is not pressing on
the floor and the ZMP is undefined: NaN.

Point-mass ZMP (thesis eq. 8.28–8.31): all mass at the CoM, ``L̇ = 0``:

    p = c_xy − (c_z − z_f) c̈_xy / (c̈_z + g).
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pinocchio as pin

from passo.errors import InvalidArgument
from passo.kinematics._model import check_q, check_v, data_of, model_of

GRAVITY = 9.81


def _zmp_from_rates(
    c: np.ndarray, dhg: np.ndarray, mass: float, g: float, z_floor: float
) -> np.ndarray:
    """ZMP ``(…, 2)`` from CoM ``(…, 3)`` and centroidal momentum rate ``(…, 6)`` [Ṗ; L̇]."""
    fx, fy = dhg[..., 0], dhg[..., 1]
    fz = dhg[..., 2] + mass * g
    h = c[..., 2] - z_floor
    with np.errstate(divide="ignore", invalid="ignore"):
        px = c[..., 0] - (dhg[..., 4] + h * fx) / fz
        py = c[..., 1] + (dhg[..., 3] - h * fy) / fz
    out = np.stack([px, py], axis=-1)
    out[fz <= 0.0] = np.nan
    return out


def zmp_multibody(
    robot: Any,
    q: Any,
    v: Any,
    a: Any,
    *,
    g: float = GRAVITY,
    z_floor: float = 0.0,
    data: pin.Data | None = None,
) -> np.ndarray:
    """Multibody ZMP ``(2,)`` [m] of the motion ``(q, v, a)`` (eq. 8.22–8.23).

    Args:
        robot: a passo ``Robot`` or ``pin.Model`` (free-flyer root).
        q, v, a: configuration, velocity and acceleration (pinocchio's conventions).
        g: gravity [m/s²].
        z_floor: height of the floor the ZMP lies on [m].

    Returns:
        ``(x, y)`` of the ZMP; NaN when the vertical contact force would be ≤ 0.
    """
    model = model_of(robot)
    d = data_of(model, data)
    dhg = pin.computeCentroidalMomentumTimeVariation(
        model, d, check_q(model, q), check_v(model, v), check_v(model, a, "a")
    ).vector
    return _zmp_from_rates(np.array(d.com[0]), np.array(dhg), float(d.mass[0]), g, z_floor)


def zmp_multibody_trajectory(
    robot: Any,
    Q: Any,
    V: Any,
    A: Any,
    *,
    g: float = GRAVITY,
    z_floor: float = 0.0,
    data: pin.Data | None = None,
) -> np.ndarray:
    """Multibody ZMP ``(N, 2)`` over a trajectory of ``N`` ticks ``Q (N, nq)``, ``V``, ``A (N, nv)``.

    One ``computeCentroidalMomentumTimeVariation`` per tick (pinocchio's C++), the ZMP formula
    vectorized over all ticks.
    """
    model = model_of(robot)
    d = data_of(model, data)
    Qa = np.asarray(Q, dtype=float)
    Va, Aa = np.asarray(V, dtype=float), np.asarray(A, dtype=float)
    if Qa.ndim != 2 or Qa.shape[1] != model.nq:
        raise InvalidArgument(f"Q must be (N, nq = {model.nq}), got {Qa.shape}")
    for name, arr in (("V", Va), ("A", Aa)):
        if arr.shape != (Qa.shape[0], model.nv):
            raise InvalidArgument(
                f"{name} must be (N = {Qa.shape[0]}, nv = {model.nv}), got {arr.shape}"
            )
    if not (np.all(np.isfinite(Qa)) and np.all(np.isfinite(Va)) and np.all(np.isfinite(Aa))):
        raise InvalidArgument("the trajectory contains NaN or infinite values")
    N = Qa.shape[0]
    rates, coms = np.empty((N, 6)), np.empty((N, 3))
    step = pin.computeCentroidalMomentumTimeVariation
    for i in range(N):
        rates[i] = step(model, d, Qa[i], Va[i], Aa[i]).vector
        coms[i] = d.com[0]
    return _zmp_from_rates(coms, rates, float(pin.computeTotalMass(model)), g, z_floor)


def zmp_point_mass(com: Any, com_acc: Any, g: float = GRAVITY, z_floor: float = 0.0) -> np.ndarray:
    """Point-mass ZMP (eq. 8.28–8.31) for CoM positions and accelerations ``(…, 3)``.

    Returns:
        ``(…, 2)`` [m]; NaN where ``c̈_z + g ≤ 0`` (free fall).
    """
    c = np.asarray(com, dtype=float)
    ddc = np.asarray(com_acc, dtype=float)
    if c.shape[-1:] != (3,) or ddc.shape != c.shape:
        raise InvalidArgument(f"com and com_acc must both be (…, 3), got {c.shape} and {ddc.shape}")
    if not g > 0:
        raise InvalidArgument(f"gravity g must be > 0, got {g}")
    rates = np.concatenate([ddc, np.zeros_like(ddc)], axis=-1)
    return _zmp_from_rates(c, rates, 1.0, g, z_floor)
