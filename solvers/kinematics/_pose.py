"""Poses of the hand: positions, planar angles, unit quaternions ``[w, x, y, z]``.

A :class:`Pose` holds a position and, optionally, an orientation: an angle
[rad] for a planar arm, a rotation matrix for a spatial one. The task error
between two poses is ``[p_goal - p; rotation vector of R_goal R^T]`` (or the
wrapped angle difference in the plane), the quantity whose time derivative
the geometric Jacobian gives.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from solvers.kinematics._fk import frames, hand_pose, hand_pose_of_frames
from solvers.kinematics._robot import Robot, Task

__all__ = [
    "Pose",
    "matrix_to_quaternion",
    "pose_error",
    "quaternion_to_matrix",
    "rotation_vector",
    "slerp",
    "wrap_angle",
]

FloatArray = NDArray[np.float64]


def wrap_angle(angle: ArrayLike) -> FloatArray:
    """Angles wrapped into ``[-pi, pi)``."""
    a = np.asarray(angle, dtype=float)
    return np.asarray((a + math.pi) % (2.0 * math.pi) - math.pi, dtype=float)


def quaternion_to_matrix(quaternion: ArrayLike) -> FloatArray:
    """Rotation matrix of the unit quaternion ``[w, x, y, z]`` (normalized first)."""
    w, x, y, z = np.asarray(quaternion, dtype=float) / np.linalg.norm(quaternion)
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


def matrix_to_quaternion(rotation: ArrayLike) -> FloatArray:
    """Return the unit quaternion ``[w, x, y, z]`` (``w >= 0``) of a rotation matrix."""
    r = np.asarray(rotation, dtype=float)
    trace = float(np.trace(r))
    if trace > 0.0:
        s = 2.0 * math.sqrt(trace + 1.0)
        q = np.array(
            [0.25 * s, (r[2, 1] - r[1, 2]) / s, (r[0, 2] - r[2, 0]) / s, (r[1, 0] - r[0, 1]) / s]
        )
    else:
        i = int(np.argmax(np.diag(r)))
        j, k = (i + 1) % 3, (i + 2) % 3
        s = 2.0 * math.sqrt(max(1.0 + r[i, i] - r[j, j] - r[k, k], 0.0))
        q = np.zeros(4)
        q[0] = (r[k, j] - r[j, k]) / s
        q[1 + i] = 0.25 * s
        q[1 + j] = (r[j, i] + r[i, j]) / s
        q[1 + k] = (r[k, i] + r[i, k]) / s
    q /= np.linalg.norm(q)
    return q if q[0] >= 0.0 else -q


def rotation_vector(rotation: ArrayLike) -> FloatArray:
    """Axis times angle of a rotation matrix (the matrix logarithm), angle in ``[0, pi]``."""
    r = np.asarray(rotation, dtype=float)
    q = matrix_to_quaternion(r)
    vec = q[1:]
    sin_half = float(np.linalg.norm(vec))
    if sin_half < 1e-300:
        return np.zeros(3)
    angle = 2.0 * math.atan2(sin_half, q[0])
    return np.asarray(vec / sin_half * angle, dtype=float)


def slerp(q0: ArrayLike, q1: ArrayLike, s: float) -> FloatArray:
    """Spherical linear interpolation of unit quaternions along the shorter arc, ``s`` in [0, 1]."""
    a = np.asarray(q0, dtype=float) / np.linalg.norm(q0)
    b = np.asarray(q1, dtype=float) / np.linalg.norm(q1)
    dot = float(a @ b)
    if dot < 0.0:
        b, dot = -b, -dot
    dot = min(dot, 1.0)
    omega = math.acos(dot)
    if omega < 1e-12:
        out = a + s * (b - a)
    else:
        out = (math.sin((1 - s) * omega) * a + math.sin(s * omega) * b) / math.sin(omega)
    return np.asarray(out / np.linalg.norm(out), dtype=float)


@dataclass(frozen=True, eq=False)
class Pose:
    """A hand pose: ``position`` (2 or 3) and ``orientation``.

    ``orientation`` is ``None`` (position only), a float angle [rad] for a
    planar arm, or a 3x3 rotation matrix for a spatial arm.
    """

    position: FloatArray
    orientation: float | FloatArray | None = None

    def describe(self) -> str:
        """Short human text of the pose, for error messages."""
        pos = "[" + ", ".join(f"{v:.4g}" for v in self.position) + "]"
        if self.orientation is None:
            return f"position {pos}"
        if isinstance(self.orientation, float):
            return f"position {pos}, orientation {self.orientation:.4g} rad"
        quat = "[" + ", ".join(f"{v:.4g}" for v in matrix_to_quaternion(self.orientation)) + "]"
        return f"position {pos}, orientation {quat}"

    @staticmethod
    def of(robot: Robot, q: ArrayLike, with_orientation: bool = True) -> Pose:
        """Return the hand pose of ``robot`` at configuration ``q`` (one configuration)."""
        position, orientation = hand_pose(robot, np.asarray(q, dtype=float))
        if not with_orientation:
            return Pose(position[0])
        if robot.planar:
            return Pose(position[0], float(orientation[0]))
        return Pose(position[0], np.asarray(orientation[0]))


def pose_error(robot: Robot, q: ArrayLike, target: Pose, task: Task) -> FloatArray:
    """Task error ``target - hand(q)`` in the rows of :func:`task_jacobian` (one configuration)."""
    return pose_error_of_frames(robot, frames(robot, np.asarray(q, dtype=float)), target, task)


def pose_error_of_frames(robot: Robot, f: FloatArray, target: Pose, task: Task) -> FloatArray:
    """:func:`pose_error` from the chain's frames ``f`` at the configuration (one)."""
    position, orientation = hand_pose_of_frames(robot, f)
    err = [np.asarray(target.position, dtype=float) - position[0]]
    if task is Task.POSE:
        if target.orientation is None:
            raise ValueError("a pose task needs a target orientation")
        if robot.planar:
            err.append(wrap_angle([float(target.orientation) - float(orientation[0])]))
        else:
            rel = np.asarray(target.orientation) @ orientation[0].T
            err.append(rotation_vector(rel))
    return np.concatenate(err)
