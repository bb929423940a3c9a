"""The robots and routes the physics integration tests and ``benchmarks/bench_walk_simulate_robots.py``
walk: example-robot-data's humanoids and the built-ins, each on a floor, straight 2 m, a 180°
turn, and 4 m round a box, planned and simulated with passo's defaults.

Only the footstep search is pinned (ARA*'s first solution at ε = 2, so the plan is the same on
a loaded machine as on a quiet one, and close to the optimal one: ε = 8's first solution
zig-zags); everything else is what ``passo walk --simulate`` does.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from importlib import metadata
from pathlib import Path
from typing import Any

import trimesh


def robots_dir() -> Path | None:
    """example-robot-data's ``robots`` folder, from its installed-files record (None when absent)."""
    try:
        dist = metadata.distribution("example-robot-data")
    except metadata.PackageNotFoundError:
        return None
    for f in dist.files or ():
        parts = f.parts
        if "robots" in parts and parts.index("robots") > 0 and parts[parts.index("robots") - 1] == "example-robot-data":
            return Path(str(dist.locate_file(Path(*parts[: parts.index("robots") + 1]))))
    return None


ERD_URDFS = {  # name → URDF inside example-robot-data
    "talos": "talos_data/robots/talos_reduced.urdf",
    "romeo": "romeo_description/urdf/romeo_small.urdf",
    "icub": "icub_description/robots/icub_reduced.urdf",
    "g1": "g1_description/urdf/g1_29dof_rev_1_0.urdf",
    "alexander": "alexander_description/urdf/alexander_v1.lowerBodyOnly.urdf",
    "human": "human_description/robots/human.urdf",
}
BUILTINS = ("passo-mini", "robovie-x")
ROBOTS = (*BUILTINS, *ERD_URDFS)


@dataclass(frozen=True)
class Route:
    """A walk on a floor: the world (``"box"``: :func:`box_world`) and the two stances."""

    name: str
    world: str
    start: tuple[float, float, float]
    goal: tuple[float, float, float]


ROUTES = {
    "straight": Route("straight", "empty", (-1.0, 0.0, 0.0), (1.0, 0.0, 0.0)),
    "turn": Route("turn", "empty", (0.0, 0.0, 0.0), (0.0, 0.0, math.pi)),
    "box": Route("box", "box", (0.0, 0.0, 0.0), (4.0, 0.0, 0.0)),
}


def box_world(directory: Path) -> Path:
    """A 6 m × 3 m floor slab (top at z = 0) with a 0.4 m × 0.4 m × 0.5 m box at (2, 0): the
    box route walks 4 m round it. Written into ``directory`` (once) as an OctoMap ``.bt`` at
    2 cm (``passo map``), so MuJoCo gets the octree's boxes: the mesh import of the cropped
    floor slab (a flat piece) crashes in Qhull until ``simulation/world_geoms.py`` handles
    degenerate pieces."""
    path = directory / "box_route.bt"
    if not path.exists():
        from passo.world import load_world

        floor = trimesh.creation.box((6.0, 3.0, 0.02), trimesh.transformations.translation_matrix((2.0, 0.0, -0.01)))
        box = trimesh.creation.box((0.4, 0.4, 0.5), trimesh.transformations.translation_matrix((2.0, 0.0, 0.25)))
        directory.mkdir(parents=True, exist_ok=True)
        mesh = directory / "box_route.stl"
        trimesh.util.concatenate([floor, box]).export(mesh)
        load_world(mesh, resolution=0.02).save(path)
    return path


def robot_source(name: str) -> tuple[str, list[str]]:
    """``(source, package_paths)`` of a robot of :data:`ROBOTS`."""
    if name in BUILTINS:
        return name, []
    root = robots_dir()
    if root is None:
        raise FileNotFoundError("example-robot-data is not installed")
    return str(root / ERD_URDFS[name]), [str(root)]


def scenario(robot: str, route: Route, world_dir: Path, *, simulation: dict[str, Any] | None = None,
             footsteps: dict[str, Any] | None = None) -> Any:
    """The scenario ``passo walk --world … --robot … --start … --goal … --simulate`` runs for
    this robot and route (footsteps: ARA*'s first solution at ε = 2; no pictures)."""
    from passo.scenario import scenario_from_dict

    source, packages = robot_source(robot)
    world = str(box_world(world_dir)) if route.world == "box" else route.world
    doc: dict[str, Any] = {
        "start": list(route.start), "goal": list(route.goal),
        "world": {"source": world}, "robot": {"source": source, "package_path": packages},
        "footsteps": {"until_first_solution": True, "initial_epsilon": 2.0, "time_limit": 120.0,
                      **(footsteps or {})},
        "simulation": {"render": False, "keyframes": 0, **(simulation or {})},
        "output": {"plots": False, "report": True},
    }
    return scenario_from_dict(doc)


@dataclass
class RouteRun:
    """What one robot × route gave: the summary, wall and CPU seconds (per stage and in all)."""

    robot: str
    route: str
    summary: dict[str, Any]
    wall_s: float
    cpu_s: float

    def row(self) -> dict[str, Any]:
        s = self.summary
        sim = s.get("simulation") or {}
        return {"robot": self.robot, "route": self.route, "status": s.get("status"),
                "failed": ",".join(s.get("failed_checks", [])), "steps": s.get("steps"),
                "zmp_margin_mm": round(1e3 * float(s.get("zmp_margin_min_m", float("nan"))), 1),
                "fell": sim.get("fell"), "final_error_mm": round(1e3 * float(sim.get("goal_error_m", float("nan"))), 1),
                "slip_mm": round(1e3 * max((sim.get("foot_slip_m") or {"-": float("nan")}).values()), 1),
                "wall_s": round(self.wall_s, 1), "cpu_s": round(self.cpu_s, 1)}


def run_route(robot: str, route: str, out_dir: Path, world_dir: Path, **kw: Any) -> RouteRun:
    """``passo walk --simulate`` of one robot on one route, into ``out_dir``."""
    from passo.pipeline import run_scenario

    t0, c0 = time.perf_counter(), time.process_time()
    outcome = run_scenario(scenario(robot, ROUTES[route], world_dir, **kw), out_dir, simulate=True)
    return RouteRun(robot, route, outcome.summary, time.perf_counter() - t0, time.process_time() - c0)
