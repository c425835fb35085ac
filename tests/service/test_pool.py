"""The planner pool admits a bounded number of calls and refuses the rest cleanly."""

from __future__ import annotations

import asyncio
import threading

import pytest

from service.errors import Overloaded
from service.pool import PlannerPool


def test_pool_refuses_when_full() -> None:
    release = threading.Event()

    def slow() -> int:
        release.wait(5.0)
        return 1

    async def scenario() -> None:
        pool = PlannerPool(max_concurrent=1, queue_timeout=0.05)
        first = asyncio.ensure_future(pool.run(slow))
        await asyncio.sleep(0.01)
        assert pool.running == 1
        with pytest.raises(Overloaded, match="planner slots"):
            await pool.run(slow)
        release.set()
        assert await first == 1
        assert await pool.run(lambda: 2) == 2
        assert pool.running == 0

    asyncio.run(scenario())


def test_pool_counts_the_calls_that_wait() -> None:
    release = threading.Event()

    def slow() -> int:
        release.wait(5.0)
        return 1

    async def scenario() -> None:
        pool = PlannerPool(max_concurrent=1, queue_timeout=5.0)
        first = asyncio.ensure_future(pool.run(slow))
        await asyncio.sleep(0.01)
        second = asyncio.ensure_future(pool.run(slow))
        await asyncio.sleep(0.01)
        assert (pool.running, pool.waiting) == (1, 1)
        release.set()
        assert (await first, await second) == (1, 1)
        assert (pool.running, pool.waiting) == (0, 0)

    asyncio.run(scenario())
