"""Exact rational evaluation of the returned polynomials (the fallback of the float kernels).

Every float is a rational number; :class:`fractions.Fraction` turns each
coefficient and time into it exactly, so a value here is the exact value of the
returned answer at the exact point (``tau = t - t_m`` as rationals), rounded once
to the nearest double at the end. Used only where a float bound is not enough:
a check whose residual is within its error bound of its tolerance, or whose
error bound is not small against its tolerance (see ``docs/certificate.md``).
"""

from __future__ import annotations

import math
from fractions import Fraction

import numpy as np
from numpy.typing import NDArray

__all__ = ["exact_value", "local_time"]


def local_time(breakpoints: NDArray[np.float64], segment: int, time: float) -> Fraction:
    """``time - t_segment`` exactly."""
    return Fraction(float(time)) - Fraction(float(breakpoints[segment]))


def exact_value(
    coefficients: NDArray[np.float64], segment: int, joint: int, derivative: int, tau: Fraction
) -> Fraction:
    """Exact ``q_joint^(derivative)`` of piece ``segment`` at local time ``tau``."""
    row = coefficients[segment, joint]
    total = Fraction(0)
    for k in range(row.size - 1, derivative - 1, -1):
        total = total * tau + Fraction(float(row[k])) * math.perm(k, derivative)
    return total
