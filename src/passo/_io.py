"""Writing outputs so that a failure leaves nothing half-written, and a command's files appear
together or not at all.

Every file passo writes goes to a temporary name in the same directory, is flushed to disk
(``fsync``) and renamed into place once complete (rename is atomic on POSIX). A whole output
directory is built under a temporary name and renamed at the end.

A command's outputs are one set (:func:`output_set`): inside it every :func:`atomic_path`
(and so :func:`write_text`, :func:`write_json`, the PNG writers) and every :func:`atomic_dir`
keeps its finished temporary and only registers it; when the command's block ends without an
error, every member is flushed and then all are renamed into place one after the other with
SIGINT and SIGTERM held off, so an interrupt never leaves part of the set. On an error (or an
interrupt before that point) every temporary is removed and no output changes.

Output paths are checked before any work (:func:`check_output_file`,
:func:`check_output_dir`): the parent folder exists and is writable, the target is not a
folder (for a file) or not a file (for a directory).
"""

from __future__ import annotations

import contextlib
import contextvars
import json
import os
import shutil
import signal
import tempfile
import threading
from collections.abc import Iterator
from pathlib import Path
from typing import Any

from passo.errors import OutputError

_SET: contextvars.ContextVar[OutputSet | None] = contextvars.ContextVar("passo_output_set", default=None)


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def _parent(path: Path) -> Path:
    return path.parent if str(path.parent) else Path(".")


@contextlib.contextmanager
def native_stderr_silenced() -> Iterator[None]:
    """File descriptor 2 sent to /dev/null while a C++ library call runs (octomap prints
    ``Tree size mismatch`` there before passo reports the same fact on its own line)."""
    try:
        import sys

        sys.stderr.flush()
        saved = os.dup(2)
    except (OSError, ValueError):  # no usable fd 2: nothing to silence
        yield
        return
    null = os.open(os.devnull, os.O_WRONLY)
    try:
        os.dup2(null, 2)
        yield
    finally:
        os.dup2(saved, 2)
        os.close(saved)
        os.close(null)


def check_output_file(path: str | os.PathLike[str], option: str = "output") -> Path:
    """``path`` as a :class:`Path` if a file can be written there: its folder exists and is
    writable, and it is not itself a folder. Raises :class:`OutputError` naming ``option``."""
    p = Path(path)
    parent = _parent(p)
    if str(path).endswith(os.sep) or p.is_dir():
        raise OutputError(f"{option} {p} is a folder; name a file (e.g. {p / ('out' + (p.suffix or '.json'))})")
    if not parent.exists():
        raise OutputError(f"{option}: the folder {parent} does not exist; create it first")
    if not parent.is_dir():
        raise OutputError(f"{option}: {parent} is not a folder")
    if not os.access(parent, os.W_OK | os.X_OK):
        raise OutputError(f"{option}: the folder {parent} is not writable; choose another place")
    return p


def check_output_dir(path: str | os.PathLike[str], option: str = "output directory") -> Path:
    """``path`` as a :class:`Path` if a directory can be published there: it is a folder or
    absent, and the nearest existing folder above it is writable."""
    p = Path(path)
    if p.exists() and not p.is_dir():
        raise OutputError(f"{option} {p} exists and is not a folder; choose another output path")
    above = p.resolve().parent
    while not above.exists():
        above = above.parent
    if not above.is_dir() or not os.access(above, os.W_OK | os.X_OK):
        raise OutputError(f"{option}: the folder {above} is not writable; choose another place")
    return p


def _fsync_file(path: Path) -> None:
    fd = os.open(path, os.O_RDONLY)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)


def _fsync_dir(path: Path) -> None:
    try:
        fd = os.open(path, os.O_RDONLY)
    except OSError:  # pragma: no cover - a platform without directory fds
        return
    try:
        os.fsync(fd)
    except OSError:  # pragma: no cover - some file systems refuse fsync on a directory
        pass
    finally:
        os.close(fd)


def _fsync_tree(path: Path) -> None:
    for root, _dirs, files in os.walk(path):
        for f in files:
            _fsync_file(Path(root) / f)
        _fsync_dir(Path(root))


class OutputSet:
    """The outputs of one command: temporaries published together by :meth:`commit`."""

    def __init__(self) -> None:
        self._files: list[tuple[Path, Path]] = []  # (temporary, final)
        self._dirs: list[tuple[Path, Path]] = []
        #: an interrupt arrived while the set was being published (it was completed first)
        self.interrupted = False

    def add_file(self, tmp: Path, final: Path) -> None:
        self._files.append((tmp, final))

    def add_dir(self, tmp: Path, final: Path) -> None:
        self._dirs.append((tmp, final))

    def staged(self, final: Path) -> Path | None:
        """Where the member that becomes ``final`` is written until the set is published."""
        want = final.resolve()
        for tmp, f in (*self._files, *self._dirs):
            if f.resolve() == want:
                return tmp
        return None

    def discard(self) -> None:
        """Remove every temporary; no output changes."""
        for tmp, _ in self._files:
            tmp.unlink(missing_ok=True)
        for tmp, _ in self._dirs:
            shutil.rmtree(tmp, ignore_errors=True)
        self._files.clear()
        self._dirs.clear()

    def commit(self) -> None:
        """Flush every member to disk, then rename all into place with interrupts held off."""
        for tmp, _ in self._files:
            _fsync_file(tmp)
        for tmp, _ in self._dirs:
            _fsync_tree(tmp)
        try:
            with _signals_held():
                for tmp, final in self._dirs:
                    _replace_dir(tmp, final)
                for tmp, final in self._files:
                    os.replace(tmp, final)
                for parent in {_parent(f) for _, f in self._files} | {_parent(f) for _, f in self._dirs}:
                    _fsync_dir(parent)
        except KeyboardInterrupt:  # held off while publishing, delivered at the end: the set is whole
            self.interrupted = True
        self._files.clear()
        self._dirs.clear()


@contextlib.contextmanager
def _signals_held() -> Iterator[None]:
    """SIGINT and SIGTERM that arrive during the block take effect only after it (main thread).

    Their Python handlers are swapped for one that notes the signal, and the noted signal is
    handed to the handler it was meant for at the end (a per-thread signal mask would not do:
    another thread may take the signal and Python would still raise in the main thread)."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    noted: list[int] = []

    def note(signum: int, frame: object) -> None:
        noted.append(signum)

    sigs = [signal.SIGINT] + ([signal.SIGTERM] if hasattr(signal, "SIGTERM") else [])
    old = {sig: signal.signal(sig, note) for sig in sigs}
    try:
        yield
    finally:
        for sig, handler in old.items():
            signal.signal(sig, handler)
        for sig in dict.fromkeys(noted):
            handler = old[sig]
            if callable(handler):
                handler(sig, None)  # Python's default SIGINT handler raises KeyboardInterrupt
            elif handler == signal.SIG_DFL:
                os.kill(os.getpid(), sig)


@contextlib.contextmanager
def output_set() -> Iterator[OutputSet]:
    """The block's :func:`atomic_path` and :func:`atomic_dir` outputs published together at its
    end (nested sets join the outermost one)."""
    outer = _SET.get()
    if outer is not None:
        yield outer
        return
    s = OutputSet()
    token: contextvars.Token[OutputSet | None] | None = _SET.set(s)
    try:
        yield s
        assert token is not None
        _SET.reset(token)
        token = None
        s.commit()
    except BaseException:
        s.discard()
        raise
    finally:
        if token is not None:
            _SET.reset(token)


def staged_path(path: str | os.PathLike[str]) -> Path:
    """Where ``path`` can be read now: its temporary while the enclosing :func:`output_set`
    has not been published yet (a command reading back what it wrote), else ``path`` itself."""
    final = Path(path)
    s = _SET.get()
    tmp = s.staged(final) if s is not None else None
    return final if tmp is None else tmp


@contextlib.contextmanager
def outside_output_set() -> Iterator[None]:
    """Outputs of the block published as each is written, not with the enclosing command's set:
    for work that is its own unit (a sweep's jobs in their scratch folders, its resumable rows)."""
    token = _SET.set(None)
    try:
        yield
    finally:
        _SET.reset(token)


@contextlib.contextmanager
def atomic_path(path: str | os.PathLike[str], *, alone: bool = False) -> Iterator[Path]:
    """Yield a temporary path beside ``path``; it becomes ``path`` only if the block succeeds
    (at the end of the enclosing :func:`output_set`, if any and not ``alone``).

    The temporary name keeps the suffix (some writers, e.g. matplotlib, look at it). The file
    is flushed to disk before the rename.
    """
    final = Path(path)
    parent = _parent(final)
    if not parent.exists():
        raise OutputError(f"output directory does not exist: {parent}; create it first")
    if final.is_dir():
        raise OutputError(f"{final} is a folder; name a file")
    fd, tmp_name = tempfile.mkstemp(prefix=f".{final.stem}.", suffix=".part" + final.suffix, dir=parent)
    os.close(fd)
    tmp = Path(tmp_name)
    group = None if alone else _SET.get()
    try:
        yield tmp
        if tmp.exists():  # mkstemp makes 0600; give the file the usual mode (0666 less the umask)
            os.chmod(tmp, 0o666 & ~_umask())
        if group is not None:
            group.add_file(tmp, final)
        else:
            _fsync_file(tmp)
            os.replace(tmp, final)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise


def write_bytes(path: str | os.PathLike[str], data: bytes, *, alone: bool = False) -> None:
    """Write ``data`` to ``path`` atomically: the free space is checked first (the size is
    known), the size on disk afterwards."""
    check_free_space(_parent(Path(path)), len(data), path)
    with atomic_path(path, alone=alone) as tmp:
        with open(tmp, "wb") as f:
            f.write(data)
            f.flush()
            os.fsync(f.fileno())
        check_size(tmp, len(data), path)


def check_free_space(folder: str | os.PathLike[str], nbytes: int, what: object) -> None:
    """Raise :class:`OutputError` when ``folder``'s file system has less than ``nbytes`` free."""
    try:
        free = shutil.disk_usage(folder).free
    except OSError:
        return  # not knowable here: the write itself will say
    if nbytes > free:
        raise OutputError(f"{what} needs {nbytes} bytes but only {free} are free on its disk (disk full); free "
                          "some space or write elsewhere")


def check_size(tmp: str | os.PathLike[str], expected: int, final: object) -> None:
    """Raise :class:`OutputError` when ``tmp`` does not hold ``expected`` bytes (a writer that
    did not report a full disk)."""
    got = os.path.getsize(tmp)
    if got != expected:
        raise OutputError(f"writing {final} stopped after {got} of {expected} bytes (disk full?); "
                          "free some space and run again")


def write_text(path: str | os.PathLike[str], text: str) -> None:
    """Write ``text`` (UTF-8) to ``path`` atomically."""
    write_bytes(path, text.encode("utf-8"))


def write_json(path: str | os.PathLike[str], obj: Any) -> None:
    """Write ``obj`` as indented JSON to ``path`` atomically."""
    write_text(path, json.dumps(obj, indent=2, allow_nan=False) + "\n")


def _replace_dir(tmp: Path, final: Path) -> None:
    os.chmod(tmp, 0o777 & ~_umask())  # mkdtemp makes 0700
    if final.exists():
        old = final.with_name(f".{final.name}.old")
        shutil.rmtree(old, ignore_errors=True)
        os.replace(final, old)
        os.replace(tmp, final)
        shutil.rmtree(old, ignore_errors=True)
    else:
        os.replace(tmp, final)


@contextlib.contextmanager
def atomic_dir(path: str | os.PathLike[str], *, overwrite: bool = True) -> Iterator[Path]:
    """Yield a temporary directory; it replaces ``path`` only if the block succeeds (at the
    end of the enclosing :func:`output_set`, if any).

    Files already in ``path`` that the run does not produce are dropped (the directory is the
    output of one run). On failure the temporary directory is removed and ``path`` is untouched.
    The files written inside it are private until the directory is published, so they are
    renamed into it at once.
    """
    final = Path(path).resolve()
    if final.exists() and not final.is_dir():
        raise OutputError(f"{final} exists and is not a directory; choose another output path")
    if final.exists() and not overwrite:
        raise OutputError(f"{final} exists; remove it or choose another output path")
    final.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=f".{final.name}.", suffix=".part", dir=final.parent))
    group = _SET.get()
    token: contextvars.Token[OutputSet | None] | None = _SET.set(None)  # files inside: renamed at once
    try:
        yield tmp
        assert token is not None
        _SET.reset(token)
        token = None
        if group is not None:
            group.add_dir(tmp, final)
        else:
            _fsync_tree(tmp)
            with _signals_held():
                _replace_dir(tmp, final)
            _fsync_dir(final.parent)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    finally:
        if token is not None:
            _SET.reset(token)
