"""Kinematics fixtures: the built-in robots and generated bipeds (``tests.kinematics.bipeds``)."""

from __future__ import annotations

from pathlib import Path
from types import SimpleNamespace

import pytest
from tests.kinematics.bipeds import biped


@pytest.fixture(scope="session")
def biped_dir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return tmp_path_factory.mktemp("bipeds")


@pytest.fixture(scope="session")
def biped6(biped_dir: Path) -> SimpleNamespace:
    return biped(biped_dir, 7)


@pytest.fixture(scope="session")
def biped5(biped_dir: Path) -> SimpleNamespace:
    return biped(biped_dir, 8, dof=5)


@pytest.fixture(scope="session")
def biped_offset(biped_dir: Path) -> SimpleNamespace:
    return biped(biped_dir, 9, hip_offset=0.02)


@pytest.fixture(scope="session", params=["robovie-x", "passo-mini", "biped6", "biped5"])
def any_robot(request: pytest.FixtureRequest, robovie, mini, biped6, biped5):
    return {"robovie-x": robovie, "passo-mini": mini, "biped6": biped6, "biped5": biped5}[
        request.param
    ]
