"""Validating robot poses on the floor, ``(x, y, yaw)`` [m, m, rad], in one place."""

from __future__ import annotations

import math
from typing import Any

from passo.errors import InvalidArgument


def pose2d(pose: Any, what: str = "pose") -> tuple[float, float, float]:
    """``pose`` as three finite floats ``(x, y, yaw)``.

    Raises:
        InvalidArgument: not three numbers, or NaN / infinite ones (names ``what``).
    """
    try:
        x, y, yaw = (float(v) for v in pose)
    except (TypeError, ValueError) as e:
        raise InvalidArgument(f"{what} must be three numbers (x, y, yaw), got {pose!r}") from e
    if not all(math.isfinite(v) for v in (x, y, yaw)):
        raise InvalidArgument(f"{what} must be finite numbers (x, y, yaw), got {pose!r}")
    return x, y, yaw
