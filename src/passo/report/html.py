"""``report.html``: one page a person reads — what was asked, what came out, whether it holds.

Plain HTML with the pictures beside it in the walk directory (relative links), the check
results in a coloured table, the parameters and the time per stage. No JavaScript.
"""

from __future__ import annotations

import html
import os
from pathlib import Path
from typing import Any

from passo._io import write_text
from passo.walk_status import describe_failures, simulation_status

CAPTIONS = {
    "floor_map.png": "The world's floor map (obstacles, distance field) and the demo route",
    "octree_slices.png": "Slices of the world's octree",
    "footsteps.png": "Footsteps on the floor map (left blue, right red; start green, goal orange)",
    "com_zmp_plane.png": "CoM and ZMP in the plane over the soles (double-support polygons shaded)",
    "com_zmp_time.png": "CoM and ZMP over time, and the ZMP's margin inside the support polygon",
    "joints.png": "Leg joint angles (the arms and head hold their standing pose)",
    "stages.png": "Time per stage",
    "sim_base.png": "Simulation: the base over time",
    "sim_cop_zmp.png": "Simulation: measured centre of pressure against the planned ZMP",
    "sim_keyframes.png": "Simulation: keyframes",
}
ORDER = list(CAPTIONS)

STYLE = """
body { font-family: system-ui, sans-serif; margin: 2em auto; max-width: 1100px; color: #222; }
h1 { font-size: 1.5em; } h2 { font-size: 1.15em; margin-top: 1.6em; border-bottom: 1px solid #ddd; }
table { border-collapse: collapse; margin: 0.5em 0; font-size: 0.92em; }
td, th { border: 1px solid #ccc; padding: 3px 8px; text-align: left; vertical-align: top; }
.ok { background: #e3f6e3; } .bad { background: #fbe3e3; }
figure { margin: 1em 0; } figure img { max-width: 100%; border: 1px solid #eee; }
figcaption { font-size: 0.9em; color: #555; } code { font-size: 0.9em; }
"""


def _num(value: object, scale: float, digits: int) -> str:
    """``value × scale`` with ``digits`` decimals, or ``?`` when it is missing."""
    try:
        return f"{float(value) * scale:.{digits}f}"  # type: ignore[arg-type]
    except (TypeError, ValueError):
        return "?"


def _row(k: str, v: Any, cls: str = "") -> str:
    c = f' class="{cls}"' if cls else ""
    return f"<tr{c}><th>{html.escape(k)}</th><td>{html.escape(str(v))}</td></tr>"


def _check_rows(s: dict[str, Any]) -> str:
    ch = s.get("checks", {})
    rows = []
    zmp_ok = bool(ch.get("zmp_ok"))
    rows.append(_row("multibody ZMP inside the support polygon",
                     f"min margin {1000 * s.get('zmp_margin_min_m', float('nan')):.1f} mm "
                     f"(required {1000 * ch.get('zmp_margin_required_m', 0):.1f} mm); "
                     f"{100 * ch.get('zmp_fraction_outside', 0):.2f} % of ticks outside",
                     "ok" if zmp_ok else "bad"))
    free = bool(s.get("collision_free"))
    what = "world and self" if ch.get("collision_world_checked") else "self (no world)"
    detail = f"{ch.get('collision_ticks_checked', 0)} ticks checked ({what})"
    if not free:
        pairs = ", ".join("–".join(p) for p in ch.get("collision_pairs", []))
        detail += f"; {ch.get('collision_ticks', 0)} in collision from t = {ch.get('collision_first_time_s')} s: {pairs}"
    rows.append(_row("collision-free", detail, "ok" if free else "bad"))
    lim_ok = bool(ch.get("joint_limits_ok"))
    rows.append(_row("joint limits", f"positions {'inside' if ch.get('joint_position_ok') else 'OUTSIDE'} the limits; "
                     f"fastest joint {ch.get('joint_velocity_worst')} at {ch.get('joint_velocity_ratio_max')} × "
                     "its velocity limit", "ok" if lim_ok else "bad"))
    rows.append(_row("CoM tracking (full model vs plan)", f"max error {1e3 * s.get('com_error_max_m', 0):.4f} mm"))
    rows.append(_row("feet on their planned poses", f"max error {1e3 * s.get('foot_error_max_m', 0):.4f} mm"))
    sim = s.get("simulation")
    if isinstance(sim, dict):
        status = simulation_status(sim)
        if status == "simulation_failed":
            rows.append(_row("physics simulation (MuJoCo)", f"FAILED to run: {sim.get('error')}", "bad"))
            return "".join(rows)
        fell = bool(sim.get("fell"))
        verdict = f"FELL at t = {_num(sim.get('fall_time_s'), 1.0, 2)} s" if fell else "stayed up"
        rows.append(_row("physics simulation (MuJoCo)",
                         f"{verdict}; max tilt {_num(sim.get('max_tilt_rad'), 57.29578, 1)}°, "
                         f"{_num(sim.get('realtime_factor'), 1.0, 1)}× real time, stabilizer "
                         f"{sim.get('stabilizer')}", "bad" if fell else "ok"))
        rows.append(_row("simulated final stance",
                         f"{_num(sim.get('goal_error_m'), 1e3, 1)} mm from the planned one (allowed "
                         f"{_num(sim.get('goal_tolerance_m', 0.05), 1e3, 0)} mm)",
                         "ok" if status == "ok" else "bad"))
        slip = sim.get("foot_slip_m") or {}
        rows.append(_row("foot slip (largest drift of a loaded sole)",
                         ", ".join(f"{k} {_num(v, 1e3, 1)} mm" for k, v in slip.items()) or "?"))
    return "".join(rows)


def result_text(s: dict[str, Any]) -> str:
    """The report's result line: the status, and which checks failed with their figures."""
    status = str(s.get("status"))
    failed = list(s.get("failed_checks") or [])
    return status if status == "ok" or not failed else f"{status}: {describe_failures(failed, s)}"


def write_report(outcome: Any, directory: str | os.PathLike[str], pictures: dict[str, str] | None = None) -> Path:
    """Write ``report.html`` in ``directory`` from the outcome's summary and the PNGs there.

    ``pictures`` maps file names to captions; ``None`` takes every PNG in the directory.
    """
    d = Path(directory)
    s = outcome.summary
    if pictures is None:
        found = sorted(p.name for p in d.glob("*.png"))
        found.sort(key=lambda n: ORDER.index(n) if n in ORDER else len(ORDER))
        pictures = {n: CAPTIONS.get(n, n) for n in found}
    scen = s.get("scenario") or {}
    head = [
        _row("robot", f"{s.get('robot_name')} ({s.get('robot_urdf')})"),
        _row("world", (s.get("world") or {}).get("source", "—")),
        _row("start → goal", f"{scen.get('start')} → {scen.get('goal')}"),
        _row("footsteps", f"{s.get('steps')} steps ({s.get('footstep_status')})"),
        _row("generator", s.get("generator")),
        _row("walk", f"{s.get('duration_s')} s, {s.get('ticks')} ticks at {s.get('control_rate_hz')} Hz, "
                     f"CoM height {s.get('com_height_m')} m"),
        _row("result", result_text(s), "ok" if s.get("status") == "ok" else "bad"),
    ]
    fit = s.get("fit") or []
    if len(fit) > 1 or s.get("stretched_steps"):
        drop = (s.get("walking") or {}).get("com_drop")
        head.append(_row("fitted to the robot",
                         f"{len(fit)} attempts; CoM lowered by {drop} × leg length; "
                         f"{len(s.get('stretched_steps') or {})} steps given a longer single support "
                         "(their swing was too fast for the joints' velocity limits)"))
    timings = s.get("timings_s", {})
    t_rows = "".join(_row(k, f"{v:.3f} s") for k, v in timings.items())
    t_rows += _row("total", f"{sum(timings.values()):.3f} s")
    params = "".join(_row(k, v) for k, v in (s.get("walking") or {}).items())
    figs = "".join(
        f'<figure><img src="{html.escape(n)}" alt="{html.escape(c)}"><figcaption>{html.escape(c)}</figcaption></figure>'
        for n, c in pictures.items())
    files = ", ".join(f'<a href="{n}">{n}</a>' for n in ("footsteps.json", "trajectory.csv", "com_zmp.csv",
                                                          "summary.json", "sim.json") if (d / n).exists())
    page = f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>passo walk — {html.escape(str(scen.get('name') or s.get('robot_name')))}</title>
<style>{STYLE}</style></head><body>
<h1>passo walk: {html.escape(str(s.get('robot_name')))} — {html.escape(str((s.get('world') or {}).get('source', '')))}</h1>
<table>{''.join(head)}</table>
<h2>Checks</h2><table>{_check_rows(s)}</table>
<h2>Pictures</h2>{figs}
<h2>Time per stage</h2><table>{t_rows}</table>
<h2>Walking parameters</h2><table>{params}</table>
<h2>Files</h2><p>{files}</p>
</body></html>
"""
    path = d / "report.html"
    write_text(path, page)
    return path
