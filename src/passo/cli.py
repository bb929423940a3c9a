"""The ``passo`` command: parse, call the API, print.

Subcommands live in :mod:`passo.commands`, one module per command (or family), each with a
``register(subparsers)`` function that adds its parser and sets ``func`` to a callable taking
the parsed ``argparse.Namespace`` and returning an exit status. This module finds them, runs
the chosen one inside one :func:`passo._io.output_set` (its files are published together, or
none is) and guards it: whatever reaches here becomes one line on stderr naming the command.

Exit codes (README, ``passo --help``):

- 0: done, every check passed;
- 1: ran, but no acceptable result (no plan, a check failed; the files say why);
- 2: bad input — a :class:`~passo.errors.PassoError`, a bad option, a file that cannot be
  read or written (the path and the system's reason), not enough memory (the size); nothing
  is written;
- 3: internal error — a bug: the line says where the full traceback was written
  (``--debug`` or ``PASSO_DEBUG=1`` prints it too); nothing is written;
- 130: interrupted (Ctrl-C); nothing is written.
"""

from __future__ import annotations

import argparse
import contextlib
import datetime
import errno
import importlib
import os
import pkgutil
import re
import signal
import sys
import tempfile
import traceback
from collections.abc import Iterator, Sequence
from pathlib import Path
from typing import Any, NoReturn

from passo import __version__
from passo.errors import PassoError

EXIT_OK, EXIT_FAILED, EXIT_INPUT, EXIT_INTERNAL, EXIT_INTERRUPTED = 0, 1, 2, 3, 130

EXIT_CODES = """exit status: 0 done and every check passed; 1 ran but no acceptable result (no plan,
a check failed; the files written say why); 2 bad input (one line on stderr, nothing written);
3 internal error (one line saying where the traceback was written; --debug or PASSO_DEBUG=1
prints it); 130 interrupted. Outputs are published together or not at all."""

#: A value that looks like a negative number or a list of them: ``-0.3,0,0``, ``-1e-3``.
_NEGATIVE = re.compile(r"^-(\d|\.\d)[\d.,eE+\-\s]*$")


class _Parser(argparse.ArgumentParser):
    """argparse that reports a usage error on one line (and exit 2) instead of usage + error."""

    def error(self, message: str) -> NoReturn:
        msg = " ".join(message.split())
        self.exit(EXIT_INPUT, f"{self.prog}: error: {msg}; see {self.prog} --help\n")


def build_parser() -> argparse.ArgumentParser:
    """The whole argument parser, with every subcommand found in :mod:`passo.commands`."""
    import passo.commands as commands

    parser = _Parser(
        prog="passo",
        description="Humanoid motion planning: world octree, footsteps, walking, limb planning, "
        "physics, viewer.",
        epilog=EXIT_CODES,
    )
    parser.add_argument("--version", action="version", version=f"passo {__version__}")
    parser.add_argument("--debug", action="store_true",
                        help="print the full traceback of an internal error (also PASSO_DEBUG=1)")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    sub.required = True
    for info in sorted(pkgutil.iter_modules(commands.__path__), key=lambda m: m.name):
        if info.name.startswith("_"):
            continue
        module = importlib.import_module(f"passo.commands.{info.name}")
        register = getattr(module, "register", None)
        if register is not None:
            register(sub)
    for p in sub.choices.values():
        if p.epilog is None:
            p.epilog = EXIT_CODES
        p.add_argument("--debug", action="store_true", default=argparse.SUPPRESS,
                       help="print the full traceback of an internal error (also PASSO_DEBUG=1)")
    return parser


def _value_options(parser: argparse.ArgumentParser) -> set[str]:
    """Every option string (of the parser and its subcommands) that takes exactly one value."""
    out: set[str] = set()
    stack = [parser]
    while stack:
        p = stack.pop()
        for a in p._actions:
            if isinstance(a, argparse._SubParsersAction):
                stack.extend(a.choices.values())
            elif a.option_strings and a.nargs is None:
                out.update(a.option_strings)
    return out


def join_negative_values(parser: argparse.ArgumentParser, argv: Sequence[str]) -> list[str]:
    """``--start -0.3,0,0`` → ``--start=-0.3,0,0``: an option's value that starts with a minus
    (argparse would take it for an option)."""
    takes = _value_options(parser)
    out: list[str] = []
    for tok in argv:
        if out and _NEGATIVE.match(tok) and out[-1] in takes:
            out[-1] = f"{out[-1]}={tok}"
        else:
            out.append(tok)
    return out


def _debug_wanted(argv: Sequence[str]) -> bool:
    return "--debug" in argv or os.environ.get("PASSO_DEBUG", "") not in ("", "0")


def _traceback_file(command: str, text: str) -> str:
    """Write ``text`` to a new file in the user's cache folder (else the temporary folder)."""
    from passo._cache import cache_dir

    folder = cache_dir("crash") or Path(tempfile.gettempdir())
    stamp = datetime.datetime.now().strftime("%Y%m%d-%H%M%S")
    try:
        fd, name = tempfile.mkstemp(prefix=f"passo-{command}-{stamp}-", suffix=".txt", dir=folder)
        with os.fdopen(fd, "w") as f:
            f.write(text)
        return name
    except OSError:
        return "nowhere (the cache and temporary folders are not writable)"


def describe_os_error(e: OSError) -> str:
    """``/path: Permission denied (EACCES)`` — the path(s), the system's meaning, the code."""
    code = errno.errorcode.get(e.errno or -1, "")
    meaning = e.strerror or os.strerror(e.errno) if e.errno else str(e)
    paths = [p for p in (e.filename, e.filename2) if p is not None]
    where = " → ".join(os.fsdecode(p) if isinstance(p, (bytes, os.PathLike)) else str(p) for p in paths)
    text = f"{where}: {meaning}" if where else str(meaning)
    return text + (f" ({code})" if code else "")


_OS_HINTS = {
    errno.ENOSPC: "free some disk space or write elsewhere",
    errno.EDQUOT: "free some disk space or write elsewhere",
    errno.EACCES: "check the permissions or choose another path",
    errno.EPERM: "check the permissions or choose another path",
    errno.EROFS: "the file system is read-only; write elsewhere",
    errno.ENOENT: "check the path",
    errno.EISDIR: "name a file, not a folder",
    errno.ENOTDIR: "a part of the path is a file, not a folder",
    errno.ENAMETOOLONG: "use a shorter path",
    errno.EMFILE: "too many open files; raise the limit (ulimit -n)",
}


def _one_line(text: str) -> str:
    return " ".join(str(text).split())


def run_guarded(args: argparse.Namespace, argv: Sequence[str], *, program: bool = False) -> int:
    """Run the chosen command inside one output set; every exception becomes one stderr line.

    ``program``: this is the process's own run (``passo …``): once the command's work is done,
    Ctrl-C no longer cancels it — its complete set of outputs is being published."""
    from passo._io import output_set

    cmd = f"passo {args.command}"
    if args.command in SIMULATING:
        _route_mujoco_warnings()
    try:
        with output_set():
            status = args.func(args)
            if program:  # the work is done; the outputs are whole and about to be published
                signal.signal(signal.SIGINT, signal.SIG_IGN)
        return int(status or 0)
    except PassoError as e:
        print(f"{cmd}: error: {_one_line(str(e))}", file=sys.stderr)
        return EXIT_INPUT
    except KeyboardInterrupt:
        print(f"{cmd}: interrupted; nothing was written", file=sys.stderr)
        return EXIT_INTERRUPTED
    except MemoryError as e:
        size = _one_line(str(e)) or "more than is available"
        print(f"{cmd}: error: out of memory ({size}); use smaller sizes or resolutions, or a "
              "machine with more memory", file=sys.stderr)
        return EXIT_INPUT
    except OSError as e:
        hint = _OS_HINTS.get(e.errno or -1, "check the path and the disk")
        print(f"{cmd}: error: {_one_line(describe_os_error(e))}; {hint}", file=sys.stderr)
        return EXIT_INPUT
    except UnicodeDecodeError as e:
        print(f"{cmd}: error: a file is not UTF-8 text ({_one_line(str(e))}); give a text file "
              "in UTF-8", file=sys.stderr)
        return EXIT_INPUT
    except RecursionError:
        print(f"{cmd}: error: the input nests too deeply to be read; simplify it", file=sys.stderr)
        return EXIT_INPUT
    except Exception as e:
        if _INTERRUPTED:  # Ctrl-C broke something half-way (an import cut short): its outcome
            print(f"{cmd}: interrupted; nothing was written", file=sys.stderr)
            return EXIT_INTERRUPTED
        text = traceback.format_exc()
        where = _traceback_file(args.command, text)
        if _debug_wanted(argv):
            sys.stderr.write(text)
        print(f"{cmd}: internal error: {type(e).__name__}: {_one_line(str(e))[:300]}; please "
              f"report it with the traceback written to {where}", file=sys.stderr)
        return EXIT_INTERNAL


#: Commands that may run MuJoCo (whose warnings would otherwise go to MUJOCO_LOG.TXT in the cwd).
SIMULATING = ("walk", "demo", "simulate", "sweep")


def _route_mujoco_warnings() -> None:
    """MuJoCo's warnings as passo's own line on stderr, each once, instead of its
    ``MUJOCO_LOG.TXT`` written into the current directory."""
    try:
        import mujoco
    except ImportError:  # pragma: no cover - MuJoCo is a dependency
        return
    seen: set[str] = set()

    def warn(text: str) -> None:
        msg = _one_line(text)
        if msg not in seen:
            seen.add(msg)
            print(f"passo: warning: MuJoCo: {msg}", file=sys.stderr)

    mujoco.set_mju_user_warning(warn)


_INTERRUPTED = False  # a Ctrl-C reached this process (see _on_sigint)


def _on_sigint(signum: int, frame: object) -> None:
    """Python's own Ctrl-C (KeyboardInterrupt), remembered: code that turns the interrupt into
    another error (a module whose import it cut short, a library catching it) still ends the
    run as interrupted, never as an internal error."""
    global _INTERRUPTED
    _INTERRUPTED = True
    raise KeyboardInterrupt


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``passo`` console script; returns the exit status."""
    if argv is None and hasattr(signal, "SIGINT") and signal.getsignal(signal.SIGINT) is signal.default_int_handler:
        signal.signal(signal.SIGINT, _on_sigint)
    try:
        status = _main(argv)
    except KeyboardInterrupt:  # while the commands were being imported or parsed
        print("passo: interrupted; nothing was written", file=sys.stderr)
        status = EXIT_INTERRUPTED
    if argv is None and hasattr(signal, "SIGINT"):  # the program's own run: the outcome is final
        signal.signal(signal.SIGINT, signal.SIG_IGN)
    return status


def _main(argv: Sequence[str] | None) -> int:
    parser = build_parser()
    raw = list(sys.argv[1:] if argv is None else argv)
    tokens = join_negative_values(parser, raw)
    try:
        args = parser.parse_args(tokens)
    except SystemExit as e:  # --help, --version (0) or a usage error (2, one line printed)
        return int(e.code) if isinstance(e.code, int) else EXIT_INPUT
    with _quiet_foreign_output():
        return run_guarded(args, tokens, program=argv is None)


@contextlib.contextmanager
def _quiet_foreign_output() -> Iterator[None]:
    """numpy's floating-point warnings and Python warnings stay off stderr while the command
    runs (the contract: one line on an error); ``PASSO_DEBUG=1`` keeps them. The settings are
    restored afterwards (``main`` may run inside a longer process)."""
    if os.environ.get("PASSO_DEBUG", "") not in ("", "0"):
        yield
        return
    import warnings

    import numpy as np

    with np.errstate(all="ignore"), warnings.catch_warnings():
        warnings.simplefilter("ignore")  # passo says what matters on its own lines
        yield


def _run_module() -> Any:  # pragma: no cover
    sys.exit(main())


if __name__ == "__main__":  # pragma: no cover
    _run_module()
