"""Shared fixtures: a real uvicorn server on loopback, hypothesis profiles."""

from __future__ import annotations

import os
from collections.abc import Iterator

import httpx
import pytest
from hypothesis import HealthCheck, settings

from tests._server import running_server

settings.register_profile(
    "ci",
    derandomize=True,
    deadline=None,
    max_examples=60,
    suppress_health_check=[HealthCheck.too_slow],
)
settings.register_profile("dev", deadline=None, max_examples=40)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci" if os.environ.get("CI") else "dev"))


@pytest.fixture(scope="session")
def live_server(tmp_path_factory: pytest.TempPathFactory) -> Iterator[str]:
    """Start ``uvicorn service.app:app`` on a free loopback port; yield its base URL."""
    db = tmp_path_factory.mktemp("db") / "waypath.sqlite3"
    log = tmp_path_factory.mktemp("log") / "uvicorn.log"
    with running_server(db, log) as base:
        yield base


@pytest.fixture(scope="session")
def http(live_server: str) -> Iterator[httpx.Client]:
    """An HTTP client bound to the live server."""
    with httpx.Client(base_url=live_server, timeout=60.0) as client:
        yield client
