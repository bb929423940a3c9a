"""passo's on-disk caches: one per-user directory that only its owner can write, entries that
carry a checksum of their content, and one line on stderr when an entry had to be discarded.

The root is ``$PASSO_CACHE_DIR`` if set (empty: no cache at all), else ``$XDG_CACHE_HOME/passo``
or ``~/.cache/passo``. Every folder under it is created with mode 0700 and, when it already
exists, must belong to the user and be writable by nobody else; otherwise the cache is not
used (one line says why) — a folder someone else can write could hold entries made to give
wrong answers. An entry is keyed by a hash of its inputs and carries a SHA-256 of its bytes
(:func:`seal` / :func:`unseal`); whoever reads it still validates what it holds (shapes, index
ranges, finiteness) and rebuilds it on any doubt (:func:`discarded`).
"""

from __future__ import annotations

import hashlib
import os
import stat
import sys
from pathlib import Path

#: The first bytes of a sealed entry; then the 64 hex digits of the SHA-256 of the rest.
MAGIC = b"passo-cache-1\n"

_reported: set[str] = set()


def cache_root() -> Path | None:
    """The cache's root folder (not created here), or ``None`` when caching is off."""
    env = os.environ.get("PASSO_CACHE_DIR")
    if env is not None:
        return Path(env) if env else None
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "passo"


def note(message: str) -> None:
    """One line on stderr about the cache (each message once per process)."""
    if message not in _reported:
        _reported.add(message)
        print(f"passo: cache: {message}", file=sys.stderr)


def private_dir(path: str | os.PathLike[str]) -> Path | None:
    """``path`` created (with its parents) as a folder of mode 0700; ``None`` (and one line
    on stderr) when it exists but is not a folder, belongs to another user, or others can
    write it — or cannot be created."""
    d = Path(path)
    try:
        d.mkdir(mode=0o700, parents=True, exist_ok=True)
        st = d.lstat()
    except OSError as e:
        note(f"{d} cannot be used ({e.strerror or e}); working without the cache")
        return None
    if not stat.S_ISDIR(st.st_mode):
        note(f"{d} is not a folder; working without the cache")
        return None
    if hasattr(os, "getuid") and st.st_uid != os.getuid():
        note(f"{d} belongs to another user (uid {st.st_uid}); working without the cache")
        return None
    if st.st_mode & (stat.S_IWGRP | stat.S_IWOTH):
        note(f"{d} is writable by other users (mode {stat.S_IMODE(st.st_mode):o}); working "
             "without the cache (chmod 700 it to use it)")
        return None
    return d


def cache_dir(name: str, root: str | os.PathLike[str] | None = None) -> Path | None:
    """The private folder ``<root>/<name>`` (root: :func:`cache_root`), or ``None``."""
    base = Path(root) if root is not None else cache_root()
    if base is None:
        return None
    if private_dir(base) is None:
        return None
    return private_dir(base / name)


def seal(payload: bytes) -> bytes:
    """``payload`` with the header that lets :func:`unseal` tell it intact."""
    return MAGIC + hashlib.sha256(payload).hexdigest().encode() + b"\n" + payload


def unseal(data: bytes) -> bytes | None:
    """The payload of a sealed entry, or ``None`` when the header or the checksum is wrong."""
    head = len(MAGIC) + 65
    if len(data) < head or not data.startswith(MAGIC):
        return None
    digest, payload = data[len(MAGIC):head - 1], data[head:]
    if hashlib.sha256(payload).hexdigest().encode() != digest:
        return None
    return payload


def discarded(path: str | os.PathLike[str], why: str) -> None:
    """Remove a cache entry found wrong and say so in one line (it is rebuilt)."""
    try:
        Path(path).unlink(missing_ok=True)
    except OSError:
        pass
    note(f"discarded {path} ({why}); rebuilt")
