"""A sweep's results: one row per job, kept as they come, tabulated and scored.

Rows are appended to ``rows.jsonl`` as each job finishes (one JSON line, written with one
``write`` on an append-only file and flushed), so a killed sweep keeps every finished job and
a resumed one skips them; a line cut short by the kill is ignored. ``results.csv`` (and
``results.parquet`` when pyarrow is installed) is the table of the rows in job order.

The score of a configuration is its success rate ``k / n`` with the Wilson score interval
(Wilson 1927; Brown, Cai & DasGupta, "Interval estimation for a binomial proportion", 2001):

    (p + z²/2n ± z sqrt(p(1-p)/n + z²/4n²)) / (1 + z²/n),   z = 1.96 for 95 %,

which, unlike the normal approximation, stays inside [0, 1] and is honest at 0 or n successes.
"""

from __future__ import annotations

import csv
import json
import math
import os
from collections import Counter
from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import Any

from passo.sweep.job import TIME_COLUMNS

ROWS_FILE = "rows.jsonl"
COLUMNS = ("job_id", "index", "config", "robot", "scene", "generator", "variant", "seed", "scene_seed",
           "status", "cause", "stage", "detail", "steps", "duration_s", "zmp_margin_min_m", "collision_free",
           "fell", "goal_error_m", "max_tilt_rad", "push_impulse_ns", "push_time_s", "attempts",
           "realtime_factor", *TIME_COLUMNS, "t_total_s")
MEASURED = ("realtime_factor", *TIME_COLUMNS, "t_total_s")
"""Columns that depend on the machine and its load, not on the job: left out when tables are compared."""


def append_row(path: Path, row: dict[str, Any]) -> None:
    """Append one row as a JSON line (one write, flushed to disk)."""
    line = (json.dumps(row, allow_nan=False, default=str) + "\n").encode()
    fd = os.open(path, os.O_WRONLY | os.O_APPEND | os.O_CREAT, 0o644)
    try:
        os.write(fd, line)
        os.fsync(fd)
    finally:
        os.close(fd)


def read_rows(path: Path) -> dict[str, dict[str, Any]]:
    """The rows kept in ``rows.jsonl`` by job id (the first of a job's rows; broken lines skipped)."""
    rows: dict[str, dict[str, Any]] = {}
    if not path.exists():
        return rows
    for line in path.read_text().splitlines():
        try:
            row = json.loads(line)
        except json.JSONDecodeError:
            continue
        if isinstance(row, dict) and "job_id" in row:
            rows.setdefault(str(row["job_id"]), row)
    return rows


def write_tables(directory: Path, rows: Sequence[dict[str, Any]]) -> list[Path]:
    """``results.csv`` (and ``results.parquet`` with pyarrow) of ``rows``; the paths written."""
    from passo._io import atomic_path

    written = []
    with atomic_path(directory / "results.csv") as tmp, open(tmp, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(COLUMNS), extrasaction="ignore")
        w.writeheader()
        for r in rows:
            w.writerow({c: "" if r.get(c) is None else r.get(c) for c in COLUMNS})
    written.append(directory / "results.csv")
    try:
        import pyarrow as pa
        import pyarrow.parquet as pq
    except ImportError:
        return written
    table = pa.Table.from_pylist([{c: r.get(c) for c in COLUMNS} for r in rows])
    with atomic_path(directory / "results.parquet") as tmp:
        pq.write_table(table, tmp)
    written.append(directory / "results.parquet")
    return written


def wilson(k: int, n: int, z: float = 1.96) -> tuple[float, float]:
    """The Wilson score interval of ``k`` successes in ``n`` trials (module docstring)."""
    if n == 0:
        return 0.0, 1.0
    p = k / n
    den = 1.0 + z * z / n
    mid = (p + z * z / (2 * n)) / den
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / den
    return max(0.0, mid - half), min(1.0, mid + half)


def scores(rows: Iterable[dict[str, Any]], key: str = "config") -> list[dict[str, Any]]:
    """Per value of ``key``: jobs, successes, rate, Wilson 95 % interval, failures by cause."""
    groups: dict[str, list[dict[str, Any]]] = {}
    for r in rows:
        groups.setdefault(str(r[key]), []).append(r)
    out = []
    for name, rs in groups.items():
        k = sum(r["status"] == "ok" for r in rs)
        lo, hi = wilson(k, len(rs))
        out.append({key: name, "jobs": len(rs), "ok": k, "rate": k / len(rs), "lo": lo, "hi": hi,
                    "causes": dict(Counter(r["cause"] for r in rs if r["status"] != "ok").most_common())})
    return out
