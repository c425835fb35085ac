"""The HiGHS LP wrapper: x only when solved, infeasibility mapped, residual measured."""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from solvers.backends import SolveStatus
from solvers.backends.lp import solve_lp


def test_feasible_lp_returns_the_optimum() -> None:
    # min -x - y  s.t.  x + y <= 1, x <= 0.75, y <= 0.75  ->  objective -1
    g = sp.csr_matrix([[1.0, 1.0], [1.0, 0.0], [0.0, 1.0]])
    result = solve_lp(np.array([-1.0, -1.0]), g, np.array([1.0, 0.75, 0.75]))
    assert result.found and result.x is not None
    assert result.objective is not None and abs(result.objective + 1.0) < 1e-12
    assert result.residual is not None and result.residual <= 1e-12


def test_infeasible_lp_has_no_x() -> None:
    g = np.array([[1.0], [-1.0]])  # x <= 0 and x >= 1
    result = solve_lp(np.zeros(1), g, np.array([0.0, -1.0]))
    assert result.status is SolveStatus.INFEASIBLE
    assert not result.found and result.x is None


def test_unbounded_lp_is_reported() -> None:
    result = solve_lp(np.array([-1.0]), np.array([[-1.0]]), np.array([0.0]))
    assert result.status is SolveStatus.UNBOUNDED and result.x is None
