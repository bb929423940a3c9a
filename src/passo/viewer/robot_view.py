"""A robot drawn in the viewer: one mesh per geometry object, posed by forward kinematics.

Used twice: the robot itself (visual or collision geometry, Rviz's RobotModel display) and the
ghost at a clicked pose (one colour for the whole body: green free, red in collision).
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pinocchio as pin

from passo.viewer.geometry import shape_to_trimesh


def _wxyz(R: np.ndarray) -> tuple[float, float, float, float]:
    q = pin.Quaternion(R)
    return (float(q.w), float(q.x), float(q.y), float(q.z))


class RobotView:
    """Meshes of a pinocchio geometry model under ``root`` in a viser scene.

    Args:
        scene: the viser scene API (``server.scene``).
        model: the pinocchio model (free-flyer root).
        geometry_model: visual or collision ``pin.GeometryModel``.
        root: scene node name under which the meshes live.
        color: one RGB colour for every mesh (the ghost), or ``None`` for each mesh's own colour.
        opacity: 0–1.
    """

    def __init__(self, scene: Any, model: pin.Model, geometry_model: pin.GeometryModel, root: str,
                 *, color: tuple[int, int, int] | None = None, opacity: float = 1.0) -> None:
        self.scene = scene
        self.model = model
        self.geometry_model = geometry_model
        self.data = model.createData()
        self.geometry_data = pin.GeometryData(geometry_model)
        self.root = root
        self.handles: list[tuple[int, Any]] = []
        self._color = color
        self._opacity = opacity
        self._visible = True
        self._build()

    def _build(self) -> None:
        for handle in [h for _, h in self.handles]:
            handle.remove()
        self.handles = []
        for i, obj in enumerate(self.geometry_model.geometryObjects):
            mesh = shape_to_trimesh(obj.geometry, getattr(obj, "meshPath", ""), np.asarray(obj.meshScale))
            if mesh is None:
                continue
            rgb: tuple[int, ...]
            if self._color is not None:
                rgb = self._color
            else:
                c = np.asarray(obj.meshColor, dtype=float)
                rgb = tuple(int(255 * np.clip(v, 0, 1)) for v in c[:3]) if c.size >= 3 and np.any(c[:3] > 0) else (180, 180, 190)
            h = self.scene.add_mesh_simple(
                f"{self.root}/{i}_{obj.name}", np.asarray(mesh.vertices, dtype=np.float32),
                np.asarray(mesh.faces, dtype=np.uint32), color=rgb,
                opacity=None if self._opacity >= 1.0 else float(self._opacity),
                flat_shading=False, visible=self._visible, cast_shadow=False, receive_shadow=False,
            )
            self.handles.append((i, h))

    def set_style(self, *, color: tuple[int, int, int] | None = None, opacity: float | None = None) -> None:
        """Change colour (``None`` keeps each mesh's own) and/or opacity; rebuilds the meshes."""
        self._color = color
        if opacity is not None:
            self._opacity = opacity
        self._build()

    def set_visible(self, visible: bool) -> None:
        self._visible = visible
        for _, h in self.handles:
            h.visible = visible

    def update(self, q: np.ndarray) -> None:
        """Pose every mesh at configuration ``q`` (pinocchio layout)."""
        pin.forwardKinematics(self.model, self.data, q)
        pin.updateGeometryPlacements(self.model, self.data, self.geometry_model, self.geometry_data)
        for i, h in self.handles:
            M = self.geometry_data.oMg[i]
            h.position = tuple(float(v) for v in M.translation)
            h.wxyz = _wxyz(M.rotation)

    def remove(self) -> None:
        for _, h in self.handles:
            h.remove()
        self.handles = []
