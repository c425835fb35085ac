"""Joint-space trajectories: the piecewise-polynomial type, formulations and methods."""

from solvers.trajectory._ppoly import PiecewisePolynomial, derivative_coefficients, taylor_shift

__all__ = ["PiecewisePolynomial", "derivative_coefficients", "taylor_shift"]
