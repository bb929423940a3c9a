"""OMPL's benchmark log format (``ompl::tools::Benchmark::saveResultsToStream``), readable by
``ompl_benchmark_statistics.py`` and Planner Arena.

Layout: a header (version, experiment, host, date, setup and CPU blocks ``<<<| … |>>>``, seed,
limits, run count, total time), one enum (``status`` with OMPL's PlannerStatus strings), then
per planner its name, common properties, the sorted property names with their SQL types
(``time REAL``, ``solved BOOLEAN``, ``status ENUM``…), and one ``; ``-separated line per run.
"""

from __future__ import annotations

import datetime
import os
import platform
import socket
from dataclasses import dataclass, field

from passo import __version__
from passo._io import write_text
from passo.planning.result import OMPL_STATUS_NAMES


@dataclass
class PlannerRuns:
    """The runs of one planner: ``runs`` are dicts of ``"name TYPE" -> value``."""

    name: str
    common: dict[str, object] = field(default_factory=dict)
    runs: list[dict[str, object]] = field(default_factory=list)


@dataclass
class Experiment:
    """One benchmark experiment (one problem)."""

    name: str
    planners: list[PlannerRuns]
    seed: int = 0
    max_time: float = 1.0
    max_mem: float = 4096.0
    run_count: int = 1
    total_duration: float = 0.0
    setup_info: str = ""
    start_time: datetime.datetime = field(default_factory=datetime.datetime.now)


def _value(v: object) -> str:
    if isinstance(v, bool):
        return "1" if v else "0"
    if isinstance(v, float):
        return repr(v) if v == v and abs(v) != float("inf") else "nan" if v != v else "inf"
    return str(v)


def experiment_text(exp: Experiment) -> str:
    """The log text of one experiment."""
    lines = [
        f"passo version {__version__}",
        f"Experiment {exp.name or 'NO_NAME'}",
        f"Running on {socket.gethostname() or 'UNKNOWN'}",
        f"Starting at {exp.start_time.strftime('%Y-%b-%d %H:%M:%S.%f')}",
        "<<<|",
        exp.setup_info,
        "|>>>",
        "<<<|",
        f"{platform.processor() or platform.machine()}, {os.cpu_count()} cores",
        "|>>>",
        f"{exp.seed} is the random seed",
        f"{exp.max_time} seconds per run",
        f"{exp.max_mem} MB per run",
        f"{exp.run_count} runs per planner",
        f"{exp.total_duration} seconds spent to collect the data",
        "1 enum type",
        "status|" + "|".join(OMPL_STATUS_NAMES),
        f"{len(exp.planners)} planners",
    ]
    for p in exp.planners:
        lines.append(p.name)
        lines.append(f"{len(p.common)} common properties")
        lines += [f"{k} = {_value(v)}" for k, v in sorted(p.common.items())]
        props = sorted({k for r in p.runs for k in r})
        lines.append(f"{len(props)} properties for each run")
        lines += props
        lines.append(f"{len(p.runs)} runs")
        for r in p.runs:
            lines.append("".join((_value(r[k]) if k in r else "") + "; " for k in props))
        lines.append(".")
    return "\n".join(lines) + "\n"


def write_log(path: str | os.PathLike[str], experiments: list[Experiment]) -> None:
    """Write one or more experiments to one log file (atomically)."""
    write_text(path, "".join(experiment_text(e) for e in experiments))
