"""Analytic leg IK throughput, batched (target ≥ 1,000,000 solves/s), against placo.

Random reachable foot poses (FK of random joint angles inside the limits) for one leg of each
built-in robot — ``passo-mini`` (6-DoF, ``analytic6``) and ``robovie-x`` (5-DoF,
``analytic5``) — solved in one batched call; every answer is checked by forward kinematics
inside the solver. Wall-clock throughput is the figure; the CPU-time rate is printed too,
because the machine may be shared (other processes stretch wall time). Anchor: placo's ``KinematicsSolver`` on the first targets of passo-mini,
iterated to err < 1e-6, measured in the same run (see ``bench_kinematics_placo.py``).

Run: ``.venv/bin/python benchmarks/bench_kinematics_leg_ik.py``
"""

from __future__ import annotations

import time

import numpy as np
import pinocchio as pin
from bench_kinematics_placo import run_placo

from passo.kinematics import LegIK
from passo.robot import load_robot

N = 200_000
TARGET = 1_000_000.0


def main() -> None:
    rng = np.random.default_rng(0)
    rates = {}
    for name in ("passo-mini", "robovie-x"):
        robot = load_robot(name)
        ik = LegIK.for_leg(robot, "left")
        g = ik.geometry
        T = ik.fk(rng.uniform(g.lower, g.upper, size=(N, len(g.joints))))
        ik.solve(T[:1000])  # warm up
        best, best_cpu = np.inf, np.inf
        for _ in range(5):
            t0, c0 = time.perf_counter(), time.process_time()
            q, ok = ik.solve(T)
            best = min(best, time.perf_counter() - t0)
            best_cpu = min(best_cpu, time.process_time() - c0)
        T2 = ik.fk(q)
        err = np.linalg.norm(T2[:, :3, 3] - T[:, :3, 3], axis=1)
        rates[name] = N / best
        print(
            f"{name:11s} {ik.kind}: {N / best:12,.0f} solves/s wall, {N / best_cpu:12,.0f} per "
            f"CPU-second (best of 5, N = {N:,})  ok {ok.mean():.4f}  "
            f"position error < 1e-9 m: {(err < 1e-9).mean():.4f}"
        )
        if name == "passo-mini":
            placo_targets, placo_robot, placo_ik = T[:200], robot, ik
    rate = rates["passo-mini"]
    print(
        f"figure: {rate:,.0f} solves/s (6-DoF), target ≥ {TARGET:,.0f} → {rate / TARGET:.2f}x of target"
    )
    q0 = pin.neutral(placo_robot.model)
    q0[placo_ik.geometry.q_index] = placo_robot.q_standing[placo_ik.geometry.q_index]
    res = run_placo(
        placo_robot.urdf_path,
        placo_ik.foot_frame,
        list(placo_ik.joints),
        q0[placo_ik.geometry.q_index],
        placo_targets,
    )
    if res is None:
        print(
            "anchor placo: not available (pip install placo, or set PASSO_PLACO_PYTHON) — no ratio"
        )
        return
    placo_rate = 1.0 / np.median(res["times"])
    print(
        f"anchor placo {res['version']} KinematicsSolver: {placo_rate:,.0f} solves/s "
        f"(ok {np.mean(res['ok']):.3f}, from standing, random targets over the whole workspace)"
    )
    print(f"ratio passo analytic / placo: {rate / placo_rate:,.0f}x")


if __name__ == "__main__":
    main()
