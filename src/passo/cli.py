"""The ``passo`` command: parse, call the API, print.

Subcommands live in :mod:`passo.commands`, one module per command (or family), each with a
``register(subparsers)`` function that adds its parser and sets ``func`` to a callable taking
the parsed ``argparse.Namespace`` and returning an exit status. This module only finds them,
runs the chosen one and turns a :class:`~passo.errors.PassoError` into one line on stderr and
exit status 2 (no traceback).
"""

from __future__ import annotations

import argparse
import importlib
import pkgutil
import sys
from collections.abc import Sequence

from passo import __version__
from passo.errors import PassoError


def build_parser() -> argparse.ArgumentParser:
    """The whole argument parser, with every subcommand found in :mod:`passo.commands`."""
    import passo.commands as commands

    parser = argparse.ArgumentParser(
        prog="passo",
        description="Humanoid motion planning: world octree, footsteps, walking, limb planning, "
        "physics, viewer.",
    )
    parser.add_argument("--version", action="version", version=f"passo {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    sub.required = True
    for info in sorted(pkgutil.iter_modules(commands.__path__), key=lambda m: m.name):
        if info.name.startswith("_"):
            continue
        module = importlib.import_module(f"passo.commands.{info.name}")
        register = getattr(module, "register", None)
        if register is not None:
            register(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``passo`` console script; returns the exit status."""
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        status = args.func(args)
    except PassoError as e:
        msg = " ".join(str(e).split())
        print(f"passo {args.command}: error: {msg}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"passo {args.command}: interrupted", file=sys.stderr)
        return 130
    return int(status or 0)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
