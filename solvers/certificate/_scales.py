"""The request's own scale for each quantity, and the cap it puts on a check's tolerance.

A value computed from polynomial terms of size ``S`` is only known to about
``1e-16 S`` in double precision, so a check's tolerance grows with ``S``
(``docs/certificate.md``). That is honest only while ``S`` is comparable with what
the request itself asked for: a request whose terms are a thousand times larger
than its own positions (speeds a million times the move, segment durations
spanning many decades) cannot be certified to the base tolerance. Such a check
is held to ``CAP_FRACTION`` of the request's scale for its quantity instead, and
fails (``verification-failed``) if the answer is not that accurate.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from solvers._numba import numba

__all__ = ["CAP_FRACTION", "scales_from_points"]

#: Largest tolerance of a check, as a fraction of the request's scale for its quantity.
CAP_FRACTION = 1e-6


@numba.njit(cache=True)
def _over_power(x: float, dt: float, k: int) -> float:
    """``x / dt**k`` for x >= 0 and dt > 0, +inf where ``dt**k`` underflows to 0.

    A gap so short that its k-th power is below the smallest double makes the
    scale unbounded (no cap from the request), never a division by zero.
    """
    power = dt**k
    if power > 0.0:
        return x / power
    return np.inf if x > 0.0 else 0.0


@numba.njit(cache=True)
def scales_from_points(
    points: tuple[NDArray[np.float64], NDArray[np.int64], NDArray[np.int64], NDArray[np.float64]],
    limits: tuple[NDArray[np.int64], NDArray[np.float64]],
    positions: float,
    orders: int,
    duration: float,
) -> NDArray[np.float64]:
    """``R_d`` for d = 0 .. orders - 1 (each at least 1), from the promises alone.

    ``R_0``: the largest |promised position| (boundary positions, vias, finite
    position bounds). ``R_d`` (d >= 1): the largest of the promised values of
    order d, the finite limits of order d, ``range / dt^d`` (the largest spread
    of one joint's promised positions over the shortest gap ``dt`` between two
    promised times; the motion's duration if only one time is promised) and
    ``R_e / dt^(d - e)`` for 1 <= e < d.

    ``points``: the promised (times, joints, orders, values); ``limits``:
    orders and per-joint limits (L, dof); ``positions``: the largest
    finite |position bound| (0 if none); ``duration``: the fallback ``dt``.
    """
    times, joints, derivs, values = points
    limit_orders, bounds = limits
    out = np.ones(orders)
    out[0] = max(1.0, positions)
    dof = bounds.shape[1] if bounds.shape[0] else (joints.max() + 1 if joints.size else 1)
    low = np.full(max(dof, joints.max() + 1 if joints.size else 1), np.inf)
    high = np.full(low.size, -np.inf)
    for i in range(times.size):
        d = derivs[i]
        if d < orders:
            out[d] = max(out[d], abs(values[i]))
        if d == 0:
            low[joints[i]] = min(low[joints[i]], values[i])
            high[joints[i]] = max(high[joints[i]], values[i])
    for i in range(limit_orders.size):
        d = limit_orders[i]
        if d < orders:
            for j in range(bounds.shape[1]):
                if np.isfinite(bounds[i, j]):
                    out[d] = max(out[d], bounds[i, j])
    spread = 0.0
    for j in range(low.size):
        if high[j] >= low[j]:
            spread = max(spread, high[j] - low[j])
    ordered = np.sort(times)
    dt = np.inf
    for i in range(1, ordered.size):
        if ordered[i] > ordered[i - 1]:
            dt = min(dt, ordered[i] - ordered[i - 1])
    if not np.isfinite(dt):
        dt = duration if duration > 0.0 else 1.0
    for d in range(1, orders):
        out[d] = max(out[d], _over_power(spread, dt, d))
        for e in range(1, d):
            out[d] = max(out[d], _over_power(out[e], dt, d - e))
    return out
