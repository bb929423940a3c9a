"""A collision mesh with a vertex that is not a finite number is refused, naming the link: its
distances would be NaN and the collision check would answer "free" where the link is."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from passo.errors import URDFError
from passo.robot.loaded_check import build_models, compare_with_urdf
from passo.robot.urdf import read_urdf

URDF = """<robot name="two">
  <link name="base"><collision><geometry><box size="0.1 0.1 0.1"/></geometry></collision></link>
  <joint name="j" type="revolute"><parent link="base"/><child link="arm"/>
    <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <link name="arm"><collision><geometry><mesh filename="tet.stl"/></geometry></collision></link>
</robot>"""


def _binary_stl(path: Path, vertices: np.ndarray) -> None:
    faces = np.array([[0, 1, 2], [0, 1, 3], [0, 2, 3], [1, 2, 3]])
    rec = np.zeros(len(faces), dtype=[("n", "<f4", 3), ("v", "<f4", (3, 3)), ("attr", "<u2")])
    rec["v"] = vertices[faces]
    with open(path, "wb") as f:
        f.write(b"\0" * 80 + np.uint32(len(faces)).tobytes() + rec.tobytes())


def _load(tmp_path: Path, vertices: np.ndarray) -> list[str]:
    _binary_stl(tmp_path / "tet.stl", vertices)
    (tmp_path / "two.urdf").write_text(URDF)
    desc = read_urdf(tmp_path / "two.urdf")
    model, collision, visual, noise = build_models(desc)
    return compare_with_urdf(desc, model, collision, visual, noise)


TET = np.array([[0.0, 0.0, 0.0], [0.1, 0.0, 0.0], [0.0, 0.1, 0.0], [0.0, 0.0, 0.1]])


def test_a_finite_mesh_loads(tmp_path: Path) -> None:
    assert not any("dropped" in w for w in _load(tmp_path, TET))


@pytest.mark.parametrize("bad", [np.nan, np.inf])
def test_a_mesh_vertex_that_is_not_finite_is_refused_naming_the_link(tmp_path: Path, bad: float) -> None:
    v = TET.copy()
    v[3, 2] = bad
    with pytest.raises(URDFError, match=r"link 'arm'.*not finite"):
        _load(tmp_path, v)
