"""Independent property checks of a motion answer (numpy.polynomial, not the engine's code)."""

from __future__ import annotations

import numpy as np
from numpy.polynomial import polynomial as npoly

from solvers.certificate import Certificate
from solvers.trajectory import MotionResult, certify_motion
from solvers.trajectory.sampling import sample

TOL = 1e-9


def value(result: MotionResult, t: float, joint: int, derivative: int = 0) -> float:
    """q_joint^(derivative)(t) read straight from the coefficients (last segment owns t_M)."""
    traj = result.trajectory
    m = int(np.clip(np.searchsorted(traj.breakpoints, t, side="right") - 1, 0, traj.segments - 1))
    poly = traj.coefficients[m, joint]
    if derivative:
        poly = npoly.polyder(poly, derivative)
    return float(npoly.polyval(t - traj.breakpoints[m], poly))


def close(actual: float, expected: float, tol: float = TOL) -> bool:
    return abs(actual - expected) <= tol * max(1.0, abs(expected))


def check_motion(
    result: MotionResult,
    continuity: int,
    sample_rate: float = 7.0,
) -> Certificate:
    """Finite, certified, continuous to ``continuity``, samples equal the polynomial."""
    traj = result.trajectory
    assert np.all(np.isfinite(traj.coefficients)) and np.all(np.isfinite(traj.breakpoints))
    assert np.all(np.diff(traj.breakpoints) > 0)
    certificate = certify_motion(result).certificate
    assert certificate.ok
    assert result.promises.continuity_order == continuity
    h = np.diff(traj.breakpoints)
    for m in range(1, traj.segments):
        for j in range(traj.dof):
            for d in range(continuity + 1):
                left = npoly.polyval(h[m - 1], npoly.polyder(traj.coefficients[m - 1, j], d))
                right = traj.coefficients[m, j, d] * float(np.prod(np.arange(1, d + 1)))
                assert close(float(left), float(right)), (m, j, d, left, right)
    samples = sample(traj, sample_rate, 10**6)
    assert samples.t[-1] == traj.end_time
    for k in (0, samples.t.size // 2, samples.t.size - 1):
        for j in range(traj.dof):
            for d, rows in enumerate((samples.position, samples.velocity, samples.acceleration)):
                t = float(samples.t[k])
                assert close(float(rows[k, j]), value(result, t, j, d)), (k, j, d)
    return certificate


def peak(result: MotionResult, joint: int, derivative: int) -> float:
    """Largest |q^(derivative)| of a trajectory of degree <= 2 (extremes at piece ends)."""
    traj = result.trajectory
    best = 0.0
    h = np.diff(traj.breakpoints)
    for m in range(traj.segments):
        poly = npoly.polyder(traj.coefficients[m, joint], derivative)
        best = max(best, float(np.max(np.abs(npoly.polyval(np.array([0.0, h[m]]), poly)))))
    return best
