"""Example 5: kinematics and balance — FK, Jacobians, leg IK (analytic and numerical), CoM, ZMP.

Run: ``.venv/bin/python examples/05_kinematics.py [ROBOT] [-o OUT_DIR]`` (default
``passo-mini``; ``robovie-x`` has 5-DoF legs). Prints what each step finds and writes
``support_zmp.png`` (the support polygon of both soles; the multibody and point-mass ZMP of
the CoM moving on a circle — the ZMP runs on a wider circle, ``c − (z_c/g) c̈``) into OUT_DIR.
"""

from __future__ import annotations

import argparse
import os
from pathlib import Path

import numpy as np
import pinocchio as pin

from passo.balance import (
    signed_distance,
    sole_polygons_world,
    support_polygon,
    zmp_multibody_trajectory,
    zmp_point_mass,
)
from passo.kinematics import (
    ComTarget,
    FrameTarget,
    IKOptions,
    LegIK,
    com,
    frame_jacobian,
    frame_pose,
    solve_ik,
    total_mass,
)
from passo.robot import load_robot


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument(
        "robot", nargs="?", default="passo-mini", help="URDF/xacro file or built-in name"
    )
    ap.add_argument("-o", "--out", default="example-kinematics", help="output folder")
    args = ap.parse_args()
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)

    robot = load_robot(args.robot)
    h = robot.humanoid
    q = robot.q_standing
    left, right = h.legs["left"], h.legs["right"]

    # forward kinematics, Jacobian, centre of mass
    T = frame_pose(robot, q, left.foot_frame)
    J = frame_jacobian(robot, q, left.foot_frame)
    print(f"{robot.name}: {total_mass(robot):.2f} kg, CoM at {np.round(com(robot, q), 4)} m")
    print(
        f"left foot at {np.round(T.translation, 4)} m; Jacobian {J.shape}, rank {np.linalg.matrix_rank(J)}"
    )

    # analytic leg IK, batched: the left foot lifted 0–4 cm and swung 0–4 cm forward
    ik = LegIK.for_leg(robot, "left")
    T_pf = frame_pose(robot, q, h.pelvis).actInv(T).homogeneous
    s = np.linspace(0.0, 1.0, 50)
    targets = np.repeat(T_pf[None], len(s), axis=0)
    targets[:, 0, 3] += 0.04 * s
    targets[:, 2, 3] += 0.04 * np.sin(np.pi * s)
    _, ok = ik.solve(targets)
    print(
        f"leg IK ({ik.kind}{', ' + ik.reason if ik.reason else ''}): {ok.sum()}/{len(ok)} swing poses reached"
    )
    far = T_pf.copy()
    far[2, 3] -= 1.0
    print(f"a foot 1 m lower than standing: reached = {bool(ik.solve(far)[1][0])}")

    # whole-body numerical IK: both feet stay, the CoM moves 2 cm over the left foot
    c0 = com(robot, q)
    c_ref = c0 + np.array([0.0, 0.02, -0.01])
    feet = [
        FrameTarget(leg.foot_frame, frame_pose(robot, q, leg.foot_frame)) for leg in (left, right)
    ]
    res = solve_ik(
        robot,
        q,
        [*feet, ComTarget(c_ref)],
        joints=[*left.joints, *right.joints],
        free_base=True,
        options=IKOptions(method="dls"),
    )
    print(
        f"whole-body IK: {res.message}; CoM error {np.linalg.norm(com(robot, res.q) - c_ref):.1e} m"
    )

    # a CoM circling (base moving on a 1.2 cm circle at 0.8 Hz): multibody and point-mass ZMP
    n, w, amp = 200, 2.0 * np.pi * 0.8, 0.012
    t = np.linspace(0.0, 1.25, n)
    Q = np.repeat(q[None], n, axis=0)
    Q[:, 0] += amp * np.sin(w * t)
    Q[:, 1] += amp * np.cos(w * t)
    V, A = np.zeros((n, robot.model.nv)), np.zeros((n, robot.model.nv))
    V[:, 0], V[:, 1] = amp * w * np.cos(w * t), -amp * w * np.sin(w * t)
    A[:, 0], A[:, 1] = -amp * w * w * np.sin(w * t), -amp * w * w * np.cos(w * t)
    Z = zmp_multibody_trajectory(robot, Q, V, A)
    C = np.array([com(robot, qi) for qi in Q])
    Zp = zmp_point_mass(C, np.column_stack([A[:, 0], A[:, 1], np.zeros(n)]))
    poly = support_polygon(sole_polygons_world(robot, q))
    margin = signed_distance(Z, poly)
    print(
        f"ZMP of the CoM circle: multibody vs point mass differ by ≤ {np.abs(Z - Zp).max():.1e} m; "
        f"smallest margin to the support polygon {margin.min() * 1000:.1f} mm"
    )

    os.environ.setdefault("MPLBACKEND", "Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(5, 5))
    ring = np.vstack([poly, poly[:1]])
    ax.fill(ring[:, 0], ring[:, 1], color="tab:green", alpha=0.2, label="support polygon")
    for side, sole in sole_polygons_world(robot, q).items():
        r = np.vstack([sole, sole[:1]])
        ax.plot(r[:, 0], r[:, 1], "k-", lw=1)
        ax.annotate(side, sole.mean(axis=0), ha="center")
    ax.plot(C[:, 0], C[:, 1], "b--", lw=1, label="CoM (ground projection)")
    ax.plot(Z[:, 0], Z[:, 1], "r-", lw=2, label="ZMP multibody")
    ax.plot(Zp[:, 0], Zp[:, 1], "y:", lw=2, label="ZMP point mass")
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title(f"{robot.name}: CoM on a {amp * 100:.1f} cm circle at 0.8 Hz")
    ax.legend(loc="lower right", fontsize=8)
    fig.tight_layout()
    fig.savefig(out / "support_zmp.png", dpi=120)
    print(f"wrote {out / 'support_zmp.png'}")


if __name__ == "__main__":
    pin.seed(0)
    main()
