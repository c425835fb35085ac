"""Forward kinematics, the geometric Jacobian and singularity measures.

Everything is vectorized over a batch of configurations ``q`` of shape
``(N, dof)``: dense checks of a trajectory evaluate thousands of poses at once.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from solvers.kinematics._robot import Robot, Task

__all__ = [
    "frames",
    "hand_pose",
    "hand_transform",
    "jacobian",
    "manipulability",
    "min_singular_value",
    "task_jacobian",
]

FloatArray = NDArray[np.float64]


def _batch(robot: Robot, q: ArrayLike) -> FloatArray:
    arr = np.asarray(q, dtype=float)
    if arr.ndim == 1:
        arr = arr[None, :]
    if arr.ndim != 2 or arr.shape[1] != robot.dof:
        raise ValueError(f"expected configurations of {robot.dof} joints, got shape {arr.shape}")
    return arr


def frames(robot: Robot, q: ArrayLike) -> FloatArray:
    """Frames ``T_0 .. T_n`` of the chain in the base frame: shape ``(N, n+1, 4, 4)``."""
    qs = _batch(robot, q)
    if robot.chain is not None:
        return robot.chain.dh_frames(qs)
    count = qs.shape[0]
    out = np.empty((count, robot.dof + 1, 4, 4))
    current = np.broadcast_to(np.eye(4), (count, 4, 4)).copy()
    out[:, 0] = current
    for i, joint in enumerate(robot.joints):
        theta = np.full(count, joint.theta) if joint.prismatic else qs[:, i] + joint.theta
        d = qs[:, i] + joint.d if joint.prismatic else np.full(count, joint.d)
        ct, st = np.cos(theta), np.sin(theta)
        ca, sa = np.cos(joint.alpha), np.sin(joint.alpha)
        link = np.zeros((count, 4, 4))
        link[:, 0, 0] = ct
        link[:, 0, 1] = -st * ca
        link[:, 0, 2] = st * sa
        link[:, 0, 3] = joint.a * ct
        link[:, 1, 0] = st
        link[:, 1, 1] = ct * ca
        link[:, 1, 2] = -ct * sa
        link[:, 1, 3] = joint.a * st
        link[:, 2, 1] = sa
        link[:, 2, 2] = ca
        link[:, 2, 3] = d
        link[:, 3, 3] = 1.0
        current = current @ link
        out[:, i + 1] = current
    return out


def hand_transform(robot: Robot, q: ArrayLike) -> FloatArray:
    """Homogeneous transform of the hand: ``(4, 4)`` for one configuration, else ``(N, 4, 4)``."""
    single = np.asarray(q).ndim == 1
    t = frames(robot, q)[:, -1]
    return t[0] if single else t


def hand_pose(robot: Robot, q: ArrayLike) -> tuple[FloatArray, FloatArray]:
    """Hand position and orientation, batched: ``(N, 2|3)`` and ``(N,)`` angle or ``(N, 3, 3)``.

    A planar arm's orientation is the angle of its last link (``atan2`` of the
    rotation, in ``(-pi, pi]``); a spatial arm's is the rotation matrix.
    """
    t = frames(robot, q)[:, -1]
    if robot.planar:
        return t[:, :2, 3], np.arctan2(t[:, 1, 0], t[:, 0, 0])
    return t[:, :3, 3], t[:, :3, :3]


def jacobian(robot: Robot, q: ArrayLike) -> FloatArray:
    """Geometric Jacobian in the base frame: rows ``(v_x, v_y, v_z, w_x, w_y, w_z)``.

    Shape ``(N, 6, dof)``. Column ``i`` is ``[z_i x (p - o_i); z_i]`` for a
    revolute joint and ``[z_i; 0]`` for a prismatic one, where ``z_i``, ``o_i``
    are the axis and origin of frame ``i`` (the joint's axis) and ``p`` the hand.
    """
    f = frames(robot, q)
    hand = f[:, -1, :3, 3]
    out = np.zeros((f.shape[0], 6, robot.dof))
    for i in range(robot.dof):
        z = f[:, i, :3, 2]
        if robot.is_prismatic(i):
            out[:, :3, i] = z
        else:
            out[:, :3, i] = np.cross(z, hand - f[:, i, :3, 3])
            out[:, 3:, i] = z
    return out


def task_jacobian(robot: Robot, q: ArrayLike, task: Task) -> FloatArray:
    """Rows of the Jacobian that ``task`` controls, batched ``(N, m, dof)``.

    Planar: ``(v_x, v_y)`` for a position task, ``(v_x, v_y, w_z)`` for a pose.
    Spatial: ``(v_x, v_y, v_z)`` or all six rows.
    """
    j = jacobian(robot, q)
    if robot.planar:
        rows = [0, 1, 5] if task is Task.POSE else [0, 1]
    else:
        rows = list(range(6)) if task is Task.POSE else [0, 1, 2]
    return j[:, rows, :]


def manipulability(jac: FloatArray) -> FloatArray:
    """Yoshikawa's measure ``sqrt(det(J J^T))`` per Jacobian in the batch ``(N, m, n)``.

    Computed as the product of the singular values (equal for ``m <= n``), which
    stays accurate near a singularity where the determinant loses its digits.
    """
    return np.asarray(np.prod(np.linalg.svd(jac, compute_uv=False), axis=-1), dtype=float)


def min_singular_value(jac: FloatArray) -> FloatArray:
    """Smallest singular value of each Jacobian: zero exactly at a singularity."""
    return np.asarray(np.linalg.svd(jac, compute_uv=False)[..., -1], dtype=float)
