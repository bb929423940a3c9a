"""Keyframes of a simulated run, rendered offscreen on the CPU.

Rendering uses an OSMesa context (software OpenGL through libOSMesa: no display, no GPU)
unless ``MUJOCO_GL`` names another back end; :mod:`passo.simulation` also sets
``MUJOCO_GL=osmesa`` by default for any later ``mujoco.Renderer``. The GL and render
contexts are freed explicitly after use.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import mujoco
import numpy as np

from passo._io import atomic_path
from passo.simulation.model import SimModel


def _gl_context(width: int, height: int) -> Any:
    """An offscreen GL context: OSMesa unless the user chose another back end in ``MUJOCO_GL``.

    Asked for explicitly (not through ``mujoco.Renderer``) because MuJoCo fixes its back end
    at import time, and a process that imported MuJoCo before passo would otherwise try GLFW,
    which aborts without a display.
    """
    backend = os.environ.get("MUJOCO_GL", "osmesa").lower()
    if backend in ("", "osmesa"):
        from mujoco.osmesa import GLContext
    elif backend == "egl":
        from mujoco.egl import GLContext
    else:
        from mujoco.glfw import GLContext
    return GLContext(width, height)


#: Camera directions tried per keyframe, in order: (azimuth, elevation) [deg]. The first is
#: the default view (front-left, from above); the others are taken only when it is blocked.
VIEWS = tuple((az, el) for el in (-28.0, -45.0, -70.0)
              for az in (135.0, 90.0, 180.0, 45.0, 225.0, 270.0, 315.0, 0.0))


def camera_position(lookat: np.ndarray, distance: float, azimuth: float, elevation: float) -> np.ndarray:
    """Where MuJoCo puts a free camera: ``lookat − distance · forward(azimuth, elevation)``."""
    az, el = np.radians(azimuth), np.radians(elevation)
    forward = np.array([np.cos(el) * np.cos(az), np.cos(el) * np.sin(az), np.sin(el)])
    return np.asarray(lookat, dtype=float) - distance * forward


def occluded(m: mujoco.MjModel, d: mujoco.MjData, eye: np.ndarray, targets: np.ndarray) -> int:
    """How many of the ``targets (K, 3)`` a world obstacle hides from ``eye`` (or holds ``eye``).

    A ray from the eye to each target (``mujoco.mj_ray``) that first meets a static geom other
    than the floor plane before the target is blocked; a ray starting inside an obstacle meets
    its far side, so an eye inside a wall counts as blocked too.
    """
    gid = np.zeros(1, dtype=np.int32)
    blocked = 0
    for t in targets:
        vec = np.asarray(t, dtype=float) - eye
        dist = mujoco.mj_ray(m, d, eye, vec, None, 1, -1, gid)
        g = int(gid[0])
        if 0.0 <= dist < 0.999 and g >= 0 and m.geom_bodyid[g] == 0 \
                and m.geom_type[g] != mujoco.mjtGeom.mjGEOM_PLANE:
            blocked += 1
    return blocked


def choose_view(m: mujoco.MjModel, d: mujoco.MjData, lookat: np.ndarray, distance: float,
                targets: np.ndarray) -> tuple[float, float]:
    """The first of :data:`VIEWS` from which no obstacle hides a target, else the least hidden."""
    best, best_n = VIEWS[0], len(targets) + 1
    for az, el in VIEWS:
        n = occluded(m, d, camera_position(lookat, distance, az, el), targets)
        if n == 0:
            return az, el
        if n < best_n:
            best, best_n = (az, el), n
    return best


def render_frames(sim: SimModel, keyframes: Sequence[tuple[float, np.ndarray]], *,
                  size: tuple[int, int] = (400, 300)) -> list[np.ndarray]:
    """RGB images ``(H, W, 3) uint8`` of the robot at each keyframe's ``qpos``.

    The camera follows the robot's base at ~5 robot heights, from the front-left unless a
    world obstacle (a wall, the table) hides the robot's base, head height or soles from there:
    then from the first of :data:`VIEWS` that sees them all. The GL context and MuJoCo's render
    context are freed before returning.
    """
    m = sim.model
    d = mujoco.MjData(m)
    width, height = int(size[0]), int(size[1])
    ctx = _gl_context(width, height)
    ctx.make_current()
    mjr = None
    try:
        mjr = mujoco.MjrContext(m, mujoco.mjtFontScale.mjFONTSCALE_100)
        mujoco.mjr_setBuffer(mujoco.mjtFramebuffer.mjFB_OFFSCREEN, mjr)
        scene = mujoco.MjvScene(m, maxgeom=10000)
        option, perturb = mujoco.MjvOption(), mujoco.MjvPerturb()
        rect = mujoco.MjrRect(0, 0, width, height)
        cam = mujoco.MjvCamera()
        cam.type = mujoco.mjtCamera.mjCAMERA_FREE
        frames = []
        height_m: float | None = None
        for _, qpos in keyframes:
            d.qpos[:] = qpos
            mujoco.mj_forward(m, d)
            base = d.xpos[sim.root_body]
            floor = min(float(d.site_xpos[i][2]) for i in sim.sole_sites.values())
            if height_m is None:  # the base height of the first (standing) frame sets the framing
                height_m = max(float(base[2]) - floor, 0.05)
            cam.lookat[:] = [base[0], base[1], floor + 0.6 * height_m]
            cam.distance = 5.0 * height_m
            soles = [d.site_xpos[i] for i in sim.sole_sites.values()]
            top = np.array([base[0], base[1], floor + 1.1 * height_m])
            targets = np.array([base, top, *soles]) + np.array([0.0, 0.0, 0.01])
            cam.azimuth, cam.elevation = choose_view(m, d, np.array(cam.lookat), cam.distance, targets)
            mujoco.mjv_updateScene(m, d, option, perturb, cam, mujoco.mjtCatBit.mjCAT_ALL, scene)
            mujoco.mjr_render(rect, scene, mjr)
            rgb = np.empty((height, width, 3), dtype=np.uint8)
            mujoco.mjr_readPixels(rgb, None, rect, mjr)
            frames.append(np.flipud(rgb).copy())
    finally:
        if mjr is not None:
            mjr.free()
        ctx.free()
    return frames


def save_keyframe_strip(frames: Sequence[np.ndarray], times: Sequence[float], path: str | os.PathLike[str],
                        *, title: str = "") -> Path:
    """One PNG with the frames side by side, each labelled with its time."""
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    n = len(frames)
    h, w = frames[0].shape[:2]
    fig, axes = plt.subplots(1, n, figsize=(2.4 * n, 2.4 * h / w + 0.5), squeeze=False)
    for ax, img, t in zip(axes[0], frames, times, strict=True):
        ax.imshow(img)
        ax.set_title(f"t = {t:.2f} s", fontsize=9)
        ax.axis("off")
    if title:
        fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=110, format="png")
    plt.close(fig)
    return Path(path)
