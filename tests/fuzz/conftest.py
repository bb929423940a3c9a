"""The hostile-input corpus runs its quick subset by default; the whole corpus is marked
``fuzz_full`` and runs with ``PASSO_FUZZ=full`` (``make test`` and CI set it) or ``-m fuzz_full``."""

from __future__ import annotations

import os

import pytest


def full_corpus_wanted(config: pytest.Config) -> bool:
    return os.environ.get("PASSO_FUZZ", "") == "full" or "fuzz_full" in (config.getoption("-m") or "")


def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    if full_corpus_wanted(config):
        return
    drop = [it for it in items if it.get_closest_marker("fuzz_full") is not None]
    if drop:
        config.hook.pytest_deselected(items=drop)
        items[:] = [it for it in items if it.get_closest_marker("fuzz_full") is None]
