"""Closed forms of the two-waypoint cubic and quintic (Hermite interpolation).

With one segment of duration ``T`` and ``dq = q1 - q0`` the end conditions fix
the coefficients directly (ascending powers of ``tau = t - t0``):

* cubic, end velocities ``v0, v1``: ``[q0, v0, 3 dq / T^2 - (2 v0 + v1) / T,
  -2 dq / T^3 + (v0 + v1) / T^2]``; at rest ``q0 + (3 s^2 - 2 s^3) dq``, ``s = tau / T``;
* quintic, end velocities ``v0, v1`` and accelerations ``a0, a1``:
  ``[q0, v0, a0 / 2, 10 dq / T^3 - (6 v0 + 4 v1) / T^2 - (3 a0 - a1) / (2 T),
  -15 dq / T^4 + (8 v0 + 7 v1) / T^3 + (3 a0 - 2 a1) / (2 T^2),
  6 dq / T^5 - 3 (v0 + v1) / T^4 + (a1 - a0) / (2 T^3)]``; at rest
  ``q0 + (10 s^3 - 15 s^4 + 6 s^5) dq``.

Zero end values add exact zeros, so a rest-to-rest answer carries the course's
coefficients bit for bit. Nothing here is trusted: the certificate checks the
same promises as for the general solve.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

__all__ = ["cubic_coefficients", "quintic_coefficients"]

FloatArray = NDArray[np.float64]


def _start(q0: FloatArray, v0: FloatArray, order: int) -> FloatArray:
    """Coefficient array (1, dof, order) with the start position and velocity in place."""
    c = np.empty((1, q0.size, order))
    c[0, :, 0] = q0
    c[0, :, 1] = v0
    return c


def cubic_coefficients(
    q0: FloatArray, q1: FloatArray, v0: FloatArray, v1: FloatArray, duration: float
) -> FloatArray:
    """Coefficients (1, dof, 4) of the cubic meeting positions and velocities at both ends."""
    t = float(duration)
    dq = q1 - q0
    c = _start(q0, v0, 4)
    c[0, :, 2] = 3.0 * dq / t**2 - (2.0 * v0 + v1) / t
    c[0, :, 3] = -2.0 * dq / t**3 + (v0 + v1) / t**2
    return c


def quintic_coefficients(
    q0: FloatArray,
    q1: FloatArray,
    v0: FloatArray,
    v1: FloatArray,
    a0: FloatArray,
    a1: FloatArray,
    duration: float,
) -> FloatArray:
    """Coefficients (1, dof, 6) of the quintic meeting q, dq/dt and d2q/dt2 at both ends."""
    t = float(duration)
    dq = q1 - q0
    c = _start(q0, v0, 6)
    c[0, :, 2] = 0.5 * a0
    c[0, :, 3] = 10.0 * dq / t**3 - (6.0 * v0 + 4.0 * v1) / t**2 - (3.0 * a0 - a1) / (2.0 * t)
    c[0, :, 4] = (
        -15.0 * dq / t**4 + (8.0 * v0 + 7.0 * v1) / t**3 + (3.0 * a0 - 2.0 * a1) / (2.0 * t**2)
    )
    c[0, :, 5] = 6.0 * dq / t**5 - 3.0 * (v0 + v1) / t**4 + (a1 - a0) / (2.0 * t**3)
    return c
