"""Fixtures of the planning tests: the analytic problems of :mod:`problems`."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).parent))

import planning_problems as problems


@pytest.fixture(scope="session")
def narrow() -> problems.Case:
    return problems.narrow_passage()


@pytest.fixture(scope="session")
def arm() -> problems.Case:
    return problems.arm_table()


@pytest.fixture(scope="session")
def rod() -> problems.Case:
    return problems.rod_hole()


@pytest.fixture(scope="session")
def caged() -> problems.Case:
    return problems.infeasible()
