"""Numerical leg IK (Kajita's Newton–Raphson) to err < 1e-6: target ≤ 0.3 ms per 6-DoF leg.

Kajita's C/C++ figure quoted in the thesis. 300 foot poses of passo-mini's left leg near the
standing posture (±0.3 rad per joint), each solved from the standing posture with
:func:`passo.kinematics.solve_ik` (λ = 1, stop at ‖e‖ < 1e-6). Anchor: placo's
``KinematicsSolver`` on the same targets from the same start, measured in the same run.

Run: ``.venv/bin/python benchmarks/bench_kinematics_ik_numerical.py``
"""

from __future__ import annotations

import numpy as np
from bench_kinematics_placo import leg_targets, run_placo, time_numerical

TARGET_MS = 0.3


def main() -> None:
    robot, ik, q0, T = leg_targets(300, seed=1)
    time_numerical(robot, ik, q0, T[:20])  # warm up
    t, ok, its = time_numerical(robot, ik, q0, T)
    ms = float(np.median(t)) * 1e3
    print(
        f"passo numerical IK: {ms:.3f} ms per solve (median; mean {t.mean() * 1e3:.3f}, "
        f"p95 {np.percentile(t, 95) * 1e3:.3f}), {its.mean():.1f} iterations, success {ok.mean():.3f}"
    )
    print(f"figure: {ms:.3f} ms, target ≤ {TARGET_MS} ms → {TARGET_MS / ms:.2f}x margin")
    res = run_placo(robot.urdf_path, ik.foot_frame, list(ik.joints), q0[ik.geometry.q_index], T)
    if res is None:
        print(
            "anchor placo: not available (pip install placo, or set PASSO_PLACO_PYTHON) — no ratio"
        )
        return
    pl = float(np.median(res["times"])) * 1e3
    print(
        f"anchor placo {res['version']} KinematicsSolver: {pl:.3f} ms per solve (median), "
        f"{np.mean(res['iterations']):.1f} iterations, success {np.mean(res['ok']):.3f}"
    )
    print(f"ratio passo / placo time: {ms / pl:.2f}x")


if __name__ == "__main__":
    main()
