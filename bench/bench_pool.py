"""The planner pool: the cost of the process hop, two heavy calls at once, deadline overshoot.

* hop: the median time of ``pool.run(worker.ping)`` (a call that does nothing),
  and of a small real request (a 2-joint cubic through ``plan_request``)
  through the pool against the same call in the process: the difference is
  what the hop costs a small request (pickling the model there, the answer back).
* two at once: one CPU-heavy call (``min_jerk`` with free times, 5 waypoints x
  3 joints, about 0.8 s) alone, then two together on a 2-worker pool; the
  ratio of the wall times (target: at most 1.3 on two cores).
* deadline: a planner that sleeps past a 0.5 s budget; the time until the
  ``solver-timeout`` is raised, minus the budget (target: under 0.5 s).
"""

from __future__ import annotations

import asyncio
import os
import statistics
import time
from collections.abc import Awaitable, Callable
from typing import Any

from bench._report import target
from bench._timing import median_time
from schemas.trajectories import TrajectoryRequest
from service import worker
from service.adapters.trajectories import plan_request
from service.pool import PlannerPool
from solvers.errors import SolverTimeout

SMALL = {"method": "cubic", "waypoints": [[0.0, 0.0], [1.0, 0.5]], "times": [0.0, 1.0]}
HEAVY = {
    "method": "min_jerk",
    "waypoints": [[0.0, 0.0, 0.1], [1.0, 0.5, 0.2], [2.0, -1.0, 0.3], [1.5, 0.0, 0.1], [0.5] * 3],
    "limits": {"velocity": [1.0] * 3, "acceleration": [1.0] * 3, "jerk": [1.0] * 3},
}


async def _median(call: Callable[[], Awaitable[Any]], repeats: int) -> float:
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        await call()
        times.append(time.perf_counter() - start)
    return statistics.median(times)


async def _measure(quick: bool) -> list[tuple[str, str, str]]:
    repeats = 200 if quick else 1000
    pool = PlannerPool(2, 30.0, 30.0)
    await pool.warm()
    rows: list[tuple[str, str, str]] = []
    try:
        ping = await _median(lambda: pool.run(worker.ping), repeats)
        rows.append(("hop: empty call", f"{ping * 1e3:.3f} ms", "< 1 ms"))
        target("pool", "hop: an empty call, median", value=ping * 1e3, limit=1.0, unit="ms")
        small = TrajectoryRequest.model_validate(SMALL)
        through = await _median(lambda: pool.run(plan_request, small, 200_000), repeats // 2)
        direct = median_time(lambda: plan_request(small, 200_000), repeats // 2)
        rows.append(("small cubic, in process", f"{direct * 1e3:.3f} ms", ""))
        rows.append(("small cubic, through the pool", f"{through * 1e3:.3f} ms", ""))
        rows.append(("hop: small cubic overhead", f"{(through - direct) * 1e3:.3f} ms", "< 1 ms"))
        target(
            "pool",
            "hop: a small cubic through the pool minus in process, medians",
            value=(through - direct) * 1e3,
            limit=1.0,
            unit="ms",
        )
        heavy = TrajectoryRequest.model_validate(HEAVY)
        await pool.run(plan_request, heavy, 200_000)  # each worker's first call
        await asyncio.gather(*(pool.run(plan_request, heavy, 200_000) for _ in range(2)))
        ones, twos = [], []
        for _ in range(3 if quick else 5):
            start = time.perf_counter()
            await pool.run(plan_request, heavy, 200_000)
            ones.append(time.perf_counter() - start)
            start = time.perf_counter()
            await asyncio.gather(*(pool.run(plan_request, heavy, 200_000) for _ in range(2)))
            twos.append(time.perf_counter() - start)
        one, two = statistics.median(ones), statistics.median(twos)
        rows.append(("heavy min_jerk, one call", f"{one:.3f} s", ""))
        rows.append(("heavy min_jerk, two at once", f"{two:.3f} s", ""))
        rows.append(("two at once / one", f"{two / one:.2f}x", "<= 1.3x"))
        target(
            "pool",
            "two CPU-heavy calls at once vs one (2 cores, 2 workers)",
            value=two / one,
            limit=1.3,
            unit="x",
        )
        overshoots = []
        for _ in range(3):
            start = time.perf_counter()
            try:
                await pool.run(worker.fault, "sleep", 30.0, 0, worker.Budget(0.5))
            except SolverTimeout:
                overshoots.append(time.perf_counter() - start - 0.5)
        rows.append(("deadline 0.5 s: answer after", f"+{max(overshoots):.3f} s", "< +0.5 s"))
        target(
            "pool",
            "deadline 0.5 s: solver-timeout after the deadline, worst of 3",
            value=max(overshoots),
            limit=0.5,
            unit="s",
        )
        load = os.getloadavg()[0]
        rows.append(("machine load average (1 min) at the end", f"{load:.1f}", "(2 cores)"))
    finally:
        pool.close(2.0)
    return rows


def main(quick: bool = False) -> str:
    """The pool's figures as a Markdown table."""
    rows = asyncio.run(_measure(quick))
    lines = ["| measure | value | target |", "| --- | --- | --- |"]
    lines += [f"| {a} | {b} | {c} |" for a, b, c in rows]
    return "\n".join(lines)


if __name__ == "__main__":
    print(main())
