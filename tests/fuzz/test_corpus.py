"""The hostile-input corpus (tests/fuzz/corpus.py) through the real CLI: every case exits with
its documented code, prints exactly one stderr line when refused, and leaves no file behind.

The quick subset runs in this process (``passo.cli.main``, output captured at the descriptor
level) and a sample of it in subprocesses (``python -m passo``); the whole corpus is marked
``fuzz_full`` (``PASSO_FUZZ=full``)."""

from __future__ import annotations

import pytest
from tests.fuzz.corpus import cases, problems, run_case

CORPUS = cases()
QUICK = [c for c in CORPUS if c.quick]
SUBPROCESS_SAMPLE = QUICK[::8]


def test_corpus_is_large_and_covers_every_kind():
    kinds = {c.kind for c in CORPUS}
    assert len(CORPUS) >= 300
    assert {"option", "pose", "output", "file", "toml", "urdf", "bt", "mesh", "csv", "builtin",
            "memory", "usage"} <= kinds
    assert {c.kind for c in QUICK} == kinds


@pytest.mark.parametrize("case", QUICK, ids=[c.name for c in QUICK])
def test_quick_case(case, tmp_path):
    out = run_case(case, tmp_path / "case")
    assert problems(case, out, tmp_path / "case") == [], out.stderr


@pytest.mark.parametrize("case", SUBPROCESS_SAMPLE, ids=[c.name for c in SUBPROCESS_SAMPLE])
def test_quick_case_in_a_subprocess(case, tmp_path):
    out = run_case(case, tmp_path / "case", in_process=False)
    assert problems(case, out, tmp_path / "case") == [], out.stderr


FULL = [c for c in CORPUS if not c.quick]


@pytest.mark.fuzz_full
@pytest.mark.parametrize("case", FULL, ids=[c.name for c in FULL])
def test_full_case(case, tmp_path):
    out = run_case(case, tmp_path / "case")
    assert problems(case, out, tmp_path / "case") == [], out.stderr
