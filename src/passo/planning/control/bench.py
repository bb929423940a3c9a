"""Benchmarks of the control planners on the kinodynamic problems, in OMPL's log format.

``passo bench --problem kino_car --planners RRT,SST [--ompl]`` runs passo's control planners
(labelled ``control_<name>``) and, with ``--ompl``, OMPL's own where its Python package can
make them — RRT, KPIECE1, EST — (``ompl_control_<name>``, the same propagator and goal through
:mod:`passo.planning.control.ompl_control`) on the same problem, one run after the other in
this process (the problems hold MuJoCo models and thread pools that do not fork well). Each run logs OMPL's properties plus ``control duration REAL``
(the plan's duration [s]) and ``propagations INTEGER``.
"""

from __future__ import annotations

import time
from collections.abc import Sequence

from passo.errors import InvalidArgument
from passo.planning.benchmark.log import Experiment, PlannerRuns
from passo.planning.control.planner import control_planner_class, make_control_planner
from passo.planning.control.problem import ControlProblem
from passo.planning.control.problems import KINODYNAMIC_PROBLEMS
from passo.planning.control.result import ControlPlanResult
from passo.planning.problem import Termination
from passo.planning.result import PlannerStatus


def _row(r: ControlPlanResult, wall: float) -> dict[str, object]:
    solved = r.status is PlannerStatus.EXACT
    return {
        "time REAL": float(r.stats.time_s),
        "solved BOOLEAN": solved,
        "approximate solution BOOLEAN": r.status is PlannerStatus.APPROXIMATE,
        "status ENUM": r.status.ompl_index,
        "control duration REAL": r.duration if solved else float("nan"),
        "solution length REAL": float(len(r.durations)) if solved and r.durations is not None
        else float("nan"),
        "graph states INTEGER": int(r.stats.graph_states),
        "iterations INTEGER": int(r.stats.iterations),
        "valid state checks INTEGER": int(r.stats.state_checks),
        "propagations INTEGER": int(r.stats.validity_calls),
        "wall time REAL": wall,
    }


def run_control(problem: ControlProblem, planner: str, time_limit: float, seed: int,
                ompl: bool = False) -> dict[str, object]:
    """One run of passo's (or OMPL's) control planner; its log properties."""
    t0 = time.perf_counter()
    if ompl:
        from passo.planning.control.ompl_control import solve_with_ompl_control

        r = solve_with_ompl_control(problem, planner, time_limit, seed=seed)
    else:
        r = make_control_planner(planner, rng=seed).solve(problem, Termination(time_limit))
    return _row(r, time.perf_counter() - t0)


def benchmark_control(problems: Sequence[str], planners: Sequence[str], *, runs: int = 10,
                      time_limit: float = 1.0, seed: int = 0,
                      ompl: bool = False) -> list[Experiment]:
    """Control planners × kinodynamic problems × runs, one :class:`Experiment` per problem.
    SST stops at its first plan (``cost_threshold = inf``), as the other planners do."""
    from passo.planning.control.ompl_control import OMPL_CONTROL_PLANNERS

    if runs < 1:
        raise InvalidArgument(f"--runs must be >= 1, got {runs}")
    Termination(time_limit)
    names = [control_planner_class(p).name for p in planners]
    out = []
    for prob in problems:
        p = KINODYNAMIC_PROBLEMS[prob]()
        p.cost_threshold = float("inf")
        t0 = time.perf_counter()
        groups = []
        for name in names:
            kinds = [False] + ([True] if ompl and name in OMPL_CONTROL_PLANNERS else [])
            for k in kinds:
                pr = PlannerRuns(("ompl_control_" if k else "control_") + name,
                                 {"kind": "ompl" if k else "passo", "propagation step": p.dt,
                                  "min control duration": p.min_steps,
                                  "max control duration": p.max_steps})
                pr.runs = [run_control(p, name, time_limit, seed * 1_000_003 + i, k)
                           for i in range(runs)]
                groups.append(pr)
        out.append(Experiment(name=prob, planners=groups, seed=seed, max_time=time_limit,
                              run_count=runs, total_duration=time.perf_counter() - t0,
                              setup_info=f"problem {prob}; state dim {p.space.dim}; control dim "
                              f"{p.control_space.dim} ({p.control_space.kind})"))
    return out
