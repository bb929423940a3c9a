"""The centroidal plan: what a pattern generator hands to the whole-body stage.

Per control tick: the CoM (position, velocity, acceleration), the ZMP, both feet's sole-centre
poses, which feet support, the pelvis yaw and the step being taken. ``com_zmp.csv`` is its file
(DESIGN.md: ``time,com_x,com_y,com_z,zmp_x,zmp_y``).
"""

from __future__ import annotations

import io
import os
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from passo._io import write_text
from passo.walking.polygons import place_sole, signed_distance, support_hull
from passo.walking.timeline import LEFT, RIGHT, SIDES, Phase


@dataclass
class CentroidalPlan:
    """CoM, ZMP, feet and contact phases over time.

    Attributes:
        time: ``(N,)`` tick times [s], uniform at the control rate.
        com, com_vel, com_acc: ``(N, 3)`` CoM in the world [m, m/s, m/s²].
        zmp: ``(N, 2)`` ZMP of the plan on the floor [m] (``com − z_c/g · c̈`` horizontally).
        zmp_ref: ``(N, 2)`` the reference the generator tracked (the support points for "lipm").
        feet: ``{"left"|"right": (N, 4)}`` sole-centre poses ``x, y, z, yaw``.
        support: ``(N,)`` bitmask of the feet in contact (``LEFT = 1``, ``RIGHT = 2``).
        step: ``(N,)`` index in the footstep list of the step being taken or last taken (-1 before).
        pelvis_yaw: ``(N,)`` yaw the pelvis should have [rad].
        phase_list: the :class:`~passo.walking.timeline.Phase` objects.
        soles: sole polygon per side around the sole centre ``(K, 2)``.
        sides, footsteps: the footstep list the plan walks (``(M, 4)`` poses).
        generator: ``"lipm"`` or ``"preview"``; com_height: ``z_c`` [m].
    """

    time: np.ndarray
    com: np.ndarray
    com_vel: np.ndarray
    com_acc: np.ndarray
    zmp: np.ndarray
    zmp_ref: np.ndarray
    feet: dict[str, np.ndarray]
    support: np.ndarray
    step: np.ndarray
    pelvis_yaw: np.ndarray
    phase_list: list[Phase]
    soles: dict[str, np.ndarray]
    sides: list[str]
    footsteps: np.ndarray
    generator: str
    com_height: float
    meta: dict[str, Any] = field(default_factory=dict)

    def __len__(self) -> int:
        return len(self.time)

    @property
    def dt(self) -> float:
        return float(self.time[1] - self.time[0]) if len(self.time) > 1 else 0.0

    @property
    def phases(self) -> list[dict[str, Any]]:
        """``[{"t0", "t1", "support", "kind", "step"}]`` (summary.json)."""
        return [ph.to_json() for ph in self.phase_list]

    def support_polygon(self, i: int) -> np.ndarray:
        """The support polygon (CCW, world xy) at tick ``i``."""
        sides = [s for s, bit in zip(SIDES, (LEFT, RIGHT), strict=True) if self.support[i] & bit]
        return support_hull([self.feet[s][i] for s in sides], [self.soles[s] for s in sides])

    def sole_polygon(self, side: str, i: int) -> np.ndarray:
        """The sole of ``side`` placed at its pose at tick ``i``."""
        return place_sole(self.feet[side][i], self.soles[side])

    def zmp_margins(self, zmp: np.ndarray | None = None) -> np.ndarray:
        """Signed distance [m] of the ZMP (the plan's, or ``zmp``) to the support polygon per tick.

        Feet in contact do not move, so one polygon serves every tick of a phase.
        """
        z = self.zmp if zmp is None else np.asarray(zmp, dtype=float)
        out = np.empty(len(self.time))
        # Group consecutive ticks with the same support and the same stance poses.
        key = np.column_stack([self.support, self.feet["left"][:, :2] * (self.support[:, None] & LEFT > 0),
                               self.feet["right"][:, :2] * (self.support[:, None] & RIGHT > 0)])
        change = np.r_[True, np.any(np.abs(np.diff(key, axis=0)) > 1e-12, axis=1)]
        starts = np.flatnonzero(change)
        ends = np.r_[starts[1:], len(self.time)]
        for s, e in zip(starts, ends, strict=True):
            out[s:e] = signed_distance(z[s:e], self.support_polygon(int(s)))
        return out

    def to_csv(self, path: str | os.PathLike[str]) -> None:
        """Write ``com_zmp.csv`` atomically."""
        data = np.column_stack([self.time, self.com, self.zmp])
        buf = io.StringIO()
        np.savetxt(buf, data, delimiter=",", fmt="%.9g", header="time,com_x,com_y,com_z,zmp_x,zmp_y",
                   comments="")
        write_text(path, buf.getvalue())
