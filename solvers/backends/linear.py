"""Exact solves of equality-constrained problems (square systems and KKT systems).

A formulation whose constraints fix the unknowns uniquely is a square linear
system; one with more unknowns than conditions and a quadratic objective is an
equality-constrained QP, solved exactly through its KKT system. Both are sparse
(polynomial coefficients couple only neighbouring segments) and go to SuperLU.
"""

from __future__ import annotations

import time
import warnings

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from numpy.typing import NDArray

from solvers.backends._result import SolveResult, SolveStatus

__all__ = ["solve_equality_qp", "solve_square"]

_NAME = "scipy-superlu"


def _solve(
    matrix: sp.spmatrix | sp.sparray, rhs: NDArray[np.float64]
) -> NDArray[np.float64] | None:
    """LU solve of the row-equilibrated system, with two steps of iterative refinement.

    Segment times that span decades put rows of very different sizes into one
    system (a via velocity came out 1.5e-8 off, relative, with segments of
    0.2 s and 6 000 s): rows are scaled to unit max-norm first, and two
    correction steps from the scaled residual recover digits the
    factorization lost.
    """
    a = sp.csr_matrix(matrix, dtype=float, copy=True)
    rows = np.repeat(np.arange(a.shape[0]), np.diff(a.indptr))
    size = np.zeros(a.shape[0])
    np.maximum.at(size, rows, np.abs(a.data))  # each row's largest entry
    scale = 1.0 / np.where(size > 0.0, size, 1.0)
    a.data *= scale[rows]
    a = a.tocsc()
    b = rhs * (scale[:, None] if rhs.ndim == 2 else scale)
    with warnings.catch_warnings():
        warnings.simplefilter("error", spla.MatrixRankWarning)
        try:
            lu = spla.splu(a)
        except (RuntimeError, spla.MatrixRankWarning):
            return None
    x = np.asarray(lu.solve(b), dtype=float)
    if not np.all(np.isfinite(x)):
        return None
    residual = b - a @ x
    for _ in range(2):
        refined = x + np.asarray(lu.solve(residual), dtype=float)
        again = b - a @ refined
        if not (np.all(np.isfinite(refined)) and np.abs(again).sum() < np.abs(residual).sum()):
            break
        x, residual = refined, again
    return x


def _residual(a: sp.spmatrix | sp.sparray, x: NDArray[np.float64], b: NDArray[np.float64]) -> float:
    r = a @ x - b
    return float(np.max(np.abs(r))) if r.size else 0.0


def _checked(
    a: sp.spmatrix | sp.sparray, x: NDArray[np.float64], b: NDArray[np.float64], elapsed: float
) -> SolveResult:
    """Accept ``x`` only if it meets ``a x = b`` to 1e-7 of the right-hand side's size."""
    res = _residual(a, x, b) if a.shape[0] else 0.0
    scale = 1.0 + (float(np.max(np.abs(b))) if b.size else 0.0)
    if res > 1e-7 * scale:
        return SolveResult(
            SolveStatus.NUMERICAL_ERROR,
            _NAME,
            residual=res,
            solve_time=elapsed,
            raw_status=f"residual {res:.3g}",
        )
    return SolveResult(
        SolveStatus.SOLVED, _NAME, x=x, residual=res, solve_time=elapsed, raw_status="solved"
    )


def solve_square(a: sp.spmatrix | sp.sparray, b: NDArray[np.float64]) -> SolveResult:
    """Solve ``a x = b`` for square ``a``; ``b`` may have several columns (one per joint)."""
    start = time.perf_counter()
    if a.shape[0] != a.shape[1]:
        raise ValueError(f"solve_square needs a square matrix, got {a.shape}")
    x = _solve(a, b)
    elapsed = time.perf_counter() - start
    if x is None:
        return SolveResult(SolveStatus.SINGULAR, _NAME, solve_time=elapsed, raw_status="singular")
    return _checked(a, x, b, elapsed)


def solve_equality_qp(
    hessian: sp.spmatrix | sp.sparray,
    linear: NDArray[np.float64],
    a: sp.spmatrix | sp.sparray,
    b: NDArray[np.float64],
) -> SolveResult:
    """Minimize ``1/2 x'Hx + f'x`` subject to ``A x = b`` through the KKT system.

    ``linear`` and ``b`` may have several columns (one problem per column with
    the same matrices). Singular KKT systems (redundant or conflicting
    conditions) are reported as :attr:`SolveStatus.SINGULAR`.
    """
    start = time.perf_counter()
    n = hessian.shape[0]
    kkt = sp.bmat([[hessian, a.T], [a, None]], format="csc")
    rhs = np.concatenate([-linear, b], axis=0)
    sol = _solve(kkt, rhs)
    elapsed = time.perf_counter() - start
    if sol is None:
        return SolveResult(SolveStatus.SINGULAR, _NAME, solve_time=elapsed, raw_status="singular")
    return _checked(a, sol[:n], b, elapsed)
