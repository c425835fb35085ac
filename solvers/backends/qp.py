"""OSQP through qpsolvers, wrapped once.

OSQP returns ``x ~ 2e9`` for an infeasible problem and qpsolvers warns rather
than raises; this wrapper maps OSQP's status string to :class:`SolveStatus`,
checks that ``x`` is finite and measures the constraint violation and the
stationarity residual itself.
"""

from __future__ import annotations

import time
import warnings

import numpy as np
import scipy.sparse as sp
from numpy.typing import NDArray

from solvers.backends._result import SolveResult, SolveStatus

__all__ = ["QuadraticProgram", "solve_qp"]

_STATUS = {
    "solved": SolveStatus.SOLVED,
    "solved inaccurate": SolveStatus.NOT_CONVERGED,
    "primal infeasible": SolveStatus.INFEASIBLE,
    "primal infeasible inaccurate": SolveStatus.INFEASIBLE,
    "dual infeasible": SolveStatus.UNBOUNDED,
    "dual infeasible inaccurate": SolveStatus.UNBOUNDED,
    "maximum iterations reached": SolveStatus.MAX_ITERATIONS,
    "run time limit reached": SolveStatus.TIME_LIMIT,
    "time limit reached": SolveStatus.TIME_LIMIT,
    "problem non convex": SolveStatus.NUMERICAL_ERROR,
    "interrupted": SolveStatus.TIME_LIMIT,
}


class QuadraticProgram:
    """``min 1/2 x'Px + q'x  s.t.  G x <= h,  A x = b,  lb <= x <= ub`` (sparse)."""

    def __init__(
        self,
        P: sp.spmatrix | sp.sparray,  # noqa: N803 - the standard QP names
        q: NDArray[np.float64],
        G: sp.spmatrix | sp.sparray | None = None,  # noqa: N803
        h: NDArray[np.float64] | None = None,
        A: sp.spmatrix | sp.sparray | None = None,  # noqa: N803
        b: NDArray[np.float64] | None = None,
        lb: NDArray[np.float64] | None = None,
        ub: NDArray[np.float64] | None = None,
    ) -> None:
        self.P = sp.csc_matrix(P)
        self.q = np.asarray(q, dtype=float)
        self.G = sp.csc_matrix(G) if G is not None else None
        self.h = None if h is None else np.asarray(h, dtype=float)
        self.A = sp.csc_matrix(A) if A is not None else None
        self.b = None if b is None else np.asarray(b, dtype=float)
        self.lb = lb
        self.ub = ub

    def violation(self, x: NDArray[np.float64]) -> float:
        """Largest constraint violation of ``x`` (0 when feasible)."""
        worst = 0.0
        if self.G is not None and self.h is not None and self.h.size:
            worst = max(worst, float(np.max(self.G @ x - self.h)))
        if self.A is not None and self.b is not None and self.b.size:
            worst = max(worst, float(np.max(np.abs(self.A @ x - self.b))))
        if self.lb is not None:
            worst = max(worst, float(np.max(self.lb - x)))
        if self.ub is not None:
            worst = max(worst, float(np.max(x - self.ub)))
        return max(worst, 0.0)


def solve_qp(
    problem: QuadraticProgram,
    *,
    time_limit: float = 10.0,
    eps: float = 1e-9,
    max_iter: int = 200_000,
    feasibility_tolerance: float = 1e-6,
    dual_tolerance: float = 1e-3,
) -> SolveResult:
    """Solve ``problem`` with OSQP; never returns an ``x`` that OSQP did not solve.

    Beyond OSQP's status, ``x`` must be finite, violate no constraint by more
    than ``feasibility_tolerance`` and satisfy stationarity
    ``|P x + q + A'y + G'z + z_box|_inf <= dual_tolerance max(1, |q|, |P x|)``
    (qpsolvers' dual residual; converged answers measure below 2e-5 of the scale).
    Polishing is off: OSQP 1.x prints "Polishing not needed" on stdout for every
    solve without active constraints whatever ``verbose`` says (osqp/osqp#785),
    and a polished answer can replace a converged one with a far worse one while
    the status stays "solved" (osqp/osqp#790); with ``eps = 1e-9`` the ADMM
    answer is already accurate.
    """
    import qpsolvers

    start = time.perf_counter()
    qp = qpsolvers.Problem(
        problem.P, problem.q, problem.G, problem.h, problem.A, problem.b, problem.lb, problem.ub
    )
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        solution = qpsolvers.solve_problem(
            qp,
            solver="osqp",
            eps_abs=eps,
            eps_rel=eps,
            max_iter=max_iter,
            time_limit=time_limit,
            polishing=False,
            verbose=False,
        )
    elapsed = time.perf_counter() - start
    info = solution.extras.get("info")
    raw = str(getattr(info, "status", "unknown"))
    iterations = getattr(info, "iter", None)
    status = _STATUS.get(raw, SolveStatus.NUMERICAL_ERROR)
    x = solution.x
    if status is SolveStatus.SOLVED and (x is None or not np.all(np.isfinite(x))):
        status = SolveStatus.NUMERICAL_ERROR
    if status is not SolveStatus.SOLVED or x is None:
        return SolveResult(
            status, "osqp", iterations=iterations, solve_time=elapsed, raw_status=raw
        )
    x = np.asarray(x, dtype=float)
    residual = problem.violation(x)
    scale = max(1.0, float(np.abs(problem.q).max(initial=0.0)))
    scale = max(scale, float(np.abs(problem.P @ x).max(initial=0.0)))
    stationarity = float(solution.dual_residual())
    refusal = None
    if residual > feasibility_tolerance:
        refusal = f"{raw}, violation {residual:.3g}"
    elif not stationarity <= dual_tolerance * scale:
        refusal = f"{raw}, dual residual {stationarity:.3g} (scale {scale:.3g})"
    if refusal is not None:
        return SolveResult(
            SolveStatus.NOT_CONVERGED,
            "osqp",
            residual=residual,
            iterations=iterations,
            solve_time=elapsed,
            raw_status=refusal,
        )
    objective = float(0.5 * x @ (problem.P @ x) + problem.q @ x)
    return SolveResult(
        SolveStatus.SOLVED,
        "osqp",
        x=x,
        objective=objective,
        residual=residual,
        iterations=iterations,
        solve_time=elapsed,
        raw_status=raw,
    )
