"""Build, then solve: one joint's polynomial segments under derivative bounds (OSQP).

Unknowns are the formulation's scaled coefficients ``y_k = c_k h^k`` of each
segment, ``q(sigma) = sum y_k sigma^k`` with ``sigma = (t - t_m) / h`` in
``[0, 1]``, so ``d^r q / dt^r = h^-r d^r q / d sigma^r``. For every segment,
bounded derivative ``r`` and each of ``subintervals`` equal pieces of
``[0, 1]``, the Bernstein coefficients of ``d^r q / d sigma^r`` on that piece
are bounded by ``+-(1 - margin) L_r h^r``: by the convex-hull property the bound
then holds on the whole piece, so the whole continuous trajectory stays within
the limits (not only at constraint points).

The equality conditions (positions, boundary values, continuity) are
eliminated before OSQP sees the problem, so they hold to rounding; the small
``margin`` absorbs OSQP's tolerance on the inequalities, and the caller checks
the exact extrema afterwards.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
from numpy.typing import NDArray
from scipy.linalg import null_space

from solvers.backends import SolveResult, SolveStatus
from solvers.backends.lp import solve_lp
from solvers.backends.qp import QuadraticProgram, solve_qp
from solvers.errors import Infeasible
from solvers.trajectory._bernstein import subinterval_matrix
from solvers.trajectory._formulation import LinearProblem, equality_rows

__all__ = [
    "DerivativeBounds",
    "LimitedQP",
    "build_limited_qp",
    "limits_feasible",
    "solve_limited_qp",
]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class DerivativeBounds:
    """``|d^r q / dt^r| <= bounds[r]`` for one joint (only the orders present)."""

    bounds: dict[int, float]
    subintervals: int = 12
    margin: float = 1e-4


def _sigma_derivative(n: int, r: int) -> FloatArray:
    """(n - r + 1, n + 1): power coefficients -> those of the r-th sigma-derivative."""
    out = np.zeros((n - r + 1, n + 1))
    for k in range(r, n + 1):
        out[k - r, k] = math.perm(k, r)
    return out


def _bound_rows(
    problem: LinearProblem, limits: DerivativeBounds
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Rows ``G y <= h`` of the Bernstein bounds, and by how much each was tightened."""
    n = problem.degree
    width = n + 1
    blocks: list[FloatArray] = []
    rhs: list[FloatArray] = []
    slack: list[FloatArray] = []
    edges = np.linspace(0.0, 1.0, limits.subintervals + 1)
    for r, bound in sorted(limits.bounds.items()):
        if not math.isfinite(bound) or r > n:
            continue
        deriv = _sigma_derivative(n, r)
        local = np.vstack(
            [subinterval_matrix(n - r, lo, hi) @ deriv for lo, hi in itertools.pairwise(edges)]
        )
        for m, h in enumerate(problem.durations):
            block = np.zeros((local.shape[0], problem.unknowns))
            block[:, m * width : (m + 1) * width] = local
            full = bound * float(h) ** r
            blocks.extend([block, -block])
            rhs.extend([np.full(local.shape[0], (1.0 - limits.margin) * full)] * 2)
            slack.extend([np.full(local.shape[0], limits.margin * full)] * 2)
    if not blocks:
        return np.zeros((0, problem.unknowns)), np.zeros(0), np.zeros(0)
    return np.vstack(blocks), np.concatenate(rhs), np.concatenate(slack)


@dataclass(frozen=True)
class LimitedQP:
    """The reduced QP over ``z`` with ``y = particular + nullspace z`` (equalities exact).

    Rows of the bounds that do not depend on ``z`` are not passed on; if one of
    them is violated, ``contradicted`` is set and the problem is infeasible.
    """

    qp: QuadraticProgram
    particular: FloatArray
    nullspace: FloatArray
    slack: float = 0.0  # the smallest tightening of a (unit-norm) row by the margin
    contradicted: bool = False

    def coefficients(self, z: FloatArray) -> FloatArray:
        """Scaled coefficients ``y`` of a solution ``z``."""
        return self.particular + self.nullspace @ z


def _whitening(hessian: FloatArray) -> FloatArray:
    """``T`` with ``T' H T ~ I``: the variables in which OSQP sees a unit Hessian.

    The reduced Hessian of ``int (d^k q / dt^k)^2 dt`` in the scaled coefficients
    weighs segment ``m`` by ``h_m^(1 - 2k)``: with the segment-time ratios of free
    times (up to 10:1) and ``k = 4`` (snap) its condition number reaches ~1e7, and
    OSQP (first order) then runs out of iterations at any time scale. In whitened
    variables the objective is perfectly conditioned; eigenvalues below
    ``1e-12`` of the largest (a direction the objective does not see) are
    floored, so ``T`` stays invertible.
    """
    if hessian.size == 0:
        return np.eye(hessian.shape[0])
    values, vectors = np.linalg.eigh(hessian)
    top = float(values.max())
    if not top > 0.0:
        return np.eye(hessian.shape[0])
    return vectors / np.sqrt(np.maximum(values, 1e-12 * top))[None, :]


def build_limited_qp(problem: LinearProblem, joint: int, limits: DerivativeBounds) -> LimitedQP:
    """The QP of ``joint``: the formulation's objective and conditions, plus the bounds.

    The equality conditions are eliminated (least-norm particular solution and
    an orthonormal null-space basis), so they hold to rounding whatever OSQP's
    tolerance; OSQP sees only the Bernstein inequalities, scaled to unit norm,
    without the rows the null space does not reach (those would wreck OSQP's
    equilibration), in variables whitened by :func:`_whitening` (``nullspace`` is
    the orthonormal basis times ``T``).
    """
    if problem.hessian is None:
        raise ValueError("the formulation needs an objective")
    a, b = equality_rows(problem, joint)
    dense = a.toarray()
    particular, *_ = np.linalg.lstsq(dense, b, rcond=None)
    if not np.allclose(dense @ particular, b, rtol=1e-10, atol=1e-10 * (1.0 + np.abs(b).max())):
        raise Infeasible(
            f"joint {joint}: the boundary and continuity conditions are contradictory",
            extras={"joint": joint},
        )
    basis = null_space(dense)
    hessian = problem.hessian.toarray()
    g, h, slack = _bound_rows(problem, limits)
    reduced_h = h - g @ particular
    orthonormal_norms = np.linalg.norm(g @ basis, axis=1)
    constant = orthonormal_norms <= 1e-10 * np.maximum(np.linalg.norm(g, axis=1), 1e-300)
    contradicted = bool(np.any(reduced_h[constant] < -slack[constant]))
    keep = ~constant
    reduced_hessian = basis.T @ hessian @ basis
    basis = basis @ _whitening(0.5 * (reduced_hessian + reduced_hessian.T))
    reduced_g = g @ basis
    norms = np.linalg.norm(reduced_g, axis=1)
    qp = QuadraticProgram(
        sp.csc_matrix(basis.T @ hessian @ basis),
        basis.T @ (hessian @ particular),
        sp.csc_matrix(reduced_g[keep] / norms[keep, None]) if keep.any() else None,
        reduced_h[keep] / norms[keep] if keep.any() else None,
    )
    tightened = float(np.min(slack[keep] / norms[keep])) if keep.any() else 0.0
    return LimitedQP(qp, particular, basis, tightened, contradicted)


def solve_limited_qp(
    problem: LimitedQP, *, eps: float = 1e-5, max_iter: int = 20_000, time_limit: float = 10.0
) -> tuple[SolveResult, FloatArray | None]:
    """Solve with OSQP; on success also return the scaled coefficients ``y``.

    When the conditions leave no freedom (an empty null space) the unique
    solution is checked against the bounds instead.
    """
    if problem.contradicted:
        return SolveResult(SolveStatus.INFEASIBLE, "bounds on fixed coefficients"), None
    if problem.nullspace.shape[1] == 0:
        fixed = problem.particular
        return SolveResult(SolveStatus.SOLVED, "exact (no freedom)", x=fixed), fixed
    tolerance = max(1e-9, 0.5 * problem.slack)  # still inside the limits, by half the margin
    # OSQP may call it solved with a bound row violated by more than half the margin:
    # then once more to a 100x tighter eps (the caller still checks the exact extrema)
    for tolerance_eps in (eps, eps * 1e-2):
        result = solve_qp(
            problem.qp,
            eps=tolerance_eps,
            max_iter=max_iter,
            time_limit=time_limit,
            feasibility_tolerance=tolerance,
        )
        if result.status is not SolveStatus.NOT_CONVERGED:
            break
    if not result.found or result.x is None:
        return result, None
    return result, problem.coefficients(np.asarray(result.x, dtype=float))


def limits_feasible(problem: LimitedQP, *, time_limit: float = 10.0) -> bool:
    """Whether any ``y`` meets the conditions and the bounds (a HiGHS LP, objective zero).

    An LP stopped by ``time_limit`` [s] counts as not feasible: the caller's budget
    check then names the phase.
    """
    qp = problem.qp
    if problem.contradicted:
        return False
    if qp.h is None or qp.G is None or not qp.h.size or problem.nullspace.shape[1] == 0:
        return True
    return solve_lp(np.zeros(problem.nullspace.shape[1]), qp.G, qp.h, time_limit=time_limit).found
