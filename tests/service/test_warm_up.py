"""The app's start-up warms the planner workers: every kernel is loaded before /readyz is ok."""

from __future__ import annotations

import asyncio
from pathlib import Path

from service.app import create_app, lifespan
from service.settings import Settings
from tests.service._pool_probe import kernels_ready


def test_start_up_warms_the_planner_workers(tmp_path: Path) -> None:
    settings = Settings(database_url=f"sqlite:///{tmp_path / 'w.sqlite3'}", planner_workers=1)
    app = create_app(settings)

    async def start_and_stop() -> None:
        async with lifespan(app):
            assert app.state.storage is not None  # the start-up does not wait for the workers
            await asyncio.wait_for(app.state.pool_warming, timeout=300)
            assert app.state.pool.ready
            assert await app.state.pool.run(kernels_ready) == (True, True, True, True)

    asyncio.run(start_and_stop())
