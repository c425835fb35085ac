"""Module-level planners for the pool tests (they must pickle by reference)."""

from __future__ import annotations

import os
import time

from solvers.errors import Infeasible


def slow(seconds: float) -> int:
    time.sleep(seconds)
    return os.getpid()


def refuse() -> None:
    raise Infeasible("blend_acceleration[1] = 20 is below 26.67", loc=("blend_acceleration", 1))


class Budgeted:
    """Anything with a ``time_budget`` gives the call its deadline."""

    def __init__(self, time_budget: float) -> None:
        self.time_budget = time_budget


def slow_with(budget: Budgeted, seconds: float) -> int:
    return slow(seconds)
