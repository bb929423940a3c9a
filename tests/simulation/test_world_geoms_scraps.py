"""World meshes cut by the walk's region leave flat scraps: they are no convex piece, and no error."""

from __future__ import annotations

import numpy as np
import trimesh

from passo.simulation.world_geoms import convex_pieces


def test_a_lone_triangle_beside_a_box_gives_the_box_only() -> None:
    box = trimesh.creation.box(extents=(0.2, 0.2, 0.2))
    scrap = trimesh.Trimesh(vertices=[[1.0, 0.0, 0.0], [1.1, 0.0, 0.0], [1.0, 0.1, 0.0]], faces=[[0, 1, 2]])
    pieces = convex_pieces(trimesh.util.concatenate([box, scrap]))
    assert len(pieces) == 1
    assert np.allclose(np.sort(np.abs(pieces[0]), axis=0), 0.1)
