"""Running a hostile-input case through the real CLI and judging the outcome against the contract.

:func:`run_case` runs one case — in this process through :func:`passo.cli.main` (stdout and
stderr captured at the file-descriptor level, so C++ noise counts too) or in a subprocess
(``python -m passo``) — and :func:`problems` says how it broke the contract: another exit code,
not exactly one stderr line on a refusal, a traceback, an output or a temporary left behind.
"""

from __future__ import annotations

import contextlib
import io
import os
import subprocess
import sys
import tempfile
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from pathlib import Path


@dataclass
class Case:
    """One hostile input: the command line (``{d}`` is the case's folder), what to write
    first, the exit codes allowed, and the outputs that must not exist afterwards."""

    name: str
    kind: str
    argv: list[str]
    setup: Callable[[Path], None] | None = None
    codes: tuple[int, ...] = (2,)
    outputs: tuple[str, ...] = ()
    subprocess: bool = False
    quick: bool = False
    env: dict[str, str] = field(default_factory=dict)
    #: the case exhausted the machine's memory before the fixes (``run_corpus.py --skip-hazards``
    #: counts it failed without running it on such a tree)
    hazard: bool = False


@dataclass
class Outcome:
    code: int | str
    stdout: str
    stderr: str


@contextlib.contextmanager
def _captured_fds() -> Iterator[dict[str, str]]:
    """stdout and stderr of this process (Python and C alike) while the block runs."""
    result: dict[str, str] = {}
    sys.stdout.flush()
    sys.stderr.flush()
    saved = os.dup(1), os.dup(2)
    files = tempfile.TemporaryFile(), tempfile.TemporaryFile()
    old = sys.stdout, sys.stderr
    os.dup2(files[0].fileno(), 1)
    os.dup2(files[1].fileno(), 2)
    sys.stdout = io.TextIOWrapper(os.fdopen(os.dup(1), "wb"), write_through=True)
    sys.stderr = io.TextIOWrapper(os.fdopen(os.dup(2), "wb"), write_through=True)
    try:
        yield result
    finally:
        sys.stdout.flush()
        sys.stderr.flush()
        sys.stdout.close()
        sys.stderr.close()
        sys.stdout, sys.stderr = old
        os.dup2(saved[0], 1)
        os.dup2(saved[1], 2)
        os.close(saved[0])
        os.close(saved[1])
        for key, f in zip(("stdout", "stderr"), files):
            f.seek(0)
            result[key] = f.read().decode("utf-8", "replace")
            f.close()


def run_case(case: Case, d: Path, *, in_process: bool | None = None, timeout: float = 90) -> Outcome:
    """Run ``case`` in folder ``d`` (its inputs written first)."""
    d.mkdir(parents=True, exist_ok=True)
    (d / "cache").mkdir(exist_ok=True)
    if case.setup is not None:
        case.setup(d)
    env = {"PASSO_QUIET": "1", "PASSO_CACHE_DIR": str(d / "cache"), "MPLBACKEND": "Agg", **case.env}
    argv = [a.replace("{d}", str(d)) for a in case.argv]
    if in_process is None:
        in_process = not case.subprocess
    if not in_process:
        full = {**os.environ, **env}
        try:
            p = subprocess.run([sys.executable, "-m", "passo", *argv], cwd=d, env=full, capture_output=True,
                               text=True, timeout=timeout, errors="replace")
        except subprocess.TimeoutExpired:
            return Outcome("timeout", "", "")
        return Outcome(p.returncode, p.stdout, p.stderr)
    import passo.progress
    from passo.cli import main

    saved_env = {k: os.environ.get(k) for k in env}
    cwd = os.getcwd()
    os.environ.update(env)
    passo.progress.set_quiet(True)
    code: int | str
    try:
        os.chdir(d)
        with _captured_fds() as out:
            try:
                code = main(argv)
            except SystemExit as e:
                code = e.code if isinstance(e.code, int) else 2
            except BaseException as e:
                code = f"exception {type(e).__name__}: {e}"[:200]
    finally:
        os.chdir(cwd)
        for k, v in saved_env.items():
            if v is None:
                os.environ.pop(k, None)
            else:
                os.environ[k] = v
    return Outcome(code, out.get("stdout", ""), out.get("stderr", ""))


def problems(case: Case, outcome: Outcome, d: Path) -> list[str]:
    """How ``outcome`` breaks the contract (empty: it keeps it)."""
    bad = []
    if outcome.code not in case.codes:
        bad.append(f"exit {outcome.code!r}, expected {' or '.join(map(str, case.codes))}")
    lines = [ln for ln in outcome.stderr.splitlines() if ln.strip()]
    if outcome.code in (2, 3) and len(lines) != 1:
        bad.append(f"{len(lines)} stderr lines: {lines[:4]}")
    if "Traceback" in outcome.stderr:
        bad.append("a traceback on stderr")
    if outcome.code == 2:
        for rel in case.outputs:
            if (d / rel).exists():
                bad.append(f"{rel} was written")
    for p in d.rglob("*"):
        if p.is_relative_to(d / "cache"):
            continue
        if ".part" in p.name or p.name.endswith(".old") or p.name == "MUJOCO_LOG.TXT":
            bad.append(f"left {p.relative_to(d)}")
    return bad
