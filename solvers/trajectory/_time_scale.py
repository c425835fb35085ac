"""The smallest time scale that passes a monotone feasibility test (bisection)."""

from __future__ import annotations

import math
from collections.abc import Callable

from solvers.errors import SolverFailed

__all__ = ["smallest_scale"]


def smallest_scale(
    test: Callable[[float], bool], guess: float, infeasible: float = 0.0, floor: float = 1e-3
) -> float:
    """Smallest ``s`` with ``test(s)`` for a monotone ``test`` (false, then true), to 0.1%.

    ``infeasible``: a scale known to fail (0: none known; then the search goes
    down from the guess, but not below ``floor / 3``).
    """
    hi = max(guess, infeasible * 1.05)
    for _ in range(60):
        if test(hi):
            break
        infeasible, hi = hi, hi * 1.5
    else:
        raise SolverFailed(f"no feasible time scale found up to {hi:.3g}")
    lo = infeasible
    if lo <= 0.0:
        lo = hi / 3.0
        while test(lo):
            if lo < floor:  # feasible far faster than any joint that matters: take it
                return lo
            hi, lo = lo, lo / 3.0
    while hi / lo - 1.0 > 1e-3:
        mid = math.sqrt(lo * hi)
        if test(mid):
            hi = mid
        else:
            lo = mid
    return hi
