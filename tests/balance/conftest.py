"""Balance fixtures: the built-in robots and a generated biped, loaded once."""

from __future__ import annotations

from pathlib import Path

import pytest
from tests.kinematics.bipeds import biped


@pytest.fixture(scope="session")
def biped6(tmp_path_factory: pytest.TempPathFactory):
    return biped(Path(tmp_path_factory.mktemp("bipeds_balance")), 21)


@pytest.fixture(scope="session", params=["robovie-x", "passo-mini", "biped6"])
def any_robot(request: pytest.FixtureRequest, robovie, mini, biped6):
    return {"robovie-x": robovie, "passo-mini": mini, "biped6": biped6}[request.param]
