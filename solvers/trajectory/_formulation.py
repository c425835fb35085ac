"""Build, then solve: linear conditions over polynomial coefficients.

A :class:`PolynomialFormulation` collects, for ``M`` segments of one degree and
``dof`` coordinates, conditions of the form ``d^k q_j / dt^k (segment end) = v``
and continuity of derivatives at interior knots, plus an optional objective
``sum_m int (d^r q / dt^r)^2 dt``. :meth:`build` returns a plain
:class:`LinearProblem`; :func:`solve_linear_problem` hands it to the exact
back-end (square system or KKT) and returns coefficients only when the
back-end says it solved.

Unknowns are scaled per segment, ``y_k = c_k h^k``, so that a condition row
does not mix ``h^0`` and ``h^7``; rows are scaled by ``h^d``.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp
from numpy.typing import ArrayLike, NDArray

from solvers.backends import SolveResult, SolveStatus
from solvers.backends.linear import solve_equality_qp, solve_square
from solvers.errors import Infeasible, SolverFailed
from solvers.trajectory._ppoly import PiecewisePolynomial

__all__ = [
    "LinearProblem",
    "PolynomialFormulation",
    "equality_rows",
    "solve_linear_problem",
    "unscale_coefficients",
]

FloatArray = NDArray[np.float64]


@dataclass
class _Row:
    entries: dict[int, float]
    values: FloatArray  # (dof,), NaN = this row does not apply to that coordinate
    label: str


@dataclass
class LinearProblem:
    """A formulation ready for a back-end; one column of ``rhs`` per coordinate."""

    durations: FloatArray
    degree: int
    dof: int
    rows: list[_Row]
    hessian: sp.csc_matrix | None
    labels: list[str] = field(default_factory=list)

    @property
    def unknowns(self) -> int:
        """Scaled coefficients per coordinate: M (degree + 1)."""
        return self.durations.size * (self.degree + 1)


class PolynomialFormulation:
    """Conditions on ``M`` polynomial segments of degree ``degree`` for ``dof`` coordinates."""

    def __init__(self, durations: ArrayLike, degree: int, dof: int) -> None:
        self.durations = np.asarray(durations, dtype=float)
        if self.durations.ndim != 1 or self.durations.size == 0 or np.any(self.durations <= 0):
            raise ValueError("durations must be a non-empty 1-D array of positive numbers")
        self.degree = int(degree)
        self.dof = int(dof)
        self._rows: list[_Row] = []
        self._objective: int | None = None

    @property
    def segments(self) -> int:
        """M."""
        return int(self.durations.size)

    def _block(self, segment: int, at_end: bool, derivative: int) -> dict[int, float]:
        base = segment * (self.degree + 1)
        s = 1.0 if at_end else 0.0
        out: dict[int, float] = {}
        for k in range(derivative, self.degree + 1):
            coef = math.perm(k, derivative) * (s ** (k - derivative) if k > derivative else 1.0)
            if coef != 0.0:
                out[base + k] = coef
        return out

    def set_value(
        self, segment: int, at_end: bool, derivative: int, values: ArrayLike, label: str = ""
    ) -> None:
        """Require ``d^derivative q / dt^derivative`` at the start/end of ``segment``.

        ``values`` holds one entry per coordinate; NaN leaves that coordinate free.
        """
        v = np.asarray(values, dtype=float).reshape(self.dof)
        h = float(self.durations[segment])
        self._rows.append(_Row(self._block(segment, at_end, derivative), v * h**derivative, label))

    def continuity(self, knot: int, derivative: int, label: str = "") -> None:
        """Equal ``derivative``-th derivatives on both sides of interior ``knot`` (1..M-1)."""
        if not 1 <= knot < self.segments:
            raise ValueError(f"knot {knot} is not interior")
        h_left = float(self.durations[knot - 1])
        h_right = float(self.durations[knot])
        scale = min(h_left, h_right) ** derivative
        entries: dict[int, float] = {}
        for idx, coef in self._block(knot - 1, True, derivative).items():
            entries[idx] = coef * scale / h_left**derivative
        for idx, coef in self._block(knot, False, derivative).items():
            entries[idx] = entries.get(idx, 0.0) - coef * scale / h_right**derivative
        self._rows.append(_Row(entries, np.zeros(self.dof), label))

    def minimize_derivative(self, order: int) -> None:
        """Objective: ``sum_m int_0^h_m (d^order q / dt^order)^2 dt``."""
        self._objective = int(order)

    def build(self) -> LinearProblem:
        """Freeze the conditions into a :class:`LinearProblem`."""
        hessian = None
        if self._objective is not None:
            hessian = self._hessian(self._objective)
        return LinearProblem(
            self.durations.copy(),
            self.degree,
            self.dof,
            list(self._rows),
            hessian,
            [r.label for r in self._rows],
        )

    def _hessian(self, r: int) -> sp.csc_matrix:
        n = self.degree + 1
        blocks = []
        for h in self.durations:
            block = np.zeros((n, n))
            for a in range(r, n):
                for b in range(r, n):
                    p = a + b - 2 * r
                    # in scaled unknowns y_k = c_k h^k: int_0^1 ... ds * h^(1 - 2r)
                    block[a, b] = (
                        2.0 * math.perm(a, r) * math.perm(b, r) / (p + 1) * h ** (1 - 2 * r)
                    )
            blocks.append(block)
        return sp.csc_matrix(sp.block_diag(blocks))


def _unscale(problem: LinearProblem, y: FloatArray) -> FloatArray:
    """Scaled unknowns (M (K), dof) -> coefficients (M, dof, K)."""
    k = problem.degree + 1
    m = problem.durations.size
    y = y.reshape(m, k, problem.dof)
    powers = problem.durations[:, None] ** np.arange(k)[None, :]
    return np.transpose(y / powers[:, :, None], (0, 2, 1))


def solve_linear_problem(
    problem: LinearProblem, breakpoints: ArrayLike
) -> tuple[PiecewisePolynomial, SolveResult]:
    """Solve exactly (square system, or KKT when an objective is set).

    Coordinates whose rows coincide are solved together (one factorization,
    several right-hand sides). Raises :class:`Infeasible` when the conditions
    are contradictory or redundant, :class:`SolverFailed` on numerical failure.
    """
    n = problem.unknowns
    groups: dict[tuple[bool, ...], list[int]] = {}
    for j in range(problem.dof):
        mask = tuple(bool(np.isfinite(r.values[j])) for r in problem.rows)
        groups.setdefault(mask, []).append(j)
    y = np.zeros((n, problem.dof))
    results: list[SolveResult] = []
    for mask, joints in groups.items():
        rows = [r for r, keep in zip(problem.rows, mask, strict=True) if keep]
        a = sp.csc_matrix(_matrix(rows, n))
        b = np.array([[r.values[j] for j in joints] for r in rows]).reshape(len(rows), len(joints))
        if problem.hessian is None:
            if len(rows) != n:
                raise Infeasible(
                    f"the conditions fix {len(rows)} of {n} coefficients for joints {joints}; "
                    "give the missing velocities/accelerations, or choose a method with an "
                    "objective",
                    loc=("velocities",),
                )
            result = solve_square(a, b)
        else:
            result = solve_equality_qp(problem.hessian, np.zeros((n, len(joints))), a, b)
        results.append(result)
        if not result.found or result.x is None:
            if result.status is SolveStatus.SINGULAR:
                raise Infeasible(
                    f"the boundary and continuity conditions for joints {joints} are "
                    "contradictory or redundant (singular system)",
                    extras={"solver_status": result.raw_status},
                )
            raise SolverFailed(f"the exact solve failed: {result.raw_status}")
        y[:, joints] = np.asarray(result.x).reshape(n, len(joints))
    coefficients = _unscale(problem, y)
    worst = max(results, key=lambda r: r.residual or 0.0)
    return PiecewisePolynomial(np.asarray(breakpoints, dtype=float), coefficients), worst


def durations_to_breakpoints(start: float, durations: Sequence[float]) -> FloatArray:
    """Absolute breakpoints from a start time and segment durations."""
    return np.concatenate([[start], start + np.cumsum(np.asarray(durations, dtype=float))])


def equality_rows(problem: LinearProblem, joint: int) -> tuple[sp.csr_matrix, FloatArray]:
    """The conditions that apply to ``joint`` as ``A y = b`` over its scaled unknowns."""
    rows = [r for r in problem.rows if np.isfinite(r.values[joint])]
    a = _matrix(rows, problem.unknowns)
    return a, np.array([r.values[joint] for r in rows], dtype=float)


def _matrix(rows: Sequence[_Row], unknowns: int) -> sp.csr_matrix:
    """The rows' entries as a sparse matrix (one row per condition)."""
    data, ri, ci = [], [], []
    for i, row in enumerate(rows):
        for col, val in row.entries.items():
            ri.append(i)
            ci.append(col)
            data.append(val)
    return sp.csr_matrix((data, (ri, ci)), shape=(len(rows), unknowns))


def unscale_coefficients(problem: LinearProblem, scaled: FloatArray) -> FloatArray:
    """Scaled unknowns (M (degree+1), dof) -> local-time coefficients (M, dof, degree+1)."""
    return _unscale(problem, scaled)
