"""Expanding xacro files with the PyPI ``xacro`` package, without a ROS install.

``$(find NAME)`` resolves through passo's package search (:mod:`passo.robot.packages`); a
missing argument or any other xacro failure becomes a :class:`~passo.errors.URDFError` that
says which file and what to give. The expansion is kept in a file named by its content's hash
in the user's private cache folder (:func:`expanded_file`), because the rest of passo (MuJoCo,
the viewer, ``summary.json``) wants a URDF file.
"""

from __future__ import annotations

import contextlib
import hashlib
import os
import tempfile
from collections.abc import Iterator, Mapping, Sequence
from pathlib import Path

from passo._cache import cache_dir, discarded, private_dir
from passo._io import write_bytes
from passo.errors import PackageNotFound, URDFError
from passo.robot.packages import find_package


@contextlib.contextmanager
def _xacro_find(roots: Sequence[Path]) -> Iterator[None]:
    """Make xacro's ``$(find NAME)`` use passo's package search instead of a ROS install."""
    from xacro import substitution_args as sa

    def find(pkg: str) -> str:
        return str(find_package(pkg, roots))

    saved = sa._eval_find, sa._eval_dict.get("find")
    sa._eval_find = find
    sa._eval_dict["find"] = find
    try:
        yield
    finally:
        sa._eval_find = saved[0]
        sa._eval_dict["find"] = saved[1]


def expand_xacro(path: Path, args: Mapping[str, str] | None = None, roots: Sequence[Path] = ()) -> str:
    """The URDF text of a xacro file (PyPI ``xacro``); a missing argument is a :class:`URDFError`.

    ``$(find NAME)`` resolves through ``roots`` (the package search of :mod:`passo.robot.packages`).
    """
    import xacro

    try:
        with _xacro_find(roots):
            doc = xacro.process_file(str(path), mappings=dict(args or {}))
    except PackageNotFound:
        raise
    except Exception as e:  # xacro raises XacroException, RuntimeError, ExpatError…
        cause = e.__cause__ or e.__context__
        if isinstance(cause, PackageNotFound):
            raise cause from e
        msg = " ".join(str(e).split())
        raise URDFError(
            f"xacro could not expand {path}: {msg}; give every xacro:arg a value "
            "(--xacro-arg NAME:=VALUE, or xacro_args={NAME: VALUE} in Python) or a default"
        ) from e
    return str(doc.toprettyxml(indent="  "))


def expanded_file(source: Path, text: str) -> Path:
    """Where the expanded xacro is kept: a file named by the SHA-256 of its content in the
    per-user cache folder (``xacro`` under :func:`passo._cache.cache_root`; with the cache off,
    a private folder of the user's in the temporary directory), made with mode 0700 and owner
    checked. A file found there is used only when its content is exactly ``text``; otherwise
    it is replaced (and the replacement reported in one line)."""
    data = text.encode()
    digest = hashlib.sha256(data).hexdigest()[:24]
    folder = cache_dir("xacro")
    if folder is None:
        uid = os.getuid() if hasattr(os, "getuid") else 0
        folder = private_dir(Path(tempfile.gettempdir()) / f"passo-xacro-{uid}")
    if folder is None:
        folder = Path(tempfile.mkdtemp(prefix="passo-xacro-"))  # private to this process
    out = folder / f"{source.stem.removesuffix('.urdf')}-{digest}.urdf"
    if out.is_file():
        try:
            same = out.read_bytes() == data
        except OSError:
            same = False
        if same:
            return out
        discarded(out, "its content is not the expansion its name says")
    write_bytes(out, data, alone=True)  # a cache entry, not one of the command's outputs
    return out
