"""Bernstein coefficients: linear bounds that hold on a whole interval.

A polynomial ``p(sigma) = sum a_i sigma^i`` on ``[0, 1]`` equals
``sum beta_j B_j^n(sigma)`` with ``beta = M_n a``; since the Bernstein basis is
non-negative and sums to one, ``min beta <= p(sigma) <= max beta`` on the whole
interval (convex-hull property). On a sub-interval ``[lo, hi]`` the same holds
after re-expanding ``p(lo + (hi - lo) tau)``; both maps are linear in ``a``, so
bounds on ``beta`` are linear constraints on the coefficients.
"""

from __future__ import annotations

import math
from functools import cache

import numpy as np
from numpy.typing import NDArray

__all__ = ["bernstein_matrix", "subinterval_matrix"]

FloatArray = NDArray[np.float64]


@cache
def _bernstein(n: int) -> FloatArray:
    out = np.zeros((n + 1, n + 1))
    for j in range(n + 1):
        for i in range(j + 1):
            out[j, i] = math.comb(j, i) / math.comb(n, i)
    out.setflags(write=False)
    return out


def bernstein_matrix(n: int) -> FloatArray:
    """``M_n`` (n+1, n+1): power coefficients on [0, 1] -> Bernstein coefficients."""
    return _bernstein(n)


def subinterval_matrix(n: int, lo: float, hi: float) -> FloatArray:
    """(n+1, n+1): power coefficients on [0, 1] -> Bernstein coefficients on ``[lo, hi]``."""
    width = hi - lo
    shift = np.zeros((n + 1, n + 1))
    for i in range(n + 1):  # sigma^i = (lo + width tau)^i
        for k in range(i + 1):
            shift[k, i] = math.comb(i, k) * lo ** (i - k) * width**k
    return bernstein_matrix(n) @ shift
