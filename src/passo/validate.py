"""One validator for every option and scenario value: type, range and finiteness, checked up front.

The CLI (as argparse ``type=`` callables, :func:`cli_type`), the scenario loader and the
options dataclasses (``__post_init__`` through :func:`check_fields`) all ask the same
:func:`check_value`, so a value is refused with the same message wherever it comes from:
the name of the option, what it must be, and what it was. ``True``/``False`` are not numbers
here (Python's ``bool`` is an ``int``; a TOML ``flag = true`` given for a size is a mistake).

Memory: :func:`check_memory` compares an estimate of a large allocation with the memory the
machine has, before the allocation, and names the size and the option to lower.
"""

from __future__ import annotations

import argparse
import math
import os
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

from passo.errors import InvalidArgument, PassoError, ResourceLimit


@dataclass(frozen=True)
class Range:
    """What a number must be: ``integer`` or real, within ``[lo, hi]`` (``lo_open``: ``> lo``),
    always finite; ``none_ok``: ``None`` is allowed too; ``even``: an even integer."""

    lo: float | None = None
    hi: float | None = None
    lo_open: bool = False
    integer: bool = False
    none_ok: bool = False
    even: bool = False
    unit: str = ""

    def describe(self) -> str:
        kind = "an even integer" if self.even else "an integer" if self.integer else "a finite number"
        parts = []
        if self.lo is not None:
            parts.append(f"{'>' if self.lo_open else '≥'} {self.lo:g}")
        if self.hi is not None:
            parts.append(f"≤ {self.hi:g}")
        text = kind + (" " + " and ".join(parts) if parts else "")
        if self.unit:
            text += f" [{self.unit}]"
        return text + (" (or none)" if self.none_ok else "")


POSITIVE = Range(lo=0.0, lo_open=True)
NON_NEGATIVE = Range(lo=0.0)
FINITE = Range()
POSITIVE_INT = Range(lo=1, integer=True)
NON_NEGATIVE_INT = Range(lo=0, integer=True)


def check_value(value: Any, name: str, rng: Range, error: type[PassoError] = InvalidArgument) -> Any:
    """``value`` if it is what ``rng`` says (an ``int`` where an integer is asked), else raise
    ``error`` naming ``name``, what it must be, and the value given."""
    if value is None and rng.none_ok:
        return None
    ok = isinstance(value, (int, float)) and not isinstance(value, bool)
    if ok and rng.integer:
        ok = isinstance(value, int) or (isinstance(value, float) and value.is_integer())
    if ok:
        ok = math.isfinite(value)
    if ok and rng.lo is not None:
        ok = value > rng.lo if rng.lo_open else value >= rng.lo
    if ok and rng.hi is not None:
        ok = value <= rng.hi
    if ok and rng.even:
        ok = int(value) % 2 == 0
    if not ok:
        raise error(f"{name} must be {rng.describe()}, got {value!r}")
    return int(value) if rng.integer else value


def check_fields(obj: Any, ranges: Mapping[str, Range], prefix: str = "",
                 error: type[PassoError] = InvalidArgument) -> None:
    """Check the attributes ``ranges`` names on ``obj`` (a dataclass in ``__post_init__``);
    the message names each as ``prefix + name`` (``"walking.single_support"``)."""
    for name, rng in ranges.items():
        check_value(getattr(obj, name), prefix + name, rng, error)


def check_type(value: Any, name: str, kinds: type | tuple[type, ...], what: str,
               error: type[PassoError] = InvalidArgument) -> Any:
    """``value`` if it is an instance of ``kinds`` (``bool`` never counts as a number), else
    raise ``error``: ``name must be <what>, got <value> (<its type>)``."""
    is_bool_as_number = isinstance(value, bool) and bool not in (kinds if isinstance(kinds, tuple) else (kinds,))
    if not isinstance(value, kinds) or is_bool_as_number:
        raise error(f"{name} must be {what}, got {value!r} ({type(value).__name__})")
    return value


def cli_type(rng: Range, option: str) -> Callable[[str], Any]:
    """An argparse ``type=`` callable: the text parsed (``int`` or ``float``) and checked by
    :func:`check_value`; argparse reports the refusal naming the option (``option`` names
    the callable in argparse's other messages)."""

    def parse(text: str) -> Any:
        try:
            value: Any = int(text) if rng.integer else float(text)
        except ValueError:
            if rng.integer:
                try:
                    value = float(text)
                except ValueError:
                    value = text
            else:
                value = text
        try:
            return check_value(value, "the value", rng)  # argparse names the option
        except InvalidArgument as e:
            raise argparse.ArgumentTypeError(str(e)) from None

    parse.__name__ = f"{option} value"  # argparse names the type in some messages
    return parse


def available_memory() -> int:
    """Bytes of memory the machine can give now (Linux ``MemAvailable``; else total RAM)."""
    try:
        with open("/proc/meminfo") as f:
            for line in f:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except OSError:
        pass
    try:
        return int(os.sysconf("SC_PAGE_SIZE")) * int(os.sysconf("SC_PHYS_PAGES"))
    except (ValueError, OSError, AttributeError):  # pragma: no cover
        return 1 << 34


def format_bytes(n: float) -> str:
    """``201 GiB``, ``3.2 MiB``."""
    for unit, size in (("TiB", 1 << 40), ("GiB", 1 << 30), ("MiB", 1 << 20), ("KiB", 1 << 10)):
        if n >= size:
            return f"{n / size:.3g} {unit}"
    return f"{int(n)} B"


def check_memory(nbytes: float, what: str, fix: str, *, fraction: float = 0.8) -> None:
    """Raise :class:`ResourceLimit` when an allocation of ``nbytes`` (estimated before it is
    made) exceeds ``fraction`` of the memory available; the message names the size, what
    needs it and ``fix`` (the option to lower)."""
    avail = available_memory()
    if nbytes > fraction * avail:
        raise ResourceLimit(f"{what} would need about {format_bytes(nbytes)} of memory, "
                            f"{format_bytes(avail)} is available; {fix}")
