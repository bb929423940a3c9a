"""Where Gazebo looks for models: ``model://NAME/…`` URIs, model folders and their SDF file.

A ``model://NAME/rest`` URI names the folder ``NAME`` inside one of the search folders, in this
order: the ``--model-path DIR`` folders (``model_path=`` in the API, the scenario's
``[world] model_path``), then the folders of the environment variables ``GZ_SIM_RESOURCE_PATH``,
``IGN_GAZEBO_RESOURCE_PATH``, ``GAZEBO_MODEL_PATH`` and ``SDF_PATH`` (``:``-separated, as
Gazebo and sdformat read them), then the folder holding the file being read and the folder
above it (so a model folder given on the command line finds its own ``model://`` meshes, and a
world file finds the models beside it). The first folder that has ``NAME`` wins.

A model folder holds ``model.config`` (whose ``<sdf version="…">FILE</sdf>`` entries name the
SDF file of each version; the newest version passo reads is taken) and that file, by default
``model.sdf``.
"""

from __future__ import annotations

import os
import xml.etree.ElementTree as ET
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from urllib.parse import unquote, urlparse

from passo.errors import FileMissing, InvalidArgument, SdfError

#: Environment variables whose ``:``-separated folders hold Gazebo models, in search order.
MODEL_PATH_VARIABLES = ("GZ_SIM_RESOURCE_PATH", "IGN_GAZEBO_RESOURCE_PATH", "GAZEBO_MODEL_PATH", "SDF_PATH")
SDF_SUFFIXES = (".sdf", ".world")


@dataclass(frozen=True)
class ModelPaths:
    """The folders ``model://`` URIs are looked up in.

    Attributes:
        explicit: ``--model-path`` folders, searched first.
        environment: ``(variable, folder)`` pairs from :data:`MODEL_PATH_VARIABLES`.
    """

    explicit: tuple[Path, ...] = ()
    environment: tuple[tuple[str, Path], ...] = field(default_factory=tuple)

    @classmethod
    def from_options(cls, model_path: str | os.PathLike[str] | Sequence[str | os.PathLike[str]] | None = None,
                     env: Mapping[str, str] | None = None) -> ModelPaths:
        """The explicit folders (missing ones are an error) and those of the environment."""
        if model_path is None:
            given: list[str | os.PathLike[str]] = []
        elif isinstance(model_path, (str, os.PathLike)):
            given = [model_path]
        else:
            given = list(model_path)
        explicit = []
        for p in given:
            d = Path(p).expanduser()
            if not d.is_dir():
                raise InvalidArgument(f"--model-path {p} is not a folder; give a folder that holds Gazebo "
                                      "model folders")
            explicit.append(d.resolve())
        environ = os.environ if env is None else env
        pairs = []
        for var in MODEL_PATH_VARIABLES:
            for part in environ.get(var, "").split(os.pathsep):
                if part.strip():
                    pairs.append((var, Path(part).expanduser()))
        return cls(tuple(explicit), tuple(pairs))

    def folders(self, here: Path) -> list[tuple[str, Path]]:
        """``(where it came from, folder)`` in search order, for a file in folder ``here``."""
        out = [("--model-path", d) for d in self.explicit] + list(self.environment)
        out += [("the file's folder", here), ("the folder above it", here.parent)]
        return out

    def find_model(self, name: str, here: Path) -> Path:
        """The folder of model ``name``.

        Raises:
            SdfError: No search folder has it; the message lists every folder searched.
        """
        searched = []
        for origin, d in self.folders(here):
            cand = d / name
            if cand.is_dir() or cand.is_file():
                return cand
            searched.append(f"{d} ({origin})")
        raise SdfError(f"model://{name} not found; searched: " + ", ".join(searched)
                       + "; add the folder holding it with --model-path DIR or GZ_SIM_RESOURCE_PATH")


def resolve_uri(uri: str, here: Path, paths: ModelPaths, what: str) -> Path:
    """The file or folder a ``model://``, ``file://``, absolute or relative URI names.

    Args:
        uri: The URI text.
        here: The folder of the SDF file it appears in (relative URIs start there).
        paths: The model search folders.
        what: What is being looked up, for messages (``"mesh"``, ``"include"``).

    Raises:
        SdfError: An online URI (Fuel), or a ``model://`` name on no search folder.
        FileMissing: The resolved path does not exist.
    """
    text = uri.strip()
    parsed = urlparse(text)
    if parsed.scheme in ("http", "https"):
        raise SdfError(f"{what} URI {text} is online (Gazebo Fuel); passo does not download: fetch the model "
                       "and pass its parent folder with --model-path DIR")
    if parsed.scheme == "model":
        name = parsed.netloc or parsed.path.lstrip("/").split("/", 1)[0]
        rest = parsed.path.lstrip("/") if parsed.netloc else parsed.path.lstrip("/").partition("/")[2]
        base = paths.find_model(unquote(name), here)
        target = base / unquote(rest) if rest else base
    elif parsed.scheme == "file":
        target = Path(unquote(parsed.path))
    elif parsed.scheme in ("", ) or len(parsed.scheme) == 1:  # a plain path (or a drive letter)
        p = Path(text).expanduser()
        target = p if p.is_absolute() else here / p
    else:
        raise SdfError(f"{what} URI {text} has scheme {parsed.scheme}://, which passo does not resolve; "
                       "use model://, file:// or a path")
    if not target.exists():
        raise FileMissing(target, f"{what} ({text})")
    return target


def model_sdf_file(folder: Path, supported: Sequence[tuple[int, int]]) -> Path:
    """The SDF file of a model folder: the newest supported version in ``model.config``.

    Falls back to ``model.sdf`` when there is no ``model.config`` or it names no file.

    Raises:
        SdfError: A broken ``model.config``, or no SDF file in the folder.
    """
    config = folder / "model.config"
    best: tuple[tuple[int, int], str] | None = None
    if config.is_file():
        try:
            root = ET.parse(config).getroot()
        except ET.ParseError as e:
            raise SdfError(f"{config} is not valid XML (line {e.position[0]}): {e}; fix model.config") from e
        for el in root.iter("sdf"):
            ver = _version_tuple(el.get("version", ""))
            name = (el.text or "").strip()
            if name and ver is not None and ver in supported and (best is None or ver > best[0]):
                best = (ver, name)
    if best is not None and (folder / best[1]).is_file():
        return folder / best[1]
    if (folder / "model.sdf").is_file():
        return folder / "model.sdf"
    sdfs = sorted(p for p in folder.iterdir() if p.suffix.lower() in SDF_SUFFIXES)
    if len(sdfs) == 1:
        return sdfs[0]
    raise SdfError(f"model folder {folder} has no model.sdf (nor a model.config naming an SDF file); "
                   "give the .sdf file itself")


def _version_tuple(text: str) -> tuple[int, int] | None:
    parts = text.strip().split(".")
    if len(parts) != 2 or not all(p.isdigit() for p in parts):
        return None
    return int(parts[0]), int(parts[1])


def is_sdf_source(path: Path) -> bool:
    """Whether ``path`` is an SDF file (``.sdf``/``.world``) or a folder holding a Gazebo model."""
    if path.is_dir():
        return (path / "model.config").is_file() or (path / "model.sdf").is_file()
    return path.suffix.lower() in SDF_SUFFIXES
