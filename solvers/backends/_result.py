"""Our own result type for every numeric back-end.

Back-ends report success in their own words (OSQP's ``status_val``, IPOPT's
``return_status``, an exception from a factorization). Each wrapper maps them
to :class:`SolveStatus` once; callers read ``x`` only when ``found`` is true.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

__all__ = ["SolveResult", "SolveStatus"]


class SolveStatus(enum.Enum):
    """What a back-end said, in our words."""

    SOLVED = "solved"
    INFEASIBLE = "infeasible"
    UNBOUNDED = "unbounded"
    MAX_ITERATIONS = "max_iterations"
    TIME_LIMIT = "time_limit"
    SINGULAR = "singular"
    NUMERICAL_ERROR = "numerical_error"
    NOT_CONVERGED = "not_converged"


@dataclass(frozen=True)
class SolveResult:
    """Outcome of one back-end call.

    ``x`` is ``None`` unless the status is :attr:`SolveStatus.SOLVED` and every
    entry is finite; ``residual`` is the largest constraint violation measured
    by the wrapper on the returned ``x`` (not the back-end's own claim).
    """

    status: SolveStatus
    solver: str
    x: NDArray[np.float64] | None = None
    objective: float | None = None
    residual: float | None = None
    iterations: int | None = None
    solve_time: float = 0.0
    raw_status: str = ""
    extras: dict[str, object] = field(default_factory=dict)

    @property
    def found(self) -> bool:
        """True when a finite solution was returned with a success status."""
        return self.status is SolveStatus.SOLVED and self.x is not None
