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
    "hand_pose_of_frames",
    "hand_transform",
    "jacobian",
    "jacobian_of_frames",
    "manipulability",
    "min_singular_value",
    "task_jacobian",
    "task_jacobian_of_frames",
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
    """Frames ``T_0 .. T_n`` of the chain in the base frame: shape ``(N, n+1, 4, 4)``.

    Every link transform of the batch is built at once (a request's inverse
    kinematics calls this thousands of times on one configuration, where a
    loop of small array operations per joint cost most of its time); the
    chain product is one matrix product per joint.
    """
    qs = _batch(robot, q)
    if robot.chain is not None:
        return robot.chain.dh_frames(qs)
    count, dof = qs.shape
    prismatic = robot.prismatic
    theta0, d0, a, alpha = robot.dh_columns
    theta = theta0 + np.where(prismatic, 0.0, qs)
    d = d0 + np.where(prismatic, qs, 0.0)
    ct, st = np.cos(theta), np.sin(theta)
    ca, sa = np.cos(alpha), np.sin(alpha)
    link = np.zeros((count, dof, 4, 4))
    link[..., 0, 0] = ct
    link[..., 0, 1] = -st * ca
    link[..., 0, 2] = st * sa
    link[..., 0, 3] = a * ct
    link[..., 1, 0] = st
    link[..., 1, 1] = ct * ca
    link[..., 1, 2] = -ct * sa
    link[..., 1, 3] = a * st
    link[..., 2, 1] = sa
    link[..., 2, 2] = ca
    link[..., 2, 3] = d
    link[..., 3, 3] = 1.0
    out = np.empty((count, dof + 1, 4, 4))
    out[:, 0] = np.eye(4)
    for i in range(dof):
        np.matmul(out[:, i], link[:, i], out=out[:, i + 1])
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
    return hand_pose_of_frames(robot, frames(robot, q))


def hand_pose_of_frames(robot: Robot, f: FloatArray) -> tuple[FloatArray, FloatArray]:
    """:func:`hand_pose` from the chain's :func:`frames` ``f`` (computed once for several uses)."""
    t = f[:, -1]
    if robot.planar:
        return t[:, :2, 3], np.arctan2(t[:, 1, 0], t[:, 0, 0])
    return t[:, :3, 3], t[:, :3, :3]


def jacobian(robot: Robot, q: ArrayLike) -> FloatArray:
    """Geometric Jacobian in the base frame: rows ``(v_x, v_y, v_z, w_x, w_y, w_z)``.

    Shape ``(N, 6, dof)``. Column ``i`` is ``[z_i x (p - o_i); z_i]`` for a
    revolute joint and ``[z_i; 0]`` for a prismatic one, where ``z_i``, ``o_i``
    are the axis and origin of frame ``i`` (the joint's axis) and ``p`` the hand.
    """
    return jacobian_of_frames(robot, frames(robot, q))


def jacobian_of_frames(robot: Robot, f: FloatArray) -> FloatArray:
    """:func:`jacobian` from the chain's :func:`frames` ``f``."""
    dof = robot.dof
    z = f[:, :dof, :3, 2]  # (N, dof, 3)
    r = f[:, -1:, :3, 3] - f[:, :dof, :3, 3]  # hand - o_i
    prismatic = robot.prismatic
    out = np.zeros((f.shape[0], 6, dof))
    # z x r, component by component (np.cross costs more than the arithmetic on 3-vectors)
    linear = np.stack(
        [
            z[..., 1] * r[..., 2] - z[..., 2] * r[..., 1],
            z[..., 2] * r[..., 0] - z[..., 0] * r[..., 2],
            z[..., 0] * r[..., 1] - z[..., 1] * r[..., 0],
        ],
        axis=1,
    )  # (N, 3, dof)
    z_rows = z.transpose(0, 2, 1)
    out[:, :3, :] = np.where(prismatic, z_rows, linear)
    out[:, 3:, :] = np.where(prismatic, 0.0, z_rows)
    return out


def task_jacobian(robot: Robot, q: ArrayLike, task: Task) -> FloatArray:
    """Rows of the Jacobian that ``task`` controls, batched ``(N, m, dof)``.

    Planar: ``(v_x, v_y)`` for a position task, ``(v_x, v_y, w_z)`` for a pose.
    Spatial: ``(v_x, v_y, v_z)`` or all six rows.
    """
    return task_jacobian_of_frames(robot, frames(robot, q), task)


def task_jacobian_of_frames(robot: Robot, f: FloatArray, task: Task) -> FloatArray:
    """:func:`task_jacobian` from the chain's :func:`frames` ``f``."""
    j = jacobian_of_frames(robot, f)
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
