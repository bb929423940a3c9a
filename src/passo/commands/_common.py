"""Options shared by many subcommands (world, robot, seed, package paths, output)."""

from __future__ import annotations

import argparse
import math
from pathlib import Path
from typing import Any

from passo.errors import InvalidArgument
from passo.validate import NON_NEGATIVE_INT, POSITIVE, POSITIVE_INT, Range, cli_type

__all__ = ["NON_NEGATIVE_INT", "POSITIVE", "POSITIVE_INT", "Range", "cli_type"]


def add_seed(p: argparse.ArgumentParser) -> None:
    """``--seed N``: the seed of the run's ``numpy.random.Generator``."""
    p.add_argument("--seed", type=cli_type(NON_NEGATIVE_INT, "--seed"), default=0,
                   help="random seed, an integer ≥ 0 (default 0); same seed, same result")


def add_package_path(p: argparse.ArgumentParser) -> None:
    """``--package-path DIR`` (repeatable): where ``package://NAME/`` URIs are looked up."""
    p.add_argument(
        "--package-path", action="append", default=[], metavar="DIR",
        help="folder holding ROS packages for package:// URIs (repeatable; also ROS_PACKAGE_PATH)",
    )


def add_world(p: argparse.ArgumentParser, required: bool = True) -> None:
    """``--world W``: a mesh, an OctoMap .bt, a Gazebo SDF file or model folder, or a built-in world."""
    p.add_argument("--world", required=required, metavar="W",
                   help="mesh (.obj .stl .ply .off .dae), OctoMap .bt, Gazebo .sdf/.world file or model "
                   "folder, or built-in world name")
    add_sdf_options(p)


def add_sdf_options(p: argparse.ArgumentParser) -> None:
    """``--model-path DIR`` (repeatable) and ``--geometry collision|visual``: for SDF worlds."""
    p.add_argument("--model-path", action="append", default=[], metavar="DIR",
                   help="folder holding Gazebo models for model:// URIs (repeatable; also "
                   "GZ_SIM_RESOURCE_PATH, GAZEBO_MODEL_PATH, SDF_PATH)")
    p.add_argument("--geometry", choices=("collision", "visual"), default=None,
                   help="SDF shapes to map: collision (default) or visual")


def sdf_options(args: argparse.Namespace) -> dict[str, Any]:
    """The ``load_world`` keywords of ``--model-path`` / ``--geometry``, only those given."""
    out: dict[str, Any] = {}
    if getattr(args, "model_path", None):
        out["model_path"] = [str(Path(p).resolve()) for p in args.model_path]
    if getattr(args, "geometry", None):
        out["geometry"] = args.geometry
    return out


def add_robot(p: argparse.ArgumentParser, required: bool = True) -> None:
    """``--robot R``: a URDF/xacro file or a built-in robot name."""
    p.add_argument("--robot", required=required, metavar="R",
                   help="URDF or xacro file, or built-in robot name")


def parse_floats(text: str, n: int | None, what: str) -> list[float]:
    """Parse ``"1.0,2,3"`` into floats; ``n`` values exactly when given; NaN/inf rejected."""
    try:
        values = [float(t) for t in text.split(",") if t.strip() != ""]
    except ValueError as e:
        raise InvalidArgument(f"{what} must be comma-separated numbers, got {text!r}") from e
    if n is not None and len(values) != n:
        raise InvalidArgument(f"{what} needs {n} comma-separated numbers, got {len(values)} in {text!r}")
    if not all(math.isfinite(v) for v in values):
        raise InvalidArgument(f"{what} must be finite numbers, got {text!r}")
    return values


def parse_pose2d(text: str, what: str = "pose") -> tuple[float, float, float]:
    """Parse ``x,y,yaw`` [m, m, rad]."""
    x, y, yaw = parse_floats(text, 3, f"{what} (x,y,yaw)")
    return x, y, yaw


def output_file(path: str | None, option: str, suffixes: tuple[str, ...] = ()) -> Path | None:
    """``path`` checked before any work: the suffix is one of ``suffixes`` (if given), the
    folder exists and is writable, the target is not a folder (:func:`passo._io.check_output_file`)."""
    if path is None:
        return None
    from passo._io import check_output_file

    if suffixes and not str(path).lower().endswith(suffixes):
        raise InvalidArgument(f"{option} must name a {' or '.join(suffixes)} file, got {str(path)!r}")
    return check_output_file(path, option)

