"""The corpus's geometry and file-format cases: URDF mutations, .bt byte flips and cuts, random
meshes, cut or edited trajectory CSVs."""

from __future__ import annotations

import random
from collections.abc import Callable, Iterator
from pathlib import Path

from tests.fuzz.inputs import bt_bytes, make_walk_dir, mini_urdf_text, write_obj, writer
from tests.fuzz.runner import Case


def urdf_mutations() -> list[tuple[str, Callable[[str], str]]]:
    """Edits of passo-mini's URDF that make it invalid (each must be refused, naming the link)."""
    def sub(old: str, new: str, count: int = 1) -> Callable[[str], str]:
        return lambda t: t.replace(old, new, count)

    first_box = '<box size="0.06 0.1 0.035" />'
    muts: list[tuple[str, Callable[[str], str]]] = [
        ("NaN inertial origin", sub('<origin xyz="0 0 0.05" rpy="0 0 0" />\n      <mass',
                                    '<origin xyz="0 nan 0.05" rpy="0 0 0" />\n      <mass')),
        ("inf box size", sub(first_box, '<box size="inf 0.1 0.035" />', 2)),
        ("negative box size", sub(first_box, '<box size="-0.06 0.1 0.035" />', 2)),
        ("zero box size", sub(first_box, '<box size="0 0.1 0.035" />', 2)),
        ("box with 2 sizes", sub(first_box, '<box size="0.06 0.1" />', 2)),
        ("box without size", sub(first_box, "<box />", 2)),
        ("NaN collision origin", lambda t: t.replace('<collision>\n      <origin xyz="0 0 0"',
                                                     '<collision>\n      <origin xyz="nan 0 0"', 1)),
        ("inf rpy", lambda t: t.replace('rpy="0 0 0"', 'rpy="0 inf 0"', 3)),
        ("negative mass", sub('<mass value="0.18" />', '<mass value="-0.18" />')),
        ("NaN mass", sub('<mass value="0.18" />', '<mass value="nan" />')),
        ("mass not a number", sub('<mass value="0.18" />', '<mass value="heavy" />')),
        ("inertia negative", sub('ixx="0.000168375"', 'ixx="-0.000168375"')),
        ("inertia NaN", sub('ixx="0.000168375"', 'ixx="nan"')),
        ("inertia not positive definite", sub('ixy="0" ixz="0" iyy="7.2375e-05"', 'ixy="0.01" ixz="0" iyy="7.2375e-05"')),
        ("no robot element", lambda t: t.replace("<robot", "<robut", 1).replace("</robot>", "</robut>")),
        ("unknown joint type", lambda t: t.replace('type="revolute"', 'type="magnetic"', 1)),
        ("joint to a missing link", lambda t: t.replace('<child link="torso"', '<child link="nowhere"', 1)),
        ("duplicate link", lambda t: t.replace('<link name="torso">', '<link name="base_link">', 1)),
        ("NaN joint origin", lambda t: _joint_edit(t, 'xyz="nan 0 0"')),
        ("zero joint axis", lambda t: t.replace('<axis xyz="', '<axis xyz="0 0 0" old="', 1)),
        ("NaN joint limit", lambda t: t.replace('lower="', 'lower="nan" old="', 1)),
        ("mesh missing", sub(first_box, '<mesh filename="package://nowhere/m.stl" />', 2)),
        ("mesh scale zero", sub(first_box, '<mesh filename="m.stl" scale="0 1 1" />', 2)),
        ("sphere radius -1", sub(first_box, '<sphere radius="-1" />', 2)),
        ("cylinder radius nan", sub(first_box, '<cylinder radius="nan" length="0.1" />', 2)),
    ]
    for k in range(1, 7):
        cut = k / 7
        muts.append((f"cut at {cut:.0%}", lambda t, c=cut: t[: int(len(t) * c)]))
    return muts


def _joint_edit(text: str, new_xyz: str) -> str:
    i = text.index("<joint ")
    j = text.index("<origin ", i)
    k = text.index("/>", j)
    return text[:j] + f'<origin {new_xyz} rpy="0 0 0" ' + text[k:]


def urdf_cases() -> Iterator[Case]:
    """Mutated URDFs through check-pose and robot: refused, naming what is wrong."""
    for label, mut in urdf_mutations():
        def setup(d: Path, mut: Callable[[str], str] = mut) -> None:
            (d / "m.stl").write_text("solid x\nendsolid x\n")
            (d / "r.urdf").write_text(mut(mini_urdf_text()))
        quick = label in ("NaN inertial origin", "inf box size", "negative box size")
        yield Case(f"check-pose: URDF {label}", "urdf", ["check-pose", "--world", "empty", "--robot",
                                                         "r.urdf", "--pose", "0,0,0"], setup, quick=quick)
        yield Case(f"robot: URDF {label}", "urdf", ["robot", "r.urdf", "--srdf", "r.srdf"], setup,
                   outputs=("r.srdf",))


def bt_cases(n: int = 24) -> Iterator[Case]:
    """Byte flips and cuts of a valid .bt: read or refused on one line, never a crash."""
    rng = random.Random(16)
    data = bt_bytes()
    for i in range(n):
        b = bytearray(data)
        if i % 3 == 2:
            b = b[: rng.randrange(1, len(b))]
            label = f"cut to {len(b)} bytes"
        else:
            for _ in range(1 + i % 4):
                pos = rng.randrange(len(b))
                b[pos] ^= 1 << rng.randrange(8)
            label = f"{1 + i % 4} bit flips"
        yield Case(f"map-info: .bt {label} #{i}", "bt", ["map-info", "f.bt"], writer("f.bt", bytes(b)),
                   codes=(0, 2), quick=i < 3)
        if i % 4 == 0:
            yield Case(f"check-pose: .bt {label} #{i}", "bt", ["check-pose", "--world", "f.bt", "--robot",
                                                               "passo-mini", "--pose", "0.4,0.4,0"],
                       writer("f.bt", bytes(b)), codes=(0, 1, 2))


def mesh_cases(n: int = 24) -> Iterator[Case]:
    """Random meshes (degenerate, huge, tiny, NaN, out-of-range face indices, a single
    triangle): voxelized or refused on one line."""
    rng = random.Random(3)
    for i in range(n):
        nv = rng.choice([3, 4, 8, 20])
        scale = rng.choice([1e-9, 1e-3, 1.0, 1e3])
        verts = [(rng.uniform(-1, 1) * scale, rng.uniform(-1, 1) * scale, rng.uniform(-1, 1) * scale)
                 for _ in range(nv)]
        faces = [(rng.randrange(nv), rng.randrange(nv), rng.randrange(nv)) for _ in range(rng.choice([1, 5, 30]))]
        kind = i % 4
        if kind == 1:
            verts[0] = (float("nan"), 0.0, 0.0)
            faces.append((0, 1, 2 % nv))
        elif kind == 2:
            faces.append((0, 1, nv + 5))
        elif kind == 3:
            verts = [(0.0, 0.0, 0.0)] * nv
        codes = (2,) if kind in (1, 3) else (0, 2)

        def setup(d: Path, v=verts, f=faces) -> None:
            write_obj(d / "m.obj", v, f)
        yield Case(f"map: random mesh #{i} (kind {kind}, scale {scale:g})", "mesh",
                   ["map", "m.obj", "-o", "out.bt", "--resolution", "0.05"], setup, codes=codes,
                   outputs=("out.bt",) if codes == (2,) else (), quick=i < 2)


def csv_cases() -> Iterator[Case]:
    """A walk directory whose trajectory.csv is cut, edited or not UTF-8: refused before any
    simulation."""
    cuts = [("no rows", lambda rows: rows[:1]), ("199 rows", lambda rows: rows[:200]),
            ("last row cut mid-line", lambda rows: [*rows[:-1], rows[-1][: len(rows[-1]) // 2]]),
            ("half the rows", lambda rows: rows[: len(rows) // 2]), ("header only cut", lambda rows: [rows[0][:20]]),
            ("a row repeated", lambda rows: [*rows, rows[-1]]), ("NaN in a row", lambda rows: [*rows[:5], rows[5].replace(",", ",nan,", 1), *rows[6:]]),
            ("a column dropped", lambda rows: [r.rsplit(",", 1)[0] for r in rows]),
            ("times reversed", lambda rows: [rows[0], *reversed(rows[1:])]),
            ("empty file", lambda rows: [])]
    for label, cut in cuts:
        def setup(d: Path, cut: Callable[[list[str]], list[str]] = cut) -> None:
            make_walk_dir(d / "walk")
            p = d / "walk" / "trajectory.csv"
            rows = p.read_text().splitlines()
            p.write_text("\n".join(cut(rows)) + ("\n" if rows else ""))
        yield Case(f"simulate: trajectory.csv {label}", "csv", ["simulate", "walk", "--no-render"], setup,
                   outputs=("walk/sim.json",), quick=label == "199 rows")

    def latin(d: Path) -> None:
        make_walk_dir(d / "walk")
        p = d / "walk" / "trajectory.csv"
        p.write_bytes(p.read_bytes()[:3000] + "\xe9\xff".encode("latin-1") + p.read_bytes()[3000:])
    yield Case("simulate: trajectory.csv not UTF-8", "csv", ["simulate", "walk", "--no-render"], latin,
               outputs=("walk/sim.json",))
