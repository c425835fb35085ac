"""The planner pool: planner calls in worker processes, with hard deadlines.

Planner calls are CPU-bound and some run native code (IPOPT, OSQP, FCL, numba)
that a thread cannot stop. Each call therefore runs in a process of a pebble
:class:`~pebble.ProcessPool`:

- ``workers`` processes (default: the cores this process may use), forked
  from a fork server that imported :mod:`service.warm_worker` first, so every
  worker (a replacement too) starts with the solvers imported and the numba
  kernels loaded. :attr:`PlannerPool.ready` turns true once every worker has
  answered a ping; ``/readyz`` reports it.
- admission as before: at most ``workers`` calls at once; others wait up to
  ``queue_timeout`` seconds, then get 503 ``overloaded`` with ``Retry-After``.
- every call has a deadline (the request's ``time_budget`` or
  ``solve_timeout``). Planners get the budget and usually stop by themselves;
  a call still running ``grace`` seconds past it has its worker killed and
  replaced, and the client gets 422 ``solver-timeout``. A worker that dies
  (a segfault, the memory cap of ``memory_mb``) gives :class:`WorkerDied`
  (a 500 ``internal`` problem naming the request id) and is replaced.
- what crosses the boundary is pickled: the planner function by reference
  (module-level functions only), its arguments (pydantic models pickle as
  their field dicts, without re-validation) and its answer.

A function that cannot be pickled by reference (a lambda, a closure) runs in
a thread as before, without a hard deadline, and is logged once.
"""

from __future__ import annotations

import asyncio
import logging
import multiprocessing
import os
import time
from collections.abc import AsyncIterator, Callable
from concurrent.futures import CancelledError
from concurrent.futures import TimeoutError as FutureTimeout
from contextlib import asynccontextmanager
from typing import Any, ParamSpec, Protocol, TypeVar

from pebble import ProcessExpired, ProcessPool
from starlette.concurrency import run_in_threadpool

from service import worker
from service.errors import Overloaded
from service.logs import note_planner
from service.timing import phase, record
from solvers.errors import SolverTimeout, WaypathError

__all__ = ["PlannerPool", "WorkerDied", "available_cores"]

P = ParamSpec("P")
R = TypeVar("R")

log = logging.getLogger("waypath.pool")

#: Modules the fork server imports before it forks any worker.
_PRELOAD = ["service.warm_worker", "service.worker"]
#: One BLAS/OpenMP thread per worker: the pool itself is the parallelism.
_THREAD_VARIABLES = (
    "OMP_NUM_THREADS",
    "OPENBLAS_NUM_THREADS",
    "MKL_NUM_THREADS",
    "NUMBA_NUM_THREADS",
)


def available_cores() -> int:
    """The number of cores this process may run on."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # pragma: no cover - not Linux
        return max(1, os.cpu_count() or 1)


class _Gauge(Protocol):
    def inc(self, amount: float = 1) -> None: ...


class _NoGauge:
    def inc(self, amount: float = 1) -> None:
        """Nothing to count into."""


class WorkerDied(Exception):
    """The worker running a call died (signal, exit, memory cap): a 500 ``internal``."""

    def __init__(self, detail: str, exitcode: int | None) -> None:
        super().__init__(detail)
        self.detail = detail
        self.exitcode = exitcode


def _status_of(exc: BaseException) -> str:
    if isinstance(exc, SolverTimeout):
        return "timeout"
    if isinstance(exc, WaypathError):
        return type(exc).__name__
    if isinstance(exc, WorkerDied):
        return "died"
    if isinstance(exc, asyncio.CancelledError):
        return "cancelled"
    return "error"


def _by_reference(fn: Callable[..., Any]) -> bool:
    qualname = getattr(fn, "__qualname__", "<lambda>")
    return "<" not in qualname and getattr(fn, "__module__", None) not in (None, "__main__")


class PlannerPool:
    """Admission control in front of a pool of planner processes."""

    def __init__(
        self,
        workers: int,
        queue_timeout: float,
        solve_timeout: float = 20.0,
        *,
        memory_mb: int = 0,
        grace: float = 0.2,
    ) -> None:
        self.max_concurrent = workers if workers > 0 else available_cores()
        self._queue_timeout = queue_timeout
        self.solve_timeout = solve_timeout
        self.memory_mb = memory_mb
        self.grace = grace
        self._semaphore = asyncio.Semaphore(self.max_concurrent)
        self._pool: ProcessPool | None = None
        self._warned: set[str] = set()
        self.ready = False
        self._ready_event = asyncio.Event()
        self._running = 0
        self._waiting = 0
        self.running_gauge: _Gauge = _NoGauge()
        self.waiting_gauge: _Gauge = _NoGauge()
        self.replaced = 0

    @property
    def running(self) -> int:
        """Planner calls running now."""
        return self._running

    @running.setter
    def running(self, value: int) -> None:
        self.running_gauge.inc(value - self._running)
        self._running = value

    @property
    def waiting(self) -> int:
        """Planner calls waiting for a slot."""
        return self._waiting

    @waiting.setter
    def waiting(self, value: int) -> None:
        self.waiting_gauge.inc(value - self._waiting)
        self._waiting = value

    # -- life cycle ---------------------------------------------------------

    def start(self) -> None:
        """Start the worker processes (returns at once; :meth:`warm` waits for them)."""
        if self._pool is not None:
            return
        for name in _THREAD_VARIABLES:
            os.environ.setdefault(name, "1")
        context = multiprocessing.get_context("forkserver")
        context.set_forkserver_preload(_PRELOAD)
        self._pool = ProcessPool(
            max_workers=self.max_concurrent,
            initializer=worker.initialize,
            initargs=(self.memory_mb,),
            context=context,
        )

    async def warm(self, timeout: float = 600.0) -> None:
        """Start the pool and wait until every worker has answered a ping."""
        self.start()
        assert self._pool is not None
        pings = [
            asyncio.wrap_future(self._pool.schedule(worker.ping, timeout=timeout))
            for _ in range(self.max_concurrent)
        ]
        await asyncio.wait_for(asyncio.gather(*pings), timeout=timeout)
        self.ready = True
        self._ready_event.set()

    def close(self, drain_timeout: float = 5.0) -> None:
        """Stop the workers: let running calls end for ``drain_timeout`` s, then kill them."""
        pool, self._pool = self._pool, None
        self.ready = False
        if pool is None:
            return
        pool.close()
        try:
            pool.join(timeout=drain_timeout)
        except TimeoutError:
            log.warning("planner calls still running after %g s of drain: killed", drain_timeout)
            pool.stop()
            pool.join()

    # -- calls --------------------------------------------------------------

    def deadline_of(self, args: tuple[Any, ...], kwargs: dict[str, Any]) -> float:
        """The call's budget [s]: a ``time_budget`` among the arguments, capped by the setting."""
        budget = self.solve_timeout
        for value in (*args, *kwargs.values()):
            requested = getattr(value, "time_budget", None)
            if isinstance(requested, int | float) and requested > 0:
                budget = min(budget, float(requested))
        return budget

    async def _admit(self) -> None:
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

    async def run(self, fn: Callable[P, R], *args: P.args, **kwargs: P.kwargs) -> R:
        """Run ``fn(*args, **kwargs)`` in a worker once a slot is free, within its deadline.

        While the pool warms up (a cold numba cache), calls wait for it rather
        than for a slot: the queue timeout counts from the moment it is ready.
        """
        if self._pool is not None and not self.ready:
            await self._ready_event.wait()
        async with self._slot():
            if self._pool is None or not _by_reference(fn):
                self._warn_thread(fn)
                return await run_in_threadpool(fn, *args, **kwargs)
            return await self._in_worker(fn, args, kwargs)

    @asynccontextmanager
    async def _slot(self) -> AsyncIterator[None]:
        """One admitted call: a slot taken (or 503 ``overloaded``), counted while it runs."""
        with phase("queue"):
            await self._admit()
        self.running += 1
        try:
            yield
        finally:
            self.running -= 1
            self._semaphore.release()

    def run_inline(self, fn: Callable[P, R], *args: P.args, **kwargs: P.kwargs) -> R:
        """Run a call too small for the hop here, on the event loop: no slot, no hard deadline.

        Only for work bounded by its size to well under a millisecond (a
        closed-form two-waypoint trajectory, :func:`service.costs.runs_inline`);
        timed as the ``plan`` phase and logged like a pool call.
        """
        record("queue", 0.0)  # it waits for no slot
        started = time.perf_counter()
        try:
            result = fn(*args, **kwargs)
        except BaseException as exc:
            record("plan", time.perf_counter() - started)
            note_planner(
                status=_status_of(exc), seconds=round(time.perf_counter() - started, 6), inline=True
            )
            raise
        record("plan", time.perf_counter() - started)
        note_planner(status="ok", seconds=round(time.perf_counter() - started, 6), inline=True)
        return result

    async def run_in_thread(self, fn: Callable[P, R], *args: P.args, **kwargs: P.kwargs) -> R:
        """Run ``fn`` in a thread of this process, admitted like :meth:`run` (same slots).

        For work that needs this process's own objects (the storage, a session
        lock): short repairs whose arguments cannot cross a process boundary.
        It has no hard deadline; its planner keeps to its own budget.
        """
        async with self._slot():
            return await run_in_threadpool(fn, *args, **kwargs)

    async def _in_worker(
        self, fn: Callable[..., R], args: tuple[Any, ...], kwargs: dict[str, Any]
    ) -> R:
        assert self._pool is not None
        budget = self.deadline_of(args, kwargs)
        started = time.perf_counter()
        try:
            result: R = await self._wait(fn, args, kwargs, budget)
        except BaseException as exc:
            record("plan", time.perf_counter() - started)
            note_planner(status=_status_of(exc), seconds=round(time.perf_counter() - started, 6))
            raise
        record("plan", time.perf_counter() - started)
        note_planner(status="ok", seconds=round(time.perf_counter() - started, 6))
        return result

    async def _wait(
        self, fn: Callable[..., R], args: tuple[Any, ...], kwargs: dict[str, Any], budget: float
    ) -> R:
        assert self._pool is not None
        future = self._pool.schedule(
            worker.call, args=(fn, args, kwargs), timeout=budget + self.grace
        )
        try:
            # pebble checks deadlines every 0.1 s; the outer bound answers even if a kill lags
            result: R = await asyncio.wait_for(
                asyncio.shield(asyncio.wrap_future(future)), timeout=budget + self.grace + 0.25
            )
        except (FutureTimeout, TimeoutError) as exc:
            future.cancel()
            self.replaced += 1
            raise SolverTimeout(
                f"the planner call ran past its deadline of {budget:g} s "
                "(time_budget or solve_timeout) and was stopped",
                loc=("time_budget",),
                extras={"time_budget": budget},
            ) from exc
        except ProcessExpired as exc:
            self.replaced += 1
            raise WorkerDied(
                f"the planner process died (exit code {exc.exitcode}) and was replaced",
                exc.exitcode,
            ) from exc
        except asyncio.CancelledError:
            future.cancel()  # the client went away or the server stops: kill the call
            raise
        except CancelledError as exc:  # the pool was stopped under the call
            raise WorkerDied("the planner pool stopped during the call", None) from exc
        return result

    def _warn_thread(self, fn: Callable[..., Any]) -> None:
        name = getattr(fn, "__qualname__", repr(fn))
        if self._pool is not None and name not in self._warned:
            self._warned.add(name)
            log.warning(
                "planner %s is not module-level: it runs in a thread, no hard deadline", name
            )
