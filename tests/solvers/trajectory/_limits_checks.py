"""Shared checks for limit-driven answers: certificate, dense samples, exact extrema."""

from __future__ import annotations

import numpy as np

from solvers.trajectory import MotionResult, certify_motion


def check_limits(result: MotionResult, limits: dict[int, np.ndarray]) -> None:
    """Certificate ok with one limit check per joint and quantity; dense samples agree."""
    certified = certify_motion(result, strict=False)
    failures = certified.certificate.failures()
    assert certified.certificate.ok, failures[:3]
    traj = result.trajectory
    checks = [c for c in certified.certificate.checks if c.kind == "limit"]
    names = {1: "velocity", 2: "acceleration", 3: "jerk"}
    for d, bound in limits.items():
        mine = [c for c in checks if c.quantity == names[d]]
        assert sorted(c.joint for c in mine) == list(range(traj.dof))
        peaks, _ = traj.max_abs(d)
        assert np.all(peaks <= bound * (1 + 1e-9) + 1e-12), (d, peaks, bound)
        t = np.linspace(traj.start_time, traj.end_time, 4001)
        dense = np.abs(traj.evaluate(t, d)).max(axis=0)
        assert np.all(dense <= peaks * (1 + 1e-9) + 1e-12)
        assert np.all(dense <= bound * (1 + 1e-9) + 1e-12), (d, dense, bound)
