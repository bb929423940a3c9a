"""Shared fixtures: the shared worlds folder, temporary output dirs."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

# The tests tabulate the planning certificates afresh and write nothing under ~/.cache
# (passo.planning.limb_setup.default_cache_dir); tests of the cache pass their own directory.
os.environ.setdefault("PASSO_CACHE_DIR", "")

ROOT = Path(__file__).resolve().parents[1]
SHARED_WORLDS = ROOT.parent / "shared" / "worlds"


@pytest.fixture(scope="session")
def shared_worlds() -> Path:
    """``../shared/worlds`` relative to the project root; skips when it is absent."""
    if not SHARED_WORLDS.is_dir():
        pytest.skip(f"shared worlds not found at {SHARED_WORLDS} (they are present in CI)")
    return SHARED_WORLDS


@pytest.fixture(scope="session")
def robovie():
    """The built-in Robovie-X, loaded once for the whole session (treat it as read-only)."""
    from passo.robot import load_robot

    return load_robot("robovie-x")


@pytest.fixture(scope="session")
def mini():
    """The built-in passo-mini, loaded once for the whole session (treat it as read-only)."""
    from passo.robot import load_robot

    return load_robot("passo-mini")


@pytest.fixture(scope="session")
def willow_collision_mesh(shared_worlds: Path) -> Path:
    return shared_worlds / "willowgarage" / "meshes" / "willowgarage_collision.dae"


@pytest.fixture(scope="session")
def nist_stairs_mesh(shared_worlds: Path) -> Path:
    return shared_worlds / "nist_stairs_120" / "meshes" / "nist_stairs_120.dae"
