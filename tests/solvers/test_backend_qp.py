"""The OSQP wrapper: x only when solved, and only when it is feasible and stationary."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.sparse as sp

from solvers.backends import SolveStatus
from solvers.backends.qp import QuadraticProgram, solve_qp


def _projection(target: list[float], bound: float) -> QuadraticProgram:
    """min 1/2 |x - target|^2  s.t.  x <= bound (elementwise)."""
    n = len(target)
    return QuadraticProgram(sp.eye(n), -np.asarray(target), G=sp.eye(n), h=np.full(n, bound))


def test_active_bound_is_met_to_the_tolerance() -> None:
    result = solve_qp(_projection([2.0, -1.0, 0.5], 1.0))
    assert result.found and result.x is not None
    np.testing.assert_allclose(result.x, [1.0, -1.0, 0.5], atol=1e-7)
    assert result.residual is not None and result.residual <= 1e-6


def test_infeasible_qp_has_no_x() -> None:
    g = sp.csc_matrix(np.array([[1.0], [-1.0]]))  # x <= 0 and x >= 1
    result = solve_qp(QuadraticProgram(sp.eye(1), np.zeros(1), G=g, h=np.array([0.0, -1.0])))
    assert result.status is SolveStatus.INFEASIBLE
    assert not result.found and result.x is None


def test_unbounded_qp_is_reported() -> None:
    p = sp.csc_matrix((1, 1))  # min -x, x >= 0: no bound above
    result = solve_qp(QuadraticProgram(p, np.array([-1.0]), G=-sp.eye(1), h=np.zeros(1)))
    assert result.status is SolveStatus.UNBOUNDED and result.x is None


def test_an_answer_that_is_not_stationary_is_refused() -> None:
    # dual_tolerance 0 makes any rounding in P x + q + G'z count: the check must bite
    result = solve_qp(_projection([2.0, -1.0, 0.5], 1.0), dual_tolerance=0.0)
    assert result.status is SolveStatus.NOT_CONVERGED and result.x is None
    assert "dual residual" in result.raw_status


@pytest.mark.parametrize("target", [[0.2, 0.3], [2.0, 0.3]])
def test_solves_print_nothing(capfd: pytest.CaptureFixture[str], target: list[float]) -> None:
    # OSQP 1.x prints "Polishing not needed" from C for solves without an active set
    # (osqp/osqp#785) whatever `verbose` says; the wrapper does not polish
    assert solve_qp(_projection(target, 1.0)).found
    out, err = capfd.readouterr()
    assert out == "" and err == ""
