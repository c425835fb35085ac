"""The planner pool: worker processes, admission, deadlines, dead workers replaced."""

from __future__ import annotations

import asyncio
import os
from collections.abc import Awaitable, Callable

import pytest

from service import worker
from service.errors import Overloaded
from service.pool import PlannerPool, WorkerDied
from solvers.errors import Infeasible, SolverTimeout
from tests.service import _pool_planners as planners


def _with_pool(
    scenario: Callable[[PlannerPool], Awaitable[None]], workers: int = 1, **options: float
) -> None:
    async def main() -> None:
        pool = PlannerPool(
            workers,
            float(options.get("queue_timeout", 5.0)),
            float(options.get("solve_timeout", 5.0)),
            memory_mb=int(options.get("memory_mb", 0)),
        )
        await pool.warm(timeout=300)
        try:
            await scenario(pool)
        finally:
            await asyncio.to_thread(pool.close, 2.0)

    asyncio.run(main())


def test_calls_run_in_another_process_and_errors_keep_their_evidence() -> None:
    async def scenario(pool: PlannerPool) -> None:
        assert pool.ready
        assert await pool.run(worker.ping) != os.getpid()
        with pytest.raises(Infeasible) as caught:
            await pool.run(planners.refuse)
        assert caught.value.loc == ("blend_acceleration", 1)
        with pytest.raises(worker.PlannerError, match="RuntimeError"):
            await pool.run(worker.fault, "raise")

    _with_pool(scenario)


def test_pool_refuses_when_full_and_counts_waiting_calls() -> None:
    async def scenario(pool: PlannerPool) -> None:
        first = asyncio.ensure_future(pool.run(planners.slow, 1.0))
        await asyncio.sleep(0.05)
        assert pool.running == 1
        with pytest.raises(Overloaded, match="planner slots"):
            await pool.run(planners.slow, 0.0)
        assert pool.waiting == 0
        assert await first > 0
        assert pool.running == 0

    _with_pool(scenario, queue_timeout=0.05)


def test_a_call_past_its_deadline_is_killed_and_the_next_one_is_served() -> None:
    async def scenario(pool: PlannerPool) -> None:
        before = await pool.run(worker.ping)
        with pytest.raises(SolverTimeout, match=r"deadline of 0\.3 s") as caught:
            await pool.run(planners.slow_with, planners.Budgeted(0.3), 30.0)
        assert caught.value.extras["time_budget"] == 0.3
        after = await pool.run(worker.ping)
        assert after != before  # the worker was replaced
        with pytest.raises(SolverTimeout, match=r"deadline of 0\.5 s"):  # solve_timeout
            await pool.run(planners.slow, 30.0)

    _with_pool(scenario, solve_timeout=0.5)


@pytest.mark.parametrize("kind", ["exit", "segfault"])
def test_a_worker_that_dies_is_an_error_and_is_replaced(kind: str) -> None:
    async def scenario(pool: PlannerPool) -> None:
        with pytest.raises(WorkerDied, match="died"):
            await pool.run(worker.fault, kind)
        assert await pool.run(worker.ping) > 0

    _with_pool(scenario)


def test_the_memory_cap_stops_an_allocation() -> None:
    async def scenario(pool: PlannerPool) -> None:
        with pytest.raises(worker.PlannerError, match="MemoryError"):
            await pool.run(worker.fault, "memory", 0.0, 4096)
        small = await pool.run(worker.fault, "memory", 0.0, 16)
        assert small["allocated"] == 16 * 1024 * 1024

    _with_pool(scenario, memory_mb=2048)


def test_a_closure_runs_in_a_thread() -> None:
    async def scenario(pool: PlannerPool) -> None:
        assert await pool.run(lambda: os.getpid()) == os.getpid()

    _with_pool(scenario)


def test_two_calls_run_at_once_on_two_workers() -> None:
    async def scenario(pool: PlannerPool) -> None:
        pids = await asyncio.gather(pool.run(planners.slow, 0.5), pool.run(planners.slow, 0.5))
        assert len(set(pids)) == 2

    _with_pool(scenario, workers=2)
