"""A walk's verdict: ``"ok"`` only when every stage that ran passed.

One place decides what ``summary.json``'s ``status`` and ``failed_checks`` say, what
``report.html`` shows and what the commands exit with (DESIGN.md: 0 when every check passed,
1 when a stage ran but its result is not acceptable). The stages and their checks:

- planning (``passo walk``): ``multibody_zmp`` (the multibody ZMP keeps the required margin
  inside the support polygon on every tick), ``collision`` (world and self), ``joint_limits``
  (positions and velocities);
- physics (``--simulate``, ``passo simulate``): ``fell``, ``final_stance`` (the simulated final
  stance more than ``goal_tolerance_m`` from the planned one), ``simulation_error`` (the
  simulation could not run: the planning results are kept, the error is recorded).

The status names the most serious failure: ``"fell"`` (or ``"simulation_failed"``) before
``"checks_failed"`` (a planning check) before ``"off_plan"`` (stayed up, ended too far away);
``failed_checks`` lists every check that failed.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

PLANNING_CHECKS = ("multibody_zmp", "collision", "joint_limits")
SIMULATION_CHECKS = ("simulation_error", "fell", "final_stance")
STATUSES = ("ok", "checks_failed", "fell", "off_plan", "simulation_failed")


def planning_failures(checks: Mapping[str, Any]) -> list[str]:
    """The planning checks that failed, from ``summary.json``'s ``checks`` record."""
    failed = []
    if not checks.get("zmp_ok", False):
        failed.append("multibody_zmp")
    if not checks.get("collision_free", False):
        failed.append("collision")
    if not checks.get("joint_limits_ok", False):
        failed.append("joint_limits")
    return failed


def simulation_status(sim: Mapping[str, Any]) -> str:
    """``"ok"``, ``"fell"``, ``"off_plan"`` or ``"simulation_failed"`` of a ``sim.json`` record."""
    if sim.get("error"):
        return "simulation_failed"
    if sim.get("fell"):
        return "fell"
    tol = float(sim.get("goal_tolerance_m", 0.05))
    err = sim.get("goal_error_m")
    if err is None or not float(err) <= tol:
        return "off_plan"
    return "ok"


def simulation_failures(sim: Mapping[str, Any]) -> list[str]:
    """The physics checks that failed (see the module docstring)."""
    return {"ok": [], "fell": ["fell"], "off_plan": ["final_stance"],
            "simulation_failed": ["simulation_error"]}[simulation_status(sim)]


def walk_status(summary: Mapping[str, Any]) -> tuple[str, list[str]]:
    """``(status, failed_checks)`` of a ``summary.json`` record (its ``checks`` and, when the
    walk was simulated, its ``simulation``)."""
    failed = planning_failures(summary.get("checks") or {})
    sim = summary.get("simulation")
    sim_status = "ok"
    if isinstance(sim, Mapping):
        sim_status = simulation_status(sim)
        failed += simulation_failures(sim)
    if sim_status in ("fell", "simulation_failed"):
        return sim_status, failed
    if any(f in PLANNING_CHECKS for f in failed):
        return "checks_failed", failed
    return sim_status, failed


def set_walk_status(summary: dict[str, Any]) -> str:
    """Write ``status`` and ``failed_checks`` into ``summary``; returns the status."""
    status, failed = walk_status(summary)
    summary["status"], summary["failed_checks"] = status, failed
    return status


def describe_failures(failed: list[str], summary: Mapping[str, Any]) -> str:
    """One line saying which checks failed, with their figures (for stderr and the report)."""
    ch = summary.get("checks") or {}
    sim = summary.get("simulation") if isinstance(summary.get("simulation"), Mapping) else {}
    assert isinstance(sim, Mapping)
    words = {
        "multibody_zmp": f"multibody ZMP margin {1e3 * float(summary.get('zmp_margin_min_m', float('nan'))):.1f} mm "
                         f"< {1e3 * float(ch.get('zmp_margin_required_m', 0.005)):.1f} mm",
        "collision": "collision (" + ", ".join("–".join(p) for p in ch.get("collision_pairs", [])[:3]) + ")",
        "joint_limits": f"joint limits ({ch.get('joint_velocity_worst')} at "
                        f"{ch.get('joint_velocity_ratio_max')} × its velocity limit"
                        + ("" if ch.get("joint_position_ok", True) else ", positions outside") + ")",
        "fell": f"fell in the simulation at t = {float(sim.get('fall_time_s') or float('nan')):.2f} s",
        "final_stance": f"final stance {1e3 * float(sim.get('goal_error_m') or float('nan')):.0f} mm from the plan "
                        f"(> {1e3 * float(sim.get('goal_tolerance_m', 0.05)):.0f} mm)",
        "simulation_error": f"the simulation failed: {sim.get('error')}",
    }
    return "; ".join(words.get(f, f) for f in failed)
