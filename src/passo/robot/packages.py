"""Resolving ``package://NAME/...`` and relative mesh URIs to files on disk.

A ROS package is a folder named after it. ``package://NAME/rest`` is looked up, in order, in
the explicit package paths (``--package-path DIR``: either a folder that holds ``NAME/`` or
the folder ``NAME`` itself), the ``ROS_PACKAGE_PATH`` variable's folders (same rule), and the
folders above the URDF (the first ancestor called ``NAME``, or an ancestor holding ``NAME/``).
Written by hand because there is no ROS here to ask (``rospack``/``ament_index``).
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from pathlib import Path
from urllib.parse import unquote, urlparse

from passo.errors import FileMissing, PackageNotFound, URDFError


def package_search_roots(urdf_dir: Path, package_paths: Sequence[str | os.PathLike[str]] = ()) -> list[Path]:
    """The folders searched for packages, in order: explicit, ``ROS_PACKAGE_PATH``, above the URDF."""
    roots = [Path(p).expanduser().resolve() for p in package_paths]
    env = os.environ.get("ROS_PACKAGE_PATH", "")
    roots += [Path(p).expanduser().resolve() for p in env.split(os.pathsep) if p.strip()]
    here = urdf_dir.resolve()
    roots += [here, *here.parents]
    seen: set[Path] = set()
    out = []
    for r in roots:
        if r not in seen:
            seen.add(r)
            out.append(r)
    return out


def find_package(name: str, roots: Sequence[Path]) -> Path:
    """The folder of package ``name`` among ``roots``; raises :class:`PackageNotFound`."""
    for root in roots:
        if root.name == name and root.is_dir():
            return root
        cand = root / name
        if cand.is_dir():
            return cand
    raise PackageNotFound(name, [str(r) for r in roots])


def resolve_uri(uri: str, urdf_dir: Path, roots: Sequence[Path], *, what: str = "mesh") -> Path:
    """The absolute path of a mesh ``uri`` (``package://``, ``file://``, absolute or relative).

    Raises:
        PackageNotFound: the package is on no search path.
        FileMissing: the file does not exist (the message lists the paths tried).
    """
    uri = uri.strip()
    if uri.startswith("package://"):
        rest = uri[len("package://"):].lstrip("/")  # some files write package:///NAME/...
        name, _, sub = rest.partition("/")
        if not name or not sub:
            raise URDFError(f"malformed package URI {uri!r}; expected package://NAME/path/to/file")
        tried = []
        found_pkg = False
        for root in roots:
            for pkg in ([root] if root.name == name else []) + [root / name]:
                if pkg.is_dir():
                    found_pkg = True
                    cand = pkg / sub
                    tried.append(cand)
                    if cand.is_file():
                        return cand.resolve()
        if not found_pkg:
            raise PackageNotFound(name, [str(r) for r in roots])
        raise FileMissing(uri, what=what, searched=tried)
    if uri.startswith("file://"):
        path = Path(unquote(urlparse(uri).path))
    else:
        path = Path(uri)
    if not path.is_absolute():
        path = urdf_dir / path
    if not path.is_file():
        raise FileMissing(uri, what=what, searched=[path])
    return path.resolve()
