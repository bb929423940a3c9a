"""Keyframes of a simulated run, rendered offscreen on the CPU.

MuJoCo picks its OpenGL back end when it is first imported, from ``MUJOCO_GL``; passo sets
``MUJOCO_GL=osmesa`` (software rendering through libOSMesa, no display or GPU needed) in
:mod:`passo.simulation` unless the user chose another. The renderer owns a GL context and is
closed explicitly after use.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from pathlib import Path

import mujoco
import numpy as np

from passo._io import atomic_path
from passo.simulation.model import SimModel


def render_frames(sim: SimModel, keyframes: Sequence[tuple[float, np.ndarray]], *,
                  size: tuple[int, int] = (400, 300)) -> list[np.ndarray]:
    """RGB images ``(H, W, 3) uint8`` of the robot at each keyframe's ``qpos``.

    The camera follows the robot's base from the front-left, at a distance of ~4 robot heights.
    """
    m = sim.model
    d = mujoco.MjData(m)
    width, height = int(size[0]), int(size[1])
    renderer = mujoco.Renderer(m, height=height, width=width)
    try:
        cam = mujoco.MjvCamera()
        cam.type = mujoco.mjtCamera.mjCAMERA_FREE
        cam.azimuth, cam.elevation = 135.0, -18.0
        frames = []
        for _, qpos in keyframes:
            d.qpos[:] = qpos
            mujoco.mj_forward(m, d)
            base = d.xpos[sim.root_body]
            soles = np.stack([d.site_xpos[i] for i in sim.sole_sites.values()])
            height_m = max(float(base[2] - soles[:, 2].min()), 0.05)
            cam.lookat[:] = [base[0], base[1], soles[:, 2].min() + 0.6 * height_m]
            cam.distance = 5.0 * height_m
            renderer.update_scene(d, camera=cam)
            frames.append(renderer.render().copy())
    finally:
        renderer.close()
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
