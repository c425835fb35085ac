"""The straight line in Cartesian space: position, orientation and distance to it.

The line runs from the start pose (``s = 0``) to the goal pose (``s = 1``):
``p(s) = p_0 + s (p_1 - p_0)``; the orientation follows the shorter arc,
``phi(s) = phi_0 + s wrap(phi_1 - phi_0)`` in the plane and
``slerp(q_0, q_1, s)`` in space.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from solvers.kinematics import Pose, matrix_to_quaternion, quaternion_to_matrix, slerp, wrap_angle

__all__ = ["CartesianLine", "describe_point"]

FloatArray = NDArray[np.float64]


def describe_point(point: ArrayLike) -> str:
    """Format a point as ``[x, y(, z)]`` with 4 significant digits."""
    return "[" + ", ".join(f"{v:.4g}" for v in np.asarray(point, dtype=float)) + "]"


@dataclass(frozen=True, eq=False)
class CartesianLine:
    """The segment from ``start`` to ``goal`` with the interpolated orientation."""

    start: Pose
    goal: Pose

    @property
    def length(self) -> float:
        """Length of the segment [m]."""
        return float(np.linalg.norm(self.goal.position - self.start.position))

    def position(self, s: ArrayLike) -> FloatArray:
        """Points ``p(s)``, shape ``(N, dim)`` for an array ``s``."""
        sv = np.atleast_1d(np.asarray(s, dtype=float))[:, None]
        return np.asarray(
            self.start.position + sv * (self.goal.position - self.start.position), dtype=float
        )

    def pose(self, s: float) -> Pose:
        """The pose at line parameter ``s`` in [0, 1]."""
        point = self.position(s)[0]
        a, b = self.start.orientation, self.goal.orientation
        if a is None or b is None:
            return Pose(point)
        if isinstance(a, float) and isinstance(b, float):
            return Pose(point, float(a + s * float(wrap_angle(b - a))))
        quat = slerp(matrix_to_quaternion(a), matrix_to_quaternion(b), s)
        return Pose(point, quaternion_to_matrix(quat))

    def distance_at(self, times: ArrayLike, points: ArrayLike) -> tuple[FloatArray, FloatArray]:
        """:meth:`distance`, in the shape of a ``DistanceFunction`` (the line does not move)."""
        return self.distance(points)

    def distance(self, points: ArrayLike) -> tuple[FloatArray, FloatArray]:
        """Distance of each point to the segment [m] and the parameter ``s`` of its foot."""
        p = np.atleast_2d(np.asarray(points, dtype=float))
        direction = self.goal.position - self.start.position
        length_sq = float(direction @ direction)
        rel = p - self.start.position
        if length_sq == 0.0:
            return np.linalg.norm(rel, axis=1), np.zeros(p.shape[0])
        s = np.clip(rel @ direction / length_sq, 0.0, 1.0)
        foot = self.start.position + s[:, None] * direction
        return np.linalg.norm(p - foot, axis=1), s
