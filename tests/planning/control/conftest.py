"""Fixtures of the kinodynamic tests: the problems (a)-(c), built once."""

from __future__ import annotations

import pytest

from passo.planning.control.problem import ControlProblem
from passo.planning.control.problems import KINODYNAMIC_PROBLEMS


@pytest.fixture(scope="session")
def kino_problems() -> dict[str, ControlProblem]:
    return {name: make() for name, make in KINODYNAMIC_PROBLEMS.items()}
