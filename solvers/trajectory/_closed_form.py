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

__all__ = ["cubic_coefficients", "quintic_coefficients", "rest_to_rest_coefficients"]

FloatArray = NDArray[np.float64]


#: c2..c5 times T^2..T^5 from the rows (dq, v0 T, v1 T, a0 T^2, a1 T^2)
_QUINTIC = np.array(
    [
        [0.0, 0.0, 0.0, 0.5, 0.0],
        [10.0, -6.0, -4.0, -1.5, 0.5],
        [-15.0, 8.0, 7.0, 1.5, -1.0],
        [6.0, -3.0, -3.0, -0.5, 0.5],
    ]
)
#: c2, c3 times T^2, T^3 from the rows (dq, v0 T, v1 T)
_CUBIC = np.array([[3.0, -2.0, -1.0], [-2.0, 1.0, 1.0]])


def _hermite(
    positions: FloatArray,
    velocities: FloatArray,
    scaled: list[FloatArray],
    duration: float,
    weights: FloatArray,
) -> FloatArray:
    """Coefficients (1, dof, K) from the end ``positions`` (2, dof) and scaled end values.

    ``scaled`` holds the end velocities times ``T`` and accelerations times
    ``T^2`` (2, dof each), all in position units: one matrix product combines
    them with ``dq``, and ``T^k`` unscales. Zero end values add exact zeros.
    """
    k = weights.shape[0] + 2
    rows = np.empty((1 + 2 * len(scaled), positions.shape[1]))
    np.subtract(positions[1], positions[0], out=rows[0])
    for i, values in enumerate(scaled):
        rows[1 + 2 * i : 3 + 2 * i] = values
    c = np.empty((1, positions.shape[1], k))
    c[0, :, 0] = positions[0]
    c[0, :, 1] = velocities[0]
    t = float(duration)
    c[0, :, 2:] = (weights @ rows).T / np.array([t**p for p in range(2, k)])
    return c


def cubic_coefficients(
    positions: FloatArray, velocities: FloatArray, duration: float
) -> FloatArray:
    """Coefficients (1, dof, 4) of the cubic meeting the (2, dof) end positions and velocities."""
    return _hermite(positions, velocities, [velocities * duration], duration, _CUBIC)


def quintic_coefficients(
    positions: FloatArray, velocities: FloatArray, accelerations: FloatArray, duration: float
) -> FloatArray:
    """Coefficients (1, dof, 6) of the quintic meeting the (2, dof) end q, dq/dt and d2q/dt2."""
    t = float(duration)
    scaled = [velocities * t, accelerations * (t * t)]
    return _hermite(positions, velocities, scaled, t, _QUINTIC)


def rest_to_rest_coefficients(positions: FloatArray, duration: float, order: int) -> FloatArray:
    """Coefficients (1, dof, order) of the cubic (4) or quintic (6) at rest at both ends.

    The same numbers as :func:`cubic_coefficients` / :func:`quintic_coefficients`
    with zero end values (whose terms are exact zeros), without building them.
    """
    weights = (_CUBIC if order == 4 else _QUINTIC)[:, :1]
    t = float(duration)
    c = np.zeros((1, positions.shape[1], order))
    c[0, :, 0] = positions[0]
    dq = positions[1:] - positions[:1]
    c[0, :, 2:] = (weights @ dq).T / np.array([t**p for p in range(2, order)])
    return c
