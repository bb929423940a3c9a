"""The world a limb motion is planned in, from a CLI/scenario ``W``.

``passo.world.load_world`` (mesh, ``.bt`` or built-in name) when the world subpackage provides
it; otherwise a built-in world is voxelized straight from its boxes for the collision checkers.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from passo.errors import InputError


def resolve_world(source: str, *, resolution: float = 0.02, **sdf: Any) -> Any:
    """A world object the collision checkers take (``World`` or ``WorldGeometry``); ``sdf``:
    ``model_path`` / ``geometry`` for SDF worlds."""
    import passo.world

    loader = getattr(passo.world, "load_world", None)
    if loader is not None:
        return loader(source, resolution=resolution, **sdf)
    from passo.collision import WorldGeometry
    from passo.world.builtin import BUILTIN_WORLDS, builtin_world

    if source in BUILTIN_WORLDS:
        b = np.asarray(builtin_world(source).boxes, dtype=float)
        boxes = np.column_stack([(b[:, :3] + b[:, 3:]) / 2, b[:, 3:] - b[:, :3]])
        return WorldGeometry.from_boxes(boxes, resolution, source)
    raise InputError(
        f"cannot load world {source!r}: this installation reads built-in worlds only "
        f"({', '.join(BUILTIN_WORLDS)}); mesh and .bt loading comes with passo.world.load_world"
    )
