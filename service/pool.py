"""The planner pool: bounded concurrency for CPU-bound solver calls.

Planner calls are CPU-bound; running dozens at once on a small machine only
makes every request slow. :func:`run_planner` admits at most
``max_concurrent_solves`` calls at once, lets others wait up to
``queue_timeout`` seconds and answers 503 ``overloaded`` after that, so the
event loop (and ``/livez``) keeps answering under load.
"""

from __future__ import annotations

import asyncio
from collections.abc import Callable
from typing import ParamSpec, TypeVar

from starlette.concurrency import run_in_threadpool

from service.errors import Overloaded

__all__ = ["PlannerPool"]

P = ParamSpec("P")
R = TypeVar("R")


class PlannerPool:
    """Admission control in front of the thread pool."""

    def __init__(self, max_concurrent: int, queue_timeout: float) -> None:
        self._semaphore = asyncio.Semaphore(max_concurrent)
        self._queue_timeout = queue_timeout
        self.max_concurrent = max_concurrent
        self.running = 0
        self.waiting = 0

    async def run(self, fn: Callable[P, R], *args: P.args, **kwargs: P.kwargs) -> R:
        """Run ``fn(*args, **kwargs)`` in a worker thread once a slot is free."""
        self.waiting += 1
        try:
            await asyncio.wait_for(self._semaphore.acquire(), timeout=self._queue_timeout)
        except TimeoutError as exc:
            raise Overloaded(
                f"all {self.max_concurrent} planner slots stayed busy for "
                f"{self._queue_timeout:g} s (queue_timeout); retry later",
                extras={"retry_after": 1},
            ) from exc
        finally:
            self.waiting -= 1
        self.running += 1
        try:
            return await run_in_threadpool(fn, *args, **kwargs)
        finally:
            self.running -= 1
            self._semaphore.release()
