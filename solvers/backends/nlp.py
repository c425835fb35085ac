"""CasADi/IPOPT, wrapped once.

IPOPT reports infeasibility only in ``stats()['return_status']``; a solve that
"returns" is not a success. This wrapper maps the status to
:class:`SolveStatus` and returns ``x`` only for a real success.
"""

from __future__ import annotations

import time
from typing import Any

import numpy as np
from numpy.typing import NDArray

from solvers.backends._result import SolveResult, SolveStatus

__all__ = ["solve_nlp"]

_STATUS = {
    "Solve_Succeeded": SolveStatus.SOLVED,
    "Solved_To_Acceptable_Level": SolveStatus.SOLVED,
    "Infeasible_Problem_Detected": SolveStatus.INFEASIBLE,
    "Maximum_Iterations_Exceeded": SolveStatus.MAX_ITERATIONS,
    "Maximum_CpuTime_Exceeded": SolveStatus.TIME_LIMIT,
    "Maximum_WallTime_Exceeded": SolveStatus.TIME_LIMIT,
    "Diverging_Iterates": SolveStatus.UNBOUNDED,
    "Restoration_Failed": SolveStatus.NOT_CONVERGED,
    "Search_Direction_Becomes_Too_Small": SolveStatus.NOT_CONVERGED,
    "Error_In_Step_Computation": SolveStatus.NUMERICAL_ERROR,
    "Invalid_Number_Detected": SolveStatus.NUMERICAL_ERROR,
}


def solve_nlp(
    nlp: dict[str, Any],
    x0: NDArray[np.float64],
    *,
    lbx: NDArray[np.float64] | None = None,
    ubx: NDArray[np.float64] | None = None,
    lbg: NDArray[np.float64] | None = None,
    ubg: NDArray[np.float64] | None = None,
    time_limit: float = 10.0,
    max_iter: int = 3000,
    tol: float = 1e-10,
) -> SolveResult:
    """Solve the CasADi NLP ``{'x': ..., 'f': ..., 'g': ...}`` with IPOPT."""
    import casadi

    start = time.perf_counter()
    options: dict[str, Any] = {
        "print_time": False,
        "ipopt.print_level": 0,
        "ipopt.sb": "yes",
        "ipopt.tol": tol,
        "ipopt.max_iter": max_iter,
        "ipopt.max_wall_time": float(time_limit),
    }
    solver = casadi.nlpsol("waypath_nlp", "ipopt", nlp, options)
    args: dict[str, Any] = {"x0": x0}
    for key, value in (("lbx", lbx), ("ubx", ubx), ("lbg", lbg), ("ubg", ubg)):
        if value is not None:
            args[key] = value
    out = solver(**args)
    stats = solver.stats()
    elapsed = time.perf_counter() - start
    raw = str(stats.get("return_status", "unknown"))
    status = _STATUS.get(raw, SolveStatus.NUMERICAL_ERROR)
    iterations = int(stats.get("iter_count", 0))
    x = np.asarray(out["x"], dtype=float).ravel()
    if status is not SolveStatus.SOLVED or not np.all(np.isfinite(x)):
        if status is SolveStatus.SOLVED:
            status = SolveStatus.NUMERICAL_ERROR
        return SolveResult(
            status, "ipopt", iterations=iterations, solve_time=elapsed, raw_status=raw
        )
    return SolveResult(
        SolveStatus.SOLVED,
        "ipopt",
        x=x,
        objective=float(out["f"]),
        iterations=iterations,
        solve_time=elapsed,
        raw_status=raw,
    )
