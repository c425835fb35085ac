"""One wall-clock time budget type for every request (paths, plans, trajectories, arms).

A request starts one :class:`Budget` of ``seconds`` [s] when its work starts and
hands it down; every phase calls :meth:`Budget.check` with its own name, which
raises :class:`solvers.errors.SolverTimeout` (``loc = ("time_budget",)``) once
the budget is spent. ``hint`` ends the message with what the caller can change.
"""

from __future__ import annotations

import time

from solvers.errors import SolverTimeout

__all__ = ["Budget"]


class Budget:
    """Wall-clock budget of one request [s]; :meth:`check` raises when it is spent."""

    def __init__(self, seconds: float, hint: str = "") -> None:
        self.seconds = float(seconds)
        self.hint = hint
        self.started = time.perf_counter()
        self.deadline = self.started + self.seconds

    @property
    def remaining(self) -> float:
        """Seconds left (negative once spent)."""
        return self.deadline - time.perf_counter()

    @property
    def elapsed(self) -> float:
        """Seconds since the budget started."""
        return time.perf_counter() - self.started

    def check(self, phase: str) -> None:
        """Raise :class:`SolverTimeout` if the budget is spent, naming ``phase``."""
        if time.perf_counter() > self.deadline:
            advice = f"; {self.hint}" if self.hint else ""
            raise SolverTimeout(
                f"{phase} exceeded the time budget of {self.seconds:g} s per request "
                f"(time_budget){advice}",
                loc=("time_budget",),
                extras={"limit": self.seconds},
            )
