"""The app's start-up compiles every numba kernel in the background."""

from __future__ import annotations

import asyncio
from pathlib import Path

from service.app import create_app, lifespan
from service.settings import Settings
from solvers.paths import _astar
from solvers.trajectory import _profile_kernel


def test_start_up_compiles_the_kernels(tmp_path: Path) -> None:
    app = create_app(Settings(database_url=f"sqlite:///{tmp_path / 'w.sqlite3'}"))

    async def start_and_stop() -> None:
        async with lifespan(app):
            assert app.state.storage is not None  # the start-up does not wait for the compile
            thread = app.state.warm_up
            assert thread.daemon and thread.name == "waypath-numba-warm-up"
            thread.join(timeout=300)
            assert not thread.is_alive()

    asyncio.run(start_and_stop())
    assert _astar._WARM.is_set()
    assert _profile_kernel.plan_two_state.signatures  # compiled (or loaded from the cache)
    assert _profile_kernel.solve_two_state.signatures
