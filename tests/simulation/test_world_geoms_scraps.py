"""World meshes cut by the walk's region leave flat scraps (a face or two): no Qhull error, the
box beside them stays one whole piece and the scrap becomes a thin slab in its own plane."""

from __future__ import annotations

import numpy as np
import trimesh

from passo.simulation.mesh_pieces import convex_pieces


def test_a_lone_triangle_beside_a_box_gives_the_box_and_a_thin_slab() -> None:
    box = trimesh.creation.box(extents=(0.2, 0.2, 0.2))
    scrap = trimesh.Trimesh(vertices=[[1.0, 0.0, 0.0], [1.1, 0.0, 0.0], [1.0, 0.1, 0.0]], faces=[[0, 1, 2]])
    stats = convex_pieces(trimesh.util.concatenate([box, scrap]))
    assert stats.whole >= 1 and stats.thickened == 1 and len(stats.pieces) == 2
    near_box = [p for p in stats.pieces if np.abs(p[:, 0]).max() < 0.5]
    assert len(near_box) == 1 and np.allclose(np.sort(np.abs(near_box[0]), axis=0), 0.1)
    slab = next(p for p in stats.pieces if p[:, 0].min() > 0.5)
    assert np.ptp(slab[:, 2]) < 0.05 and np.all(slab[:, :2].min(axis=0) >= np.array([1.0, 0.0]) - 1e-9)
