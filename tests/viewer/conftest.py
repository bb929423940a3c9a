"""Fixtures for the viewer tests: a headless Chromium driven by playwright, artefact folder."""

from __future__ import annotations

import shutil
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

ARTIFACTS = Path(__file__).resolve().parents[2] / "test-artifacts" / "viewer"
CHROMIUM_ARGS = [
    "--no-sandbox", "--disable-gpu", "--disable-background-networking", "--disable-component-update",
    "--disable-sync", "--no-first-run", "--use-gl=swiftshader", "--enable-unsafe-swiftshader",
]


def _chromium() -> str | None:
    for name in ("chromium", "chromium-browser", "google-chrome"):
        path = shutil.which(name)
        if path:
            return path
    return None


@pytest.fixture(scope="session")
def artifacts() -> Path:
    ARTIFACTS.mkdir(parents=True, exist_ok=True)
    return ARTIFACTS


@pytest.fixture(scope="session")
def browser() -> Iterator[Any]:
    exe = _chromium()
    if exe is None:
        pytest.skip("headless Chromium not installed (make test installs Debian's chromium when run as root)")
    sync_api = pytest.importorskip("playwright.sync_api")
    with sync_api.sync_playwright() as p:
        b = p.chromium.launch(executable_path=exe, args=CHROMIUM_ARGS)
        yield b
        b.close()


@pytest.fixture()
def open_page(browser: Any) -> Any:
    """``open_page(viewer)``: a page on the viewer, once the viewer sees the client connected."""
    return lambda viewer, timeout_s=30.0: _open_page(browser, viewer, timeout_s)


def _open_page(browser: Any, viewer: Any, timeout_s: float = 30.0) -> Any:
    page = browser.new_page(viewport={"width": 960, "height": 640})
    requests: list[str] = []
    page.on("request", lambda r: requests.append(r.url))
    page.requests = requests  # type: ignore[attr-defined]
    page.goto(viewer.url)
    t0 = time.time()
    while not viewer.server.get_clients():
        if time.time() - t0 > timeout_s:
            raise AssertionError("the browser never connected to the viewer")
        time.sleep(0.1)
    page.wait_for_selector("canvas", timeout=timeout_s * 1000)
    time.sleep(1.0)
    return page
