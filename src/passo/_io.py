"""Writing outputs so that a failure leaves nothing half-written.

Every file passo writes goes to a temporary name in the same directory and is renamed into
place once complete (rename is atomic on POSIX). A whole output directory is built under a
temporary name and renamed at the end, so a failed run leaves no partial directory.
"""

from __future__ import annotations

import contextlib
import json
import os
import shutil
import tempfile
from collections.abc import Iterator
from pathlib import Path
from typing import Any

from passo.errors import OutputError


@contextlib.contextmanager
def atomic_path(path: str | os.PathLike[str]) -> Iterator[Path]:
    """Yield a temporary path beside ``path``; rename it to ``path`` only if the block succeeds.

    The temporary name keeps the suffix (some writers, e.g. octomap's ``writeBinary``, look at it).
    """
    final = Path(path)
    parent = final.parent if str(final.parent) else Path(".")
    if not parent.exists():
        raise OutputError(f"output directory does not exist: {parent}; create it first")
    fd, tmp_name = tempfile.mkstemp(prefix=f".{final.stem}.", suffix=".part" + final.suffix, dir=parent)
    os.close(fd)
    tmp = Path(tmp_name)
    try:
        yield tmp
        if tmp.exists():  # mkstemp makes 0600; give the file the usual mode (0666 less the umask)
            os.chmod(tmp, 0o666 & ~_umask())
        os.replace(tmp, final)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def write_text(path: str | os.PathLike[str], text: str) -> None:
    """Write ``text`` to ``path`` atomically."""
    with atomic_path(path) as tmp:
        tmp.write_text(text)


def write_json(path: str | os.PathLike[str], obj: Any) -> None:
    """Write ``obj`` as indented JSON to ``path`` atomically."""
    write_text(path, json.dumps(obj, indent=2, allow_nan=False) + "\n")


@contextlib.contextmanager
def atomic_dir(path: str | os.PathLike[str], *, overwrite: bool = True) -> Iterator[Path]:
    """Yield a temporary directory; it replaces ``path`` only if the block succeeds.

    Files already in ``path`` that the run does not produce are dropped (the directory is the
    output of one run). On failure the temporary directory is removed and ``path`` is untouched.
    """
    final = Path(path).resolve()
    final.parent.mkdir(parents=True, exist_ok=True)
    if final.exists() and not final.is_dir():
        raise OutputError(f"{final} exists and is not a directory; choose another output path")
    if final.exists() and not overwrite:
        raise OutputError(f"{final} exists; remove it or choose another output path")
    tmp = Path(tempfile.mkdtemp(prefix=f".{final.name}.", suffix=".part", dir=final.parent))
    try:
        yield tmp
        os.chmod(tmp, 0o777 & ~_umask())  # mkdtemp makes 0700
        if final.exists():
            old = final.with_name(f".{final.name}.old")
            shutil.rmtree(old, ignore_errors=True)
            os.replace(final, old)
            os.replace(tmp, final)
            shutil.rmtree(old, ignore_errors=True)
        else:
            os.replace(tmp, final)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
