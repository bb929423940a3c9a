"""passo's walk against placo's walk pattern generator and kinematics solver, same plan, same run.

Figures, on the built-in 6-DoF humanoid ``passo-mini`` walking 10 steps straight (12 supports
with the start and goal stances; single support 0.5 s, double support 0.1 s, CoM height as
passo chooses it):

* pattern generation time: passo's ``"lipm"`` and ``"preview"`` generators vs placo's
  ``WalkPatternGenerator.plan`` (its ZMP QP over the supports);
* whole-body IK time per control tick (200 Hz): passo's batched :class:`WholeBodyIK` vs placo's
  ``KinematicsSolver`` (one QP per tick through ``WalkTasks``);
* balance: the fraction of 1 ms samples whose planned ZMP is outside the support polygon, and
  the smallest margin — for passo also the multibody ZMP of the joint trajectory (goal: 0 %
  outside, ≥ 5 mm margin).

placo pins its own pinocchio build, so it runs in its own interpreter (``$PASSO_PLACO_PYTHON``,
``.venv-placo`` made by ``make bench``, or ``../placo-venv``), started by this script as a
worker that imports only numpy and placo. placo needs frames named ``left_foot``,
``right_foot`` (at the soles) and ``trunk``: the worker gets a copy of the URDF with those
fixed frames added. The machine is shared: timings are noisy.

Run: ``.venv/bin/python benchmarks/bench_walking_placo.py``
"""

from __future__ import annotations

import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent
STEPS = 10
SS, DS = 0.5, 0.1


def placo_worker(job_path: str) -> None:
    """Plan and track the walk with placo; print JSON (times, ZMP samples, support polygons)."""
    import placo

    job = json.loads(Path(job_path).read_text())
    robot = placo.HumanoidRobot(job["urdf"], placo.Flags.ignore_collisions)
    p = placo.HumanoidParameters()
    p.dt = 0.005
    p.single_support_duration = job["ss"]
    p.single_support_timesteps = 10
    p.double_support_ratio = job["ds"] / job["ss"]
    p.startend_double_support_ratio = 2.0
    p.planned_timesteps = 1000
    p.walk_com_height = job["zc"]
    p.walk_foot_height = job["step_height"]
    p.walk_trunk_pitch = 0.0
    p.walk_foot_rise_ratio = 0.2
    p.foot_length, p.foot_width = job["sole"]
    p.feet_spacing = job["spacing"]
    p.zmp_margin = 0.01
    robot.set_T_world_fbase(np.eye(4))
    robot.update_kinematics()
    sides = {"left": placo.HumanoidRobot_Side.left, "right": placo.HumanoidRobot_Side.right}
    steps = []
    for side, x, y, yaw in job["footsteps"]:
        f = placo.Footstep(p.foot_width, p.foot_length)
        f.side = sides[side]
        T = np.eye(4)
        T[:2, :2] = [[np.cos(yaw), -np.sin(yaw)], [np.sin(yaw), np.cos(yaw)]]
        T[:2, 3] = (x, y)
        f.frame = T
        steps.append(f)
    wpg = placo.WalkPatternGenerator(robot, p)
    t0 = time.perf_counter()
    supports = placo.FootstepsPlanner.make_supports(steps, 0.0, True, p.has_double_support(), True)
    traj = wpg.plan(supports, np.array([0.0, 0.0, job["zc"]]), 0.0)
    t_plan = time.perf_counter() - t0
    omega = np.sqrt(9.81 / job["zc"])
    ts = np.arange(0.0, traj.t_end, 0.001)
    zmp = [traj.get_p_world_ZMP(t, omega).tolist() for t in ts]
    polys = [np.asarray(traj.get_support(t).support_polygon()).tolist() for t in ts]
    solver = placo.KinematicsSolver(robot)
    solver.mask_fbase(False)
    solver.enable_joint_limits(True)
    tasks = placo.WalkTasks()
    tasks.initialize_tasks(solver, robot)
    ik = []
    for t in np.arange(0.0, traj.t_end, 0.005):
        t1 = time.perf_counter()
        tasks.update_tasks_from_trajectory(traj, t)
        robot.update_kinematics()
        solver.solve(True)
        ik.append(time.perf_counter() - t1)
    from importlib.metadata import version

    print(json.dumps({"plan_s": t_plan, "supports": len(supports), "ik_s": ik, "zmp": zmp, "polygons": polys,
                      "t_end": traj.t_end, "version": version("placo")}))


def placo_python() -> list[str] | None:
    """The interpreter that imports placo (shared with the kinematics benchmark)."""
    sys.path.insert(0, str(ROOT))
    from bench_kinematics_placo import placo_python as find

    return find()


def placo_urdf(robot, directory: Path) -> Path:
    """A copy of the robot's URDF with placo's frame names added as fixed links."""
    text = Path(robot.urdf_path).read_text()
    extra = []
    for side, name in (("left", "left_foot"), ("right", "right_foot")):
        leg = robot.humanoid.legs[side]
        x, y, z = leg.T_foot_sole.translation
        extra.append(f'<link name="{name}"/><joint name="{name}_placo" type="fixed"><parent link="{leg.foot_frame}"/>'
                     f'<child link="{name}"/><origin xyz="{x} {y} {z}" rpy="0 0 0"/></joint>')
    extra.append(f'<link name="trunk"/><joint name="trunk_placo" type="fixed"><parent link="{robot.humanoid.pelvis}"/>'
                 '<child link="trunk"/><origin xyz="0 0 0" rpy="0 0 0"/></joint>')
    out = directory / "robot_placo.urdf"
    out.write_text(text.replace("</robot>", "\n".join(extra) + "\n</robot>"))
    return out


def main() -> None:
    from passo.balance import signed_distance
    from passo.robot import load_robot
    from passo.walking import WalkingParams, WholeBodyIK, check_zmp, generate

    robot = load_robot("passo-mini")
    spec = robot.humanoid
    w, sx = spec.foot_separation, 0.06
    steps = [("right", 0.0, -w / 2, 0.0), ("left", 0.0, w / 2, 0.0)]
    for i in range(STEPS):
        side = "right" if i % 2 == 0 else "left"
        steps.append((side, sx * (i + 1), -w / 2 if side == "right" else w / 2, 0.0))
    last = steps[-1]
    steps.append(("left" if last[0] == "right" else "right", last[1], -last[2], 0.0))
    fs = [{"side": s, "x": x, "y": y, "z": 0.0, "yaw": t} for s, x, y, t in steps]
    print(f"plan: {STEPS} steps straight ({len(steps)} footsteps with both stances), passo-mini, "
          f"single support {SS} s, double support {DS} s")
    rows = {}
    for gen in ("lipm", "preview"):
        params = WalkingParams(generator=gen, single_support=SS, double_support=DS)
        wb = WholeBodyIK(robot, params)
        z_c = wb.default_com_height()
        t0 = time.perf_counter()
        plan = generate(fs, spec, params, com_height=z_c)
        t1 = time.perf_counter()
        body = wb.solve(plan)
        t2 = time.perf_counter()
        zc = check_zmp(robot, plan, body.q)
        # the plan's ZMP at 1 ms: the LIP between the 5 ms ticks is smooth, interpolate linearly
        ts = np.arange(0.0, plan.time[-1], 0.001)
        z1 = np.column_stack([np.interp(ts, plan.time, plan.zmp[:, k]) for k in range(2)])
        idx = np.minimum(np.searchsorted(plan.time, ts, side="right") - 1, len(plan) - 1)
        margins = np.empty(len(ts))
        for i in np.unique(idx):
            m = idx == i
            margins[m] = signed_distance(z1[m], plan.support_polygon(int(i)))
        rows[gen] = (t1 - t0, (t2 - t1) / len(plan), np.mean(margins < 0), margins.min(), zc)
        print(f"passo {gen:7s}: pattern {1e3 * (t1 - t0):7.1f} ms, whole-body IK {1e6 * (t2 - t1) / len(plan):6.1f} µs/tick "
              f"({len(plan)} ticks), plan ZMP outside {100 * np.mean(margins < 0):.2f} % of 1 ms samples "
              f"(min margin {1e3 * margins.min():.1f} mm); multibody ZMP outside {100 * zc.fraction_outside:.2f} % "
              f"(min margin {1e3 * zc.min_margin:.1f} mm)")
    cmd = placo_python()
    if cmd is None:
        print("placo: not available (make bench builds .venv-placo, or set PASSO_PLACO_PYTHON) — no ratio")
        return
    with tempfile.TemporaryDirectory() as tmp:
        job = Path(tmp) / "job.json"
        job.write_text(json.dumps({"urdf": str(placo_urdf(robot, Path(tmp))), "footsteps": steps, "ss": SS, "ds": DS,
                                   "zc": z_c, "step_height": 0.12 * spec.leg_length,
                                   "sole": list(spec.legs["left"].sole_size), "spacing": w}))
        out = subprocess.run([*cmd, __file__, "--placo-worker", str(job)], capture_output=True, text=True)
    if out.returncode != 0:
        print("placo worker failed:", (out.stderr.strip().splitlines() or [out.returncode])[-1])
        return
    res = json.loads(out.stdout.strip().splitlines()[-1])
    zmp = np.asarray(res["zmp"])
    d = np.array([float(signed_distance(z, np.asarray(poly))) for z, poly in zip(zmp, res["polygons"], strict=True)])
    ik = float(np.median(res["ik_s"]))
    print(f"placo {res['version']}: pattern {1e3 * res['plan_s']:7.1f} ms ({res['supports']} supports), "
          f"KinematicsSolver {1e6 * ik:6.1f} µs/tick, planned ZMP outside {100 * np.mean(d < 0):.2f} % of 1 ms "
          f"samples (min margin {1e3 * d.min():.1f} mm)")
    for gen, (tp, tik, out_frac, mmin, zc) in rows.items():
        print(f"ratio placo / passo {gen}: pattern {res['plan_s'] / tp:.2f}x, IK per tick {ik / tik:.1f}x; "
              f"passo {gen} goal 0 % outside with ≥ 5 mm: plan {100 * out_frac:.2f} % / {1e3 * mmin:.1f} mm, "
              f"multibody {100 * zc.fraction_outside:.2f} % / {1e3 * zc.min_margin:.1f} mm "
              f"({'met' if zc.fraction_outside == 0 and zc.min_margin >= 0.005 else 'NOT met'})")


if __name__ == "__main__":
    if len(sys.argv) == 3 and sys.argv[1] == "--placo-worker":
        placo_worker(sys.argv[2])
    else:
        main()
