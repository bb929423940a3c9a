"""Foreign libraries' console noise, captured and summarised in one line.

urdfdom (under pinocchio), assimp, eigen, octomap and MuJoCo write to the process's stdout and
stderr from C or C++, below Python's ``sys.stderr``: hundreds of lines for one URDF quirk.
:func:`captured_output` redirects the file descriptors 1 and 2 themselves (``os.dup2``) to a
temporary file around a call, and Python's own ``warnings`` with them; :meth:`Captured.summary`
says what was printed in one line (how many lines, the distinct messages, the first ones).
"""

from __future__ import annotations

import contextlib
import os
import re
import sys
import tempfile
import warnings
from collections.abc import Iterator
from dataclasses import dataclass, field

# urdfdom's console_bridge writes "Error:   message" and then "at line N in file.cpp"
_LOCATION = re.compile(r"^\s*at line \d+ in \S+\s*$")
_PREFIX = re.compile(r"^\s*(error|warning|warn|info|debug)\s*[:\]]\s*", re.IGNORECASE)


@dataclass
class Captured:
    """What the libraries printed during a :func:`captured_output` block."""

    lines: list[str] = field(default_factory=list)

    def messages(self) -> list[str]:
        """The distinct messages, in order of first appearance (source locations left out)."""
        seen: dict[str, None] = {}
        for line in self.lines:
            if not line.strip() or _LOCATION.match(line):
                continue
            seen.setdefault(_PREFIX.sub("", line).strip(), None)
        return list(seen)

    def summary(self, who: str, *, shown: int = 2) -> str | None:
        """One line saying what ``who`` printed, or ``None`` when it printed nothing."""
        msgs = self.messages()
        if not msgs:
            return None
        first = "; ".join(repr(m[:120]) for m in msgs[:shown])
        more = f" and {len(msgs) - shown} other(s)" if len(msgs) > shown else ""
        return (f"{who} printed {len(self.lines)} console line(s), {len(msgs)} distinct "
                f"message(s): {first}{more}")


@contextlib.contextmanager
def captured_output() -> Iterator[Captured]:
    """Capture what is written to fds 1 and 2 (C, C++ and Python) and Python warnings.

    The block's output goes to a temporary file instead of the console; on exit the console is
    restored and the lines are in the yielded :class:`Captured`. Not for long work: the whole
    process's output (other threads' too) is redirected while the block runs.
    """
    out = Captured()
    for stream in (sys.stdout, sys.stderr):
        with contextlib.suppress(Exception):
            stream.flush()
    saved: list[tuple[int, int]] = []
    with tempfile.TemporaryFile(mode="w+b") as tmp, warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            for fd in (1, 2):
                try:
                    saved.append((fd, os.dup(fd)))
                except OSError:
                    continue  # no such descriptor (a daemon without a console)
                os.dup2(tmp.fileno(), fd)
            yield out
        finally:
            for stream in (sys.stdout, sys.stderr):
                with contextlib.suppress(Exception):
                    stream.flush()
            for fd, copy in saved:
                os.dup2(copy, fd)
                os.close(copy)
            tmp.seek(0)
            out.lines = tmp.read().decode(errors="replace").splitlines()
            out.lines += [f"{w.category.__name__}: {w.message}" for w in caught]
