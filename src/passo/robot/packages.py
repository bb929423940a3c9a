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


def on_disk(path: Path) -> Path | None:
    """``path`` if it is a file, else the one file in its folder whose name differs only in
    upper/lower case (``pelvis.STL`` for ``pelvis.stl``: URDFs made on Windows or macOS), else ``None``."""
    if path.is_file():
        return path
    folder = path.parent
    if not folder.is_dir():
        return None
    want = path.name.casefold()
    found = [c for c in folder.iterdir() if c.name.casefold() == want and c.is_file()]
    return found[0] if len(found) == 1 else None


def resolve_uri(uri: str, urdf_dir: Path, roots: Sequence[Path], *, what: str = "mesh",
                case_fixed: list[tuple[str, Path]] | None = None) -> Path:
    """The absolute path of a mesh ``uri`` (``package://``, ``file://``, absolute or relative).

    A relative path (``meshes/pelvis.stl``, ``file:meshes/pelvis.stl``) is relative to
    ``urdf_dir``, the folder of the URDF. A file whose name on disk differs from the URI only
    in upper/lower case is taken (as on the case-insensitive file systems the URDF was made
    on); ``case_fixed`` then receives ``(uri, path on disk)``.

    Raises:
        PackageNotFound: the package is on no search path.
        FileMissing: the file does not exist (the message lists the paths tried).
    """
    uri = uri.strip()

    def found(cand: Path) -> Path | None:
        hit = on_disk(cand)
        if hit is not None and hit.name != cand.name and case_fixed is not None:
            case_fixed.append((uri, hit.resolve()))
        return None if hit is None else hit.resolve()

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
                    hit = found(cand)
                    if hit is not None:
                        return hit
        if not found_pkg:
            raise PackageNotFound(name, [str(r) for r in roots])
        raise FileMissing(uri, what=what, searched=tried)
    if uri.startswith("file:"):
        parsed = urlparse(uri)
        # file:///abs/a.stl; file://localhost/abs/a.stl; file://meshes/a.stl and file:meshes/a.stl
        # (relative, as some exporters write them)
        host = parsed.netloc if parsed.netloc not in ("", "localhost") else ""
        text = unquote(host + parsed.path) if host else unquote(parsed.path)
        path = Path(text)
    else:
        path = Path(uri)
    if not path.is_absolute():
        path = urdf_dir / path
    hit = found(path)
    if hit is None:
        raise FileMissing(uri, what=what, searched=[path])
    return hit
