"""Caches that cannot lie: a tampered limb-certificate or xacro cache entry never changes the
answer of the real CLI and never crashes it — it is discarded, rebuilt and reported on one line.

The limb cases run ``passo motion`` (the built-in passo-mini's left arm) with the clean cache
once, then with copies of its file edited in the ways a disk or a person could; each answer
(``path.json``) must be the clean one. The case whose edit used to segfault (joint indices out
of range, with a valid checksum) runs in a subprocess."""

from __future__ import annotations

import io
import json
import os
import shutil
from pathlib import Path

import numpy as np
import pytest
from tests.fuzz.corpus import Case, run_case

from passo._cache import seal, unseal

MOTION = ["motion", "--world", "empty", "--robot", "passo-mini", "--pose", "0,0,0", "--group", "left_arm",
          "--start", "0,0,0", "--goal", "0.5,0.5,-0.5", "-o", "path.json", "--no-png"]


def _run(d: Path, cache: Path, *, subprocess: bool = False):
    case = Case("motion", "cache", MOTION, env={"PASSO_CACHE_DIR": str(cache)})
    out = run_case(case, d, in_process=not subprocess)
    return out, (json.loads((d / "path.json").read_text()) if (d / "path.json").exists() else None)


@pytest.fixture(scope="module")
def clean(tmp_path_factory):
    base = tmp_path_factory.mktemp("clean")
    cache = base / "cache-dir"
    out, answer = _run(base / "run", cache)
    assert out.code == 0, out.stderr
    files = list(cache.glob("pair_grid_*.npz"))
    assert len(files) == 1
    assert (cache.stat().st_mode & 0o777) == 0o700  # created private
    return answer, files[0].name, files[0].read_bytes()


def _resealed(data: bytes, edit) -> bytes:
    """The entry's arrays edited and sealed again with a valid checksum (a deliberate edit)."""
    payload = unseal(data)
    assert payload is not None
    with np.load(io.BytesIO(payload)) as z:
        arrays = {k: z[k].copy() for k in z.files}
    edit(arrays)
    buf = io.BytesIO()
    np.savez(buf, **arrays)
    return seal(buf.getvalue())


def _set(key: str, value_of):
    def edit(arrays):
        arrays[key] = value_of(arrays[key])
    return edit


TAMPERS = {
    "a flipped byte": lambda b: b[:len(b) // 2] + bytes([b[len(b) // 2] ^ 0x40]) + b[len(b) // 2 + 1:],
    "cut in half": lambda b: b[: len(b) // 2],
    "garbage": lambda b: os.urandom(4096),
    "no checksum (an old-format npz)": lambda b: unseal(b),
    "distances NaN, resealed": lambda b: _resealed(b, _set("0_D", lambda D: np.full_like(D, np.nan))),
    "pair index out of range, resealed": lambda b: _resealed(b, _set("0_pair", lambda p: p + 1000)),
}
QUICK = ("a flipped byte",)
# each case rebuilds the certificates (~15 s CPU); the other malformed tables (a short distance
# table, wrong strides, an empty file…) are refused by the same check_tables / unseal, tested
# directly in tests/core/test_contract.py


@pytest.mark.parametrize("name", [pytest.param(n, marks=() if n in QUICK else pytest.mark.fuzz_full)
                                  for n in TAMPERS])
def test_tampered_certificates_never_change_the_answer(clean, tmp_path, name):
    answer, fname, data = clean
    cache = tmp_path / "cache"
    cache.mkdir(mode=0o700)
    (cache / fname).write_bytes(TAMPERS[name](data))
    out, got = _run(tmp_path / "run", cache)
    assert out.code == 0, out.stderr
    assert got == {**answer, "time_s": got["time_s"]}
    lines = [ln for ln in out.stderr.splitlines() if ln.strip()]
    assert len(lines) == 1 and "discarded" in lines[0], lines
    # rebuilt: the entry is sound again
    assert unseal((cache / fname).read_bytes()) is not None


def test_out_of_range_joint_indices_do_not_crash_the_process(clean, tmp_path):
    """Joint indices far outside the model, under a valid checksum: segfaulted the compiled
    query before the entries were validated; now discarded and rebuilt (in a subprocess)."""
    answer, fname, data = clean
    cache = tmp_path / "cache"
    cache.mkdir(mode=0o700)
    (cache / fname).write_bytes(_resealed(data, _set("0_iq", lambda iq: iq + 10**6)))
    out, got = _run(tmp_path / "run", cache, subprocess=True)
    assert out.code == 0, out.stderr
    assert got is not None and got["status"] == answer["status"] and got["path"] == answer["path"]
    assert "discarded" in out.stderr


@pytest.mark.fuzz_full
def test_a_cache_folder_others_can_write_is_not_used(clean, tmp_path):
    answer, fname, data = clean
    cache = tmp_path / "cache"
    cache.mkdir()
    os.chmod(cache, 0o777)
    (cache / fname).write_bytes(_resealed(data, _set("0_D", lambda D: D + 1.0)))  # a lie, sealed
    out, got = _run(tmp_path / "run", cache)
    assert out.code == 0 and got == {**answer, "time_s": got["time_s"]}
    assert "writable by other users" in out.stderr


def test_the_final_recheck_does_not_rest_on_cached_certificates(clean, tmp_path):
    """A sealed, well-formed entry whose distances were raised (certifying everything free):
    start and goal are checked exactly and the final path is re-checked exactly, so the
    answer's status and validity are the clean one's."""
    from passo.planning.limb_setup import LimbSetup
    from passo.robot import load_robot

    answer, fname, data = clean
    cache = tmp_path / "cache"
    cache.mkdir(mode=0o700)
    (cache / fname).write_bytes(_resealed(data, _set("0_D", lambda D: D + 1.0)))
    robot = load_robot("passo-mini")
    setup = LimbSetup(robot, None, "left_arm", certificate_cache=cache)
    assert setup.pair_grid.from_cache
    x = np.array(answer["path"])
    calls = []
    real = setup.check_batch_touching
    setup.check_batch_touching = lambda s: calls.append(len(s)) or real(s)  # type: ignore[method-assign]
    setup.known_free.update(r.tobytes() for r in x)  # would be trusted without a cache
    assert setup.valid_recheck(x).tolist() == setup.valid_exact_no_margin(x).tolist()
    assert calls == []  # neither the certificates nor the states they passed were used


def _xacro(d: Path) -> Path:
    import passo.robot.builtin as builtin

    src = (Path(builtin.__file__).parent / "passo_mini.urdf").read_text()
    body = src.split("<robot name=\"passo-mini\">", 1)[1]
    p = d / "mini.urdf.xacro"
    p.write_text('<?xml version="1.0"?>\n<robot name="passo-mini" xmlns:xacro="http://www.ros.org/wiki/xacro">'
                 + body)
    return p


def test_a_tampered_xacro_expansion_is_replaced(tmp_path):
    cache = tmp_path / "cache"
    d = tmp_path / "run"
    d.mkdir()
    _xacro(d)
    case = Case("robot", "cache", ["robot", "mini.urdf.xacro", "--json"], env={"PASSO_CACHE_DIR": str(cache)})
    first = run_case(case, d)
    assert first.code == 0, first.stderr
    (entry,) = (cache / "xacro").glob("*.urdf")
    assert ((cache / "xacro").stat().st_mode & 0o777) == 0o700
    text = entry.read_text()
    assert 'value="0.18"' in text
    entry.write_text(text.replace('value="0.18"', 'value="18"'))
    second = run_case(case, d)
    assert second.code == 0
    assert json.loads(second.stdout) == json.loads(first.stdout)
    assert "discarded" in second.stderr
    shutil.rmtree(cache)
