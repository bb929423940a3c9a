"""The world in MuJoCo: a ground plane with friction and the obstacles near the walk.

Obstacles come from the octree as merged axis-aligned boxes (``World.occupied_boxes()``), or
from the world mesh cut into convex pieces, because MuJoCo collides every mesh as its convex
hull. No Python library shipped with passo does approximate convex decomposition (CoACD and
V-HACD are not dependencies), so :func:`passo.simulation.mesh_pieces.convex_pieces` does a
simple one that takes any mesh: convex connected components as they are, the others clipped
exactly into grid cells, flat pieces given a thickness, points and edges skipped and counted.
Only obstacles in the walk's region are added, and the floor slab itself is left to the plane
(its voxels would otherwise raise the ground by half a voxel), which lies at the world's floor
height (a building's slab top lies above z = 0).
"""

from __future__ import annotations

from typing import Any

import mujoco
import numpy as np
import trimesh

from passo.simulation.mesh_pieces import convex_pieces
from passo.simulation.params import SimulationParams

ROBOT_CONTYPE, ROBOT_CONAFFINITY = 2, 1
WORLD_CONTYPE, WORLD_CONAFFINITY = 1, 2
OBSTACLE_RGBA = [0.62, 0.55, 0.47, 0.55]  # see-through, so furniture does not hide the robot


def add_floor(spec: mujoco.MjSpec, params: SimulationParams, *, size: float = 50.0, z: float = 0.0) -> None:
    """A checkered ground plane at height ``z`` [m] (the world's floor) with the contact
    parameters of ``params``, and a sky."""
    spec.add_texture(name="passo_sky", type=mujoco.mjtTexture.mjTEXTURE_SKYBOX,
                     builtin=mujoco.mjtBuiltin.mjBUILTIN_GRADIENT, width=64, height=64,
                     rgb1=[0.62, 0.76, 0.92], rgb2=[0.95, 0.96, 0.98])
    spec.add_texture(name="passo_grid", type=mujoco.mjtTexture.mjTEXTURE_2D,
                     builtin=mujoco.mjtBuiltin.mjBUILTIN_CHECKER, width=256, height=256,
                     rgb1=[0.82, 0.84, 0.86], rgb2=[0.66, 0.69, 0.72])
    mat = spec.add_material(name="passo_floor", texrepeat=[20, 20], reflectance=0.0)
    mat.textures[mujoco.mjtTextureRole.mjTEXROLE_RGB] = "passo_grid"
    spec.worldbody.add_geom(
        name="passo_floor", type=mujoco.mjtGeom.mjGEOM_PLANE, size=[size, size, 0.05], pos=[0.0, 0.0, z],
        material="passo_floor", friction=list(params.friction), solref=list(params.solref),
        solimp=list(params.solimp), contype=WORLD_CONTYPE, conaffinity=WORLD_CONAFFINITY,
    )
    spec.worldbody.add_light(name="passo_sun", pos=[0, 0, 6], dir=[0.2, 0.3, -1],
                             type=mujoco.mjtLightType.mjLIGHT_DIRECTIONAL, diffuse=[0.7, 0.7, 0.7],
                             castshadow=False)


def near_walk(lo: np.ndarray, hi: np.ndarray, region: np.ndarray | None) -> np.ndarray:
    """Which axis-aligned boxes ``[lo, hi]`` (N, 3) overlap the xy ``region`` ((2, 2) min/max)."""
    if region is None:
        return np.ones(len(lo), dtype=bool)
    return np.all((hi[:, :2] >= region[0]) & (lo[:, :2] <= region[1]), axis=1)


def add_boxes(spec: mujoco.MjSpec, boxes: np.ndarray, params: SimulationParams, *,
              floor_top: float, region: np.ndarray | None) -> int:
    """Add static boxes ``cx, cy, cz, sx, sy, sz`` (full sizes [m]); returns how many were added.

    Boxes wholly at or below ``floor_top`` [m] are the floor slab and are skipped.
    """
    boxes = np.asarray(boxes, dtype=float).reshape(-1, 6)
    lo = boxes[:, :3] - boxes[:, 3:] / 2
    hi = boxes[:, :3] + boxes[:, 3:] / 2
    keep = (hi[:, 2] > floor_top) & near_walk(lo, hi, region)
    for i, b in enumerate(boxes[keep]):
        spec.worldbody.add_geom(
            name=f"passo_box_{i}", type=mujoco.mjtGeom.mjGEOM_BOX, pos=b[:3].tolist(),
            size=(b[3:] / 2).tolist(), rgba=OBSTACLE_RGBA,
            friction=list(params.friction), solref=list(params.solref), solimp=list(params.solimp),
            contype=WORLD_CONTYPE, conaffinity=WORLD_CONAFFINITY,
        )
    return int(keep.sum())


def add_mesh_pieces(spec: mujoco.MjSpec, mesh: trimesh.Trimesh, params: SimulationParams, *,
                    floor_top: float, region: np.ndarray | None) -> dict[str, int]:
    """Add the world mesh as static convex pieces near the walk (:func:`convex_pieces`).

    Returns:
        ``{"count": pieces added, "whole", "clipped", "thickened", "skipped_degenerate"}``.
    """
    stats = convex_pieces(mesh, region=region)
    n = 0
    for pts in stats.pieces:
        if pts[:, 2].max() <= floor_top:
            continue
        name = f"passo_piece_{n}"
        spec.add_mesh(name=name, uservert=pts.reshape(-1).tolist())
        spec.worldbody.add_geom(
            name=name, type=mujoco.mjtGeom.mjGEOM_MESH, meshname=name, rgba=OBSTACLE_RGBA,
            friction=list(params.friction), solref=list(params.solref), solimp=list(params.solimp),
            contype=WORLD_CONTYPE, conaffinity=WORLD_CONAFFINITY,
        )
        n += 1
    return {"count": n, **stats.as_dict()}


def add_world(spec: mujoco.MjSpec, world: Any, params: SimulationParams,
              region: np.ndarray | None) -> dict[str, Any]:
    """Floor plus the world's obstacles as ``params.obstacles`` says; returns what was added."""
    # the plane is the world's own floor (a building's slab top lies above z = 0); what lies
    # below it is the slab, left to the plane
    floor_z = float(getattr(world, "floor_z", 0.0) or 0.0)
    add_floor(spec, params, z=floor_z)
    info: dict[str, Any] = {"obstacles": params.obstacles if world is not None else "none", "count": 0,
                            "floor_z": floor_z}
    if world is None or params.obstacles == "none":
        return info
    res = float(getattr(world, "resolution", 0.05))
    floor_top = floor_z + 1.01 * res
    use_mesh = params.obstacles in ("mesh", "auto") and getattr(world, "mesh", None) is not None
    if use_mesh:
        info["obstacles"] = "mesh"
        info.update(add_mesh_pieces(spec, world.mesh, params, floor_top=floor_top, region=region))
    else:
        info["obstacles"] = "boxes"
        info["count"] = add_boxes(spec, world.occupied_boxes(), params, floor_top=floor_top, region=region)
    return info
