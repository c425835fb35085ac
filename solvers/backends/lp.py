"""Linear programs with HiGHS (through ``scipy.optimize.linprog``), wrapped once.

Used where a yes/no answer must be reliable: HiGHS is a simplex/interior-point
code that proves infeasibility, where a first-order QP method near the edge of
the feasible set may run out of iterations without deciding. ``linprog``
reports its outcome in ``status`` (0 solved, 1 iteration limit, 2 infeasible,
3 unbounded, 4 numerical trouble); this wrapper maps it to :class:`SolveStatus`
and checks the returned point itself.
"""

from __future__ import annotations

import time

import numpy as np
import scipy.sparse as sp
from numpy.typing import NDArray

from solvers.backends._result import SolveResult, SolveStatus

__all__ = ["solve_lp"]

_STATUS = {
    0: SolveStatus.SOLVED,
    1: SolveStatus.MAX_ITERATIONS,
    2: SolveStatus.INFEASIBLE,
    3: SolveStatus.UNBOUNDED,
    4: SolveStatus.NUMERICAL_ERROR,
}


def solve_lp(
    c: NDArray[np.float64],
    G: sp.spmatrix | sp.sparray | NDArray[np.float64],  # noqa: N803 - the standard LP names
    h: NDArray[np.float64],
    *,
    time_limit: float = 10.0,
    feasibility_tolerance: float = 1e-7,
) -> SolveResult:
    """``min c'x  s.t.  G x <= h`` (x free) with HiGHS; ``x`` only when solved."""
    from scipy.optimize import linprog

    start = time.perf_counter()
    out = linprog(
        c,
        A_ub=G,
        b_ub=h,
        bounds=(None, None),
        method="highs",
        options={"time_limit": float(time_limit), "primal_feasibility_tolerance": 1e-9},
    )
    elapsed = time.perf_counter() - start
    status = _STATUS.get(int(out.status), SolveStatus.NUMERICAL_ERROR)
    iterations = int(getattr(out, "nit", 0) or 0)
    if status is not SolveStatus.SOLVED or out.x is None or not np.all(np.isfinite(out.x)):
        if status is SolveStatus.SOLVED:
            status = SolveStatus.NUMERICAL_ERROR
        return SolveResult(
            status, "highs", iterations=iterations, solve_time=elapsed, raw_status=str(out.message)
        )
    x = np.asarray(out.x, dtype=float)
    residual = max(0.0, float(np.max(G @ x - h))) if np.size(h) else 0.0
    if residual > feasibility_tolerance:
        return SolveResult(
            SolveStatus.NOT_CONVERGED,
            "highs",
            residual=residual,
            iterations=iterations,
            solve_time=elapsed,
            raw_status=f"{out.message}, violation {residual:.3g}",
        )
    return SolveResult(
        SolveStatus.SOLVED,
        "highs",
        x=x,
        objective=float(out.fun),
        residual=residual,
        iterations=iterations,
        solve_time=elapsed,
        raw_status=str(out.message),
    )
