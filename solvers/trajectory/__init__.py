"""Joint-space trajectories: the piecewise-polynomial type, the methods and the one way down.

What other packages use is exported here: :func:`solve` (plan, certify and
sample one :class:`TrajectorySpec`), :func:`plan_trajectory`, the result types
(:class:`MotionResult`, :class:`CertifiedMotion`, :func:`certify_motion`), the
input helpers (:func:`as_matrix`, :func:`resolve_times`), sampling and the
method registry (:data:`TRAJECTORY_METHODS`). Modules whose names start with an
underscore are this package's own.
"""

from solvers.trajectory._ppoly import PiecewisePolynomial, derivative_coefficients, taylor_shift
from solvers.trajectory.inputs import as_matrix, resolve_times
from solvers.trajectory.min_jerk import min_jerk_work
from solvers.trajectory.planner import plan_trajectory, solve
from solvers.trajectory.registry import (
    COMMON_FIELDS,
    LIMIT_DRIVEN,
    METHOD_FIELDS,
    TRAJECTORY_METHODS,
    refuse_unused_fields,
)
from solvers.trajectory.result import CertifiedMotion, MotionResult, certify_motion
from solvers.trajectory.sampling import Samples, sample, sample_times
from solvers.trajectory.spec import ToolVelocities, TrajectorySpec

__all__ = [
    "COMMON_FIELDS",
    "LIMIT_DRIVEN",
    "METHOD_FIELDS",
    "TRAJECTORY_METHODS",
    "CertifiedMotion",
    "MotionResult",
    "PiecewisePolynomial",
    "Samples",
    "ToolVelocities",
    "TrajectorySpec",
    "as_matrix",
    "certify_motion",
    "derivative_coefficients",
    "min_jerk_work",
    "plan_trajectory",
    "refuse_unused_fields",
    "resolve_times",
    "sample",
    "sample_times",
    "solve",
    "taylor_shift",
]
