"""Robot fixtures: the built-in robots, loaded once per session."""

from __future__ import annotations

import pytest

from passo.robot import Robot


@pytest.fixture(scope="session", params=["robovie-x", "passo-mini"])
def builtin_robot(request: pytest.FixtureRequest, robovie: Robot, mini: Robot) -> Robot:
    return robovie if request.param == "robovie-x" else mini
