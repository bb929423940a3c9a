"""The checks every humanoid's description must pass, whoever made the robot (shared by the
generated test robots and the published ones of ``tests/integration``)."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest


def check_description(h: Any) -> None:
    """Two legs of ≥ 5 joints each with their own feet; soles longer than wide (the sole's x is
    its length), sized like feet for the leg; feet apart by about a sole's width or more; step
    limits inside the leg's reach."""
    assert h is not None and set(h.legs) == {"left", "right"}
    left, right = h.legs["left"], h.legs["right"]
    assert len(left.joints) == len(right.joints) >= 5 and not set(left.joints) & set(right.joints)
    assert left.foot_frame != right.foot_frame
    for leg in (left, right):
        length, width = leg.sole_size
        assert length > width > 0.03, f"{leg.side} sole {leg.sole_size}: the sole's x must be its length"
        assert 0.1 * h.leg_length < length < 0.5 * h.leg_length
        corners = np.asarray(leg.sole)
        assert np.ptp(corners, axis=0) == pytest.approx([length, width], abs=1e-9)
    assert 0.5 * left.sole_size[1] < h.foot_separation < 0.6 * h.leg_length
    assert h.leg_length < h.height and h.mass > 5.0
    lim = h.step_limits
    assert 0 < lim.max_backward <= lim.max_forward < h.leg_length
