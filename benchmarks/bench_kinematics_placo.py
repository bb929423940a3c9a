"""Leg IK against placo's kinematics solver on the same targets, measured in the same run.

Figures: per-target time of passo's analytic leg IK (batched), of passo's numerical IK
(Kajita's Newton–Raphson, to err < 1e-6) and of placo's ``KinematicsSolver`` (a QP per step,
iterated to the same error), on one leg of the built-in 6-DoF humanoid ``passo-mini``.

placo (PyPI ``placo``, the ``bench`` extra) pins its own pinocchio build. When it is not
importable here it runs in a separate interpreter: ``$PASSO_PLACO_PYTHON`` or
``../placo-venv/bin/python`` next to the repository; this script starts itself there as a
worker (``--placo-worker``) that imports only numpy and placo.

Run: ``.venv/bin/python benchmarks/bench_kinematics_placo.py``
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
TOL = 1e-6
MAX_ITERATIONS = 50


def _pose_error(T: np.ndarray, T_ref: np.ndarray) -> float:
    """Kajita's error measure ‖[Δp; Δθ]‖ (rotation vector from the skew part, small angles)."""
    dp = T_ref[:3, 3] - T[:3, 3]
    dR = T[:3, :3].T @ T_ref[:3, :3]
    w = 0.5 * np.array([dR[2, 1] - dR[1, 2], dR[0, 2] - dR[2, 0], dR[1, 0] - dR[0, 1]])
    return float(np.sqrt(dp @ dp + w @ w))


def placo_worker(job_path: str) -> None:
    """Solve every target with placo; print JSON with per-target times and successes."""
    import placo

    job = np.load(job_path, allow_pickle=False)
    urdf, foot = str(job["urdf"]), str(job["foot"])
    names = [str(n) for n in job["joints"]]
    start, targets = job["start"], job["targets"]
    robot = placo.RobotWrapper(urdf, placo.Flags.ignore_collisions)
    solver = placo.KinematicsSolver(robot)
    solver.mask_fbase(True)
    solver.enable_joint_limits(True)
    task = solver.add_frame_task(foot, np.eye(4))
    task.configure(foot, "soft", 1.0, 1.0)
    times, ok, iters = [], [], []
    for T in targets:
        for n, v in zip(names, start):
            robot.set_joint(n, float(v))
        robot.update_kinematics()
        task.T_world_frame = T
        t0 = time.perf_counter()
        k, err = 0, np.inf
        while k < MAX_ITERATIONS:
            solver.solve(True)
            robot.update_kinematics()
            k += 1
            err = _pose_error(robot.get_T_world_frame(foot), T)
            if err < TOL:
                break
        times.append(time.perf_counter() - t0)
        ok.append(bool(err < TOL))
        iters.append(k)
    from importlib.metadata import version

    print(json.dumps({"times": times, "ok": ok, "iterations": iters, "version": version("placo")}))


def placo_python() -> list[str] | None:
    """The interpreter command that can import placo, or None."""
    try:
        import placo  # noqa: F401

        return [sys.executable]
    except ImportError:
        pass
    candidates = [
        os.environ.get("PASSO_PLACO_PYTHON", ""),
        str(ROOT / ".venv-placo" / "bin" / "python"),  # made by `make bench`
        str(ROOT.parent / "placo-venv" / "bin" / "python"),
    ]
    for c in candidates:
        if c and Path(c).exists():
            probe = subprocess.run([c, "-c", "import placo"], capture_output=True)
            if probe.returncode == 0:
                return [c]
    return None


def run_placo(
    urdf: Path, foot: str, joints: list[str], start: np.ndarray, targets: np.ndarray
) -> dict | None:
    """Time placo on world targets ``(N, 4, 4)`` from the leg posture ``start``; None if absent."""
    cmd = placo_python()
    if cmd is None:
        return None
    with tempfile.TemporaryDirectory() as tmp:
        job = Path(tmp) / "job.npz"
        np.savez(
            job, urdf=str(urdf), foot=foot, joints=np.array(joints), start=start, targets=targets
        )
        out = subprocess.run(
            [*cmd, __file__, "--placo-worker", str(job)], capture_output=True, text=True
        )
    if out.returncode != 0:
        print("placo worker failed:", out.stderr.strip().splitlines()[-1:] or out.returncode)
        return None
    return json.loads(out.stdout.strip().splitlines()[-1])


def leg_targets(n: int, seed: int = 0):
    """The built-in 6-DoF humanoid, its left leg, and ``n`` reachable foot targets near standing."""
    import pinocchio as pin

    from passo.kinematics import LegIK
    from passo.robot import load_robot

    robot = load_robot("passo-mini")
    ik = LegIK.for_leg(robot, "left")
    g = ik.geometry
    rng = np.random.default_rng(seed)
    stand = robot.q_standing[g.q_index]
    q_true = np.clip(stand + rng.uniform(-0.3, 0.3, size=(n, len(g.joints))), g.lower, g.upper)
    T_pelvis_foot = ik.fk(q_true)
    q0 = pin.neutral(robot.model)  # base at the origin: world = pelvis (the root link)
    q0[g.q_index] = stand
    return robot, ik, q0, T_pelvis_foot


def time_numerical(
    robot, ik, q0: np.ndarray, T: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """passo's numerical IK per target (Kajita's Newton–Raphson, λ = 1, err < 1e-6)."""
    import pinocchio as pin

    from passo.kinematics import FrameTarget, frame_pose, solve_ik

    T_w_pelvis = frame_pose(robot, q0, robot.humanoid.pelvis)
    times, ok, its = [], [], []
    for Ti in T:
        target = FrameTarget(ik.foot_frame, T_w_pelvis * pin.SE3(Ti))
        t0 = time.perf_counter()
        res = solve_ik(robot, q0, target, joints=ik.joints)
        times.append(time.perf_counter() - t0)
        ok.append(res.success)
        its.append(res.iterations)
    return np.array(times), np.array(ok), np.array(its)


def main() -> None:
    n = 300
    robot, ik, q0, T = leg_targets(n)
    t0 = time.perf_counter()
    _, ok_an = ik.solve(T)
    t_an = (time.perf_counter() - t0) / n
    t_num, ok_num, it_num = time_numerical(robot, ik, q0, T)
    print(f"targets: {n} left-foot poses of passo-mini near standing (±0.3 rad per joint)")
    print(f"passo analytic (batched): {t_an * 1e6:9.2f} µs/target  ok {ok_an.mean():.3f}")
    print(
        f"passo numerical (Kajita): {np.median(t_num) * 1e6:9.2f} µs/target (median)  ok {ok_num.mean():.3f}  "
        f"iterations {it_num.mean():.1f}"
    )
    res = run_placo(robot.urdf_path, ik.foot_frame, list(ik.joints), q0[ik.geometry.q_index], T)
    if res is None:
        print(
            "placo: not available (install with `pip install placo`, or set PASSO_PLACO_PYTHON) — no ratio"
        )
        return
    t_pl = np.array(res["times"])
    print(
        f"placo {res['version']} KinematicsSolver: {np.median(t_pl) * 1e6:9.2f} µs/target (median)  "
        f"ok {np.mean(res['ok']):.3f}  iterations {np.mean(res['iterations']):.1f}"
    )
    print(f"ratio placo / passo numerical: {np.median(t_pl) / np.median(t_num):.2f}x")
    print(f"ratio placo / passo analytic:  {np.median(t_pl) / t_an:.0f}x")


if __name__ == "__main__":
    if len(sys.argv) == 3 and sys.argv[1] == "--placo-worker":
        placo_worker(sys.argv[2])
    else:
        main()
