"""Hypothesis-generated meshes through ``passo map``: any vertex list (NaN, huge, tiny,
coincident) and any face list (degenerate, out-of-range indices) is voxelized (exit 0, a
readable .bt) or refused on one stderr line with exit 2 and no file — never a traceback."""

from __future__ import annotations

import itertools
from pathlib import Path

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from tests.fuzz.corpus import Case, problems, run_case, write_obj

coord = st.one_of(st.floats(-5, 5, allow_nan=False), st.sampled_from([0.0, 1e-12, -1e-12, 1e9, float("nan"),
                                                                      float("inf")]))
vertex = st.tuples(coord, coord, coord)


@st.composite
def meshes(draw):
    verts = draw(st.lists(vertex, min_size=1, max_size=12))
    n = len(verts)
    index = st.integers(0, n + 2)  # sometimes past the end
    faces = draw(st.lists(st.tuples(index, index, index), min_size=1, max_size=20))
    return verts, faces


_counter = itertools.count()


@settings(max_examples=25, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow])
@given(mesh=meshes())
def test_any_mesh_is_voxelized_or_refused_on_one_line(tmp_path: Path, mesh):
    verts, faces = mesh
    d = tmp_path / f"m{next(_counter)}"

    def setup(d: Path) -> None:
        write_obj(d / "m.obj", verts, faces)

    case = Case("hypothesis mesh", "mesh", ["map", "m.obj", "-o", "out.bt", "--resolution", "0.1"], setup,
                codes=(0, 2), outputs=("out.bt",))
    out = run_case(case, d)
    assert problems(case, out, d) == [], out.stderr
    if out.code == 0:
        from passo.world import load_world

        assert load_world(d / "out.bt").octree.stats()["occupied_leaves"] > 0
