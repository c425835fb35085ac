"""What runs inside a planner worker process (see :mod:`service.pool`).

Everything here is module-level so that it pickles by reference: the pool
sends ``(fn, args, kwargs)`` and gets back ``fn``'s return value or the
exception it raised. The worker's memory cap is set by :func:`initialize`;
``fault`` is a test-only planner (``WAYPATH_TEST_FAULTS=true``) that sleeps
past its deadline, exits, crashes or allocates, so the fault tests can attack
the pool through HTTP.
"""

from __future__ import annotations

import ctypes
import os
import resource
import signal
import time
import traceback
from collections.abc import Callable
from typing import Any, Literal

from solvers.errors import WaypathError

__all__ = ["Budget", "FaultKind", "PlannerError", "call", "fault", "initialize", "ping"]

FaultKind = Literal["sleep", "exit", "segfault", "memory", "raise"]


class PlannerError(Exception):
    """An unexpected exception in a planner, carried back as plain text (always picklable)."""

    def __init__(self, kind: str, message: str, trace: str) -> None:
        super().__init__(kind, message, trace)
        self.kind = kind
        self.message = message
        self.trace = trace

    def __str__(self) -> str:
        return f"{self.kind}: {self.message}"


def initialize(memory_mb: int) -> None:
    """Worker start: cap the address space at ``memory_mb`` MiB (0: no cap), ignore SIGINT.

    SIGINT goes to the whole process group when an operator presses Ctrl-C; the
    service stops its workers itself, after draining.
    """
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    if memory_mb > 0:
        limit = memory_mb * 1024 * 1024
        resource.setrlimit(resource.RLIMIT_AS, (limit, limit))


def ping() -> int:
    """A call that does nothing: the pool's readiness probe and the hop benchmark."""
    return os.getpid()


def call(fn: Callable[..., Any], args: tuple[Any, ...], kwargs: dict[str, Any]) -> Any:
    """Run one planner call; an unexpected exception comes back as :class:`PlannerError`.

    :class:`WaypathError` subclasses pickle with their evidence and pass as they
    are. Anything else (a bug, a ``MemoryError`` at the cap) may not pickle
    faithfully, so it is flattened to its type, message and traceback text.
    """
    try:
        return fn(*args, **kwargs)
    except WaypathError:
        raise
    except BaseException as exc:  # everything crosses back as text
        raise PlannerError(type(exc).__name__, str(exc), traceback.format_exc()) from None


class Budget:
    """A plain ``time_budget`` carrier: the pool reads a call's deadline from it."""

    def __init__(self, time_budget: float | None) -> None:
        self.time_budget = time_budget


def fault(
    kind: FaultKind, seconds: float = 0.0, megabytes: int = 0, budget: Budget | None = None
) -> dict[str, Any]:
    """Test-only planner: misbehave as ``kind`` says (never reachable unless enabled)."""
    if kind == "sleep":
        time.sleep(seconds)
    elif kind == "exit":
        os._exit(70)
    elif kind == "segfault":
        ctypes.string_at(0)
    elif kind == "memory":
        block = bytearray(megabytes * 1024 * 1024)
        return {"pid": os.getpid(), "allocated": len(block)}
    elif kind == "raise":
        raise RuntimeError("the test fault planner raised on purpose")
    return {"pid": os.getpid(), "slept": seconds}
