"""Progress for long work: a bar on a terminal, a line per stage otherwise.

All passo code reports progress through :func:`progress` and :func:`stage`, so the CLI and
library users can silence it in one place (``PASSO_QUIET=1`` or :func:`set_quiet`).
"""

from __future__ import annotations

import contextlib
import os
import sys
import time
from collections.abc import Iterable, Iterator
from typing import TypeVar

from tqdm import tqdm

T = TypeVar("T")
_quiet = os.environ.get("PASSO_QUIET", "") not in ("", "0")


def set_quiet(quiet: bool) -> None:
    """Silence (or restore) all progress output."""
    global _quiet
    _quiet = quiet


def is_quiet() -> bool:
    """Whether progress output is silenced."""
    return _quiet


def progress(iterable: Iterable[T], *, desc: str, total: int | None = None, unit: str = "it") -> Iterator[T]:
    """Iterate with a progress bar on stderr (nothing when quiet)."""
    if _quiet:
        yield from iterable
        return
    yield from tqdm(iterable, desc=desc, total=total, unit=unit, file=sys.stderr, leave=False,
                    dynamic_ncols=True, mininterval=0.25)


@contextlib.contextmanager
def stage(name: str) -> Iterator[None]:
    """Print ``name … done in 1.23 s`` around a stage of work (to stderr)."""
    t0 = time.perf_counter()
    if not _quiet:
        print(f"{name} …", file=sys.stderr, flush=True)
    yield
    if not _quiet:
        print(f"{name}: done in {time.perf_counter() - t0:.2f} s", file=sys.stderr, flush=True)


def note(message: str) -> None:
    """Print one ``passo: note: …`` line to stderr (nothing when quiet): something the user
    should know about an input that was accepted anyway."""
    if not _quiet:
        print(f"passo: note: {message}", file=sys.stderr, flush=True)
