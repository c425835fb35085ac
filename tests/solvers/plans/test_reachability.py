"""The compiled TOPP-RA step against an independent LP solver, and the passes' guarantees."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.optimize import linprog

from solvers.trajectory import certify_motion
from solvers.trajectory._path_timing import _largest_b, _reachability, time_optimal_path
from solvers.trajectory._profiles import Limits1D


def _rows(rng: np.random.Generator, count: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Random rows ``alpha b + beta u <= bound`` of unit norm, feasible at ``b = u = 0``.

    The last row bounds ``b`` alone (a velocity limit), so the LP is bounded.
    """
    angle = rng.uniform(0.0, 2.0 * np.pi, count)
    alpha, beta = np.cos(angle), np.sin(angle)
    beta[rng.random(count) < 0.1] = 0.0  # some rows bound b alone
    alpha[-1], beta[-1] = 1.0, 0.0
    norm = np.hypot(alpha, beta)
    return alpha / norm, beta / norm, rng.uniform(0.01, 2.0, count)


def _lp_largest_b(
    alpha: np.ndarray, beta: np.ndarray, bound: np.ndarray, delta: float, reach: float
) -> float:
    """max b over (b, u): the rows, b >= 0 and 0 <= b + 2 delta u <= reach (HiGHS)."""
    a_ub = np.vstack([np.c_[alpha, beta], [1.0, 2.0 * delta], [-1.0, -2.0 * delta]])
    b_ub = np.r_[bound, reach, 0.0]
    lp = linprog([-1.0, 0.0], A_ub=a_ub, b_ub=b_ub, bounds=[(0, None), (None, None)])
    assert lp.status == 0, lp.message
    return float(lp.x[0])


@pytest.mark.parametrize("seed", range(40))
def test_largest_b_equals_the_lp_optimum(seed: int) -> None:
    rng = np.random.default_rng(seed)
    alpha, beta, bound = _rows(rng, int(rng.integers(2, 30)))
    delta, reach = float(rng.uniform(1e-3, 0.5)), float(rng.uniform(0.0, 3.0))
    ours = _largest_b(alpha, beta, bound, delta, reach)
    assert ours == pytest.approx(_lp_largest_b(alpha, beta, bound, delta, reach), abs=1e-9)
    # and it is admissible: some u meets every row at b = ours
    lp = linprog(
        [0.0],
        A_ub=np.r_[beta, 2.0 * delta, -2.0 * delta][:, None],
        b_ub=np.r_[bound - alpha * ours, reach - ours, ours] + 1e-9,
        bounds=[(None, None)],
    )
    assert lp.status == 0


def test_reachability_reports_an_empty_interval() -> None:
    # one interval whose rows demand u >= 1 while the end of the path demands b1 = 0 from b0 = 0
    alpha = np.array([[0.0, 0.0]])
    beta = np.array([[-1.0, 1.0]])
    bound = np.array([[-1.0, 2.0]])
    _b, _u, status, stuck, lower, upper = _reachability(alpha, beta, bound, np.array([0.5]))
    assert status == 1 and stuck == 0 and upper < lower


def test_time_optimal_path_keeps_its_limits_and_is_tight() -> None:
    rng = np.random.default_rng(7)
    waypoints = np.cumsum(rng.normal(size=(25, 2)), axis=0)
    limits = [Limits1D(velocity=0.7, acceleration=1.3), Limits1D(velocity=0.4, acceleration=2.0)]
    motion = time_optimal_path(waypoints, limits)
    assert certify_motion(motion).certificate.ok
    peaks_v, _ = motion.trajectory.max_abs(1)
    peaks_a, _ = motion.trajectory.max_abs(2)
    use = np.maximum(peaks_v / [0.7, 0.4], peaks_a / [1.3, 2.0])
    assert np.all(use <= 1.0 + 1e-9)
    assert np.max(use) > 0.99  # some limit is reached: the timing is not merely slow
