"""Multibody ZMP over a 1,000-tick trajectory: target ≤ 10 ms.

A smooth whole-body motion of the built-in ``passo-mini`` (every joint and the floating base
moving sinusoidally; ``v`` and ``a`` exact derivatives) sampled at 1,000 ticks;
:func:`passo.balance.zmp_multibody_trajectory` (pinocchio's centroidal momentum rate per tick,
the ZMP formula vectorized). Anchor: the single-tick :func:`passo.balance.zmp_multibody` called
in a Python loop, measured in the same run. Cross-check: the same ZMP from pinocchio's RNEA
base wrench (Newton–Euler), reported as the largest difference.

Run: ``.venv/bin/python benchmarks/bench_balance_zmp.py``
"""

from __future__ import annotations

import time

import numpy as np
import pinocchio as pin

from passo.balance import zmp_multibody, zmp_multibody_trajectory
from passo.robot import load_robot

TICKS = 1000
TARGET_MS = 10.0


def trajectory(robot, n: int):
    model = robot.model
    t = np.linspace(0.0, 5.0, n)
    w = 2.0 * np.pi * 0.5
    nj = model.nv - 6
    amp = 0.2 * np.ones(nj)
    Q = np.repeat(robot.q_standing[None], n, axis=0)
    Q[:, 7:] += amp * np.sin(w * t)[:, None]
    Q[:, 0] = 0.1 * t
    Q[:, 1] = 0.02 * np.sin(w * t)
    V, A = np.zeros((n, model.nv)), np.zeros((n, model.nv))
    V[:, 6:] = amp * w * np.cos(w * t)[:, None]
    A[:, 6:] = -amp * w * w * np.sin(w * t)[:, None]
    V[:, 0] = 0.1  # base orientation stays identity: local = world axes
    V[:, 1] = 0.02 * w * np.cos(w * t)
    A[:, 1] = -0.02 * w * w * np.sin(w * t)
    return Q, V, A


def zmp_rnea(model, data, Q, V, A) -> np.ndarray:
    out = np.empty((len(Q), 2))
    for i in range(len(Q)):
        tau = pin.rnea(model, data, Q[i], V[i], A[i])
        R = pin.Quaternion(Q[i, 3:7]).toRotationMatrix()
        f, n = R @ tau[:3], R @ tau[3:6] + np.cross(Q[i, :3], R @ tau[:3])
        out[i] = (-n[1] / f[2], n[0] / f[2])
    return out


def main() -> None:
    robot = load_robot("passo-mini")
    Q, V, A = trajectory(robot, TICKS)
    zmp_multibody_trajectory(robot, Q[:10], V[:10], A[:10])  # warm up
    best = np.inf
    for _ in range(5):
        t0 = time.perf_counter()
        Z = zmp_multibody_trajectory(robot, Q, V, A)
        best = min(best, time.perf_counter() - t0)
    anchor = np.inf
    for _ in range(5):
        t0 = time.perf_counter()
        for i in range(TICKS):
            zmp_multibody(robot, Q[i], V[i], A[i])
        anchor = min(anchor, time.perf_counter() - t0)
    Z_ref = zmp_rnea(robot.model, robot.model.createData(), Q, V, A)
    ms = best * 1e3
    print(
        f"multibody ZMP, {TICKS} ticks, passo-mini (nv = {robot.model.nv}): {ms:.2f} ms (best of 5)"
    )
    print(f"figure: {ms:.2f} ms, target ≤ {TARGET_MS} ms → {TARGET_MS / ms:.2f}x margin")
    print(f"anchor zmp_multibody per tick in a Python loop: {anchor * 1e3:.2f} ms")
    print(f"ratio passo batched / anchor time: {best / anchor:.2f}x")
    print(f"cross-check vs RNEA base wrench: max difference {np.abs(Z - Z_ref).max():.2e} m")


if __name__ == "__main__":
    main()
