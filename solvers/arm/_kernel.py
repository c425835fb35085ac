"""Compiled (numba) pass/fail clearance test of one configuration, for the sampling planner.

The same lower bounds as :meth:`CollisionModel.batch_bounds` (bounding sphere of
each robot shape against the closed-form signed distance of its centre to each
obstacle, and sphere-sphere between links), with forward kinematics of the
joint chain, in one loop that stops at the first pair below the threshold.
It is the only implementation of this fast test; tests compare it with the
numpy bounds (which the proof uses) on random configurations.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from solvers._numba import numba

if TYPE_CHECKING:
    from solvers.arm._collision import CollisionModel

__all__ = ["clears", "warm_up"]

FloatArray = NDArray[np.float64]


@numba.njit(cache=True)
def _centres(
    q: FloatArray,
    origins: FloatArray,
    axes: FloatArray,
    prismatic: NDArray[np.bool_],
    frame: NDArray[np.int64],
    local: FloatArray,
) -> FloatArray:
    dof = q.size
    frames = np.zeros((dof + 1, 4, 4))
    for i in range(4):
        frames[0, i, i] = 1.0
    motion = np.eye(4)
    for i in range(dof):
        x, y, z = axes[i, 0], axes[i, 1], axes[i, 2]
        motion[:, :] = 0.0
        motion[3, 3] = 1.0
        if prismatic[i]:
            for r in range(3):
                motion[r, r] = 1.0
            motion[0, 3] = q[i] * x
            motion[1, 3] = q[i] * y
            motion[2, 3] = q[i] * z
        else:
            s, c = np.sin(q[i]), np.cos(q[i])
            t = 1.0 - c
            motion[0, 0] = c + x * x * t
            motion[0, 1] = x * y * t - z * s
            motion[0, 2] = x * z * t + y * s
            motion[1, 0] = y * x * t + z * s
            motion[1, 1] = c + y * y * t
            motion[1, 2] = y * z * t - x * s
            motion[2, 0] = z * x * t - y * s
            motion[2, 1] = z * y * t + x * s
            motion[2, 2] = c + z * z * t
        frames[i + 1] = frames[i] @ origins[i] @ motion
    out = np.empty((frame.size, 3))
    for k in range(frame.size):
        f = frames[frame[k]]
        for r in range(3):
            out[k, r] = (
                f[r, 0] * local[k, 0] + f[r, 1] * local[k, 1] + f[r, 2] * local[k, 2] + f[r, 3]
            )
    return out


@numba.njit(cache=True)
def _clears(
    q: FloatArray,
    origins: FloatArray,
    axes: FloatArray,
    prismatic: NDArray[np.bool_],
    frame: NDArray[np.int64],
    local: FloatArray,
    radius: FloatArray,
    env_shape: NDArray[np.int64],
    env_kind: NDArray[np.int64],
    env_rot_t: FloatArray,
    env_origin: FloatArray,
    env_dims: FloatArray,
    self_a: NDArray[np.int64],
    self_b: NDArray[np.int64],
    self_allowance: float,
    threshold: float,
) -> bool:
    centres = _centres(q, origins, axes, prismatic, frame, local)
    for k in range(env_shape.size):
        s = env_shape[k]
        p = np.empty(3)
        for r in range(3):
            p[r] = 0.0
            for j in range(3):
                p[r] += env_rot_t[k, r, j] * (centres[s, j] - env_origin[k, j])
        kind = env_kind[k]
        if kind == 0:  # box, half sizes
            outside = 0.0
            inside = -1e300
            for r in range(3):
                e = abs(p[r]) - env_dims[k, r]
                if e > 0.0:
                    outside += e * e
                inside = max(inside, e)
            d = np.sqrt(outside) + min(inside, 0.0)
        elif kind == 1:  # cylinder: radius, half height
            radial = np.sqrt(p[0] * p[0] + p[1] * p[1]) - env_dims[k, 0]
            axial = abs(p[2]) - env_dims[k, 1]
            d = np.sqrt(max(radial, 0.0) ** 2 + max(axial, 0.0) ** 2) + min(max(radial, axial), 0.0)
        else:  # sphere (2) or bounding sphere (3): radius
            d = np.sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]) - env_dims[k, 0]
        if d - radius[s] < threshold:
            return False
    for k in range(self_a.size):
        a, b = self_a[k], self_b[k]
        g0 = centres[a, 0] - centres[b, 0]
        g1 = centres[a, 1] - centres[b, 1]
        g2 = centres[a, 2] - centres[b, 2]
        if (
            np.sqrt(g0 * g0 + g1 * g1 + g2 * g2) - radius[a] - radius[b] + self_allowance
            < threshold
        ):
            return False
    return True


class FastCheck:
    """The compiled test bound to one collision model's arrays."""

    def __init__(self, model: CollisionModel) -> None:
        """Gather the chain, shapes and pair data of ``model`` (a :class:`CollisionModel`)."""
        arm = model.arm
        chain = arm.chain
        self.origins = np.ascontiguousarray(chain.origins)
        self.axes = np.ascontiguousarray(chain.axes)
        self.prismatic = np.array(chain.prismatic, dtype=np.bool_)
        self.frame = np.array([s.frame for s in arm.shapes], dtype=np.int64)
        self.local = np.array([s.shape.pose[:3, 3] for s in arm.shapes])
        self.radius = np.asarray(model.robot_radius, dtype=np.float64)
        pb = model.pair_bounds
        n = pb.count
        kind = np.full(n, 3, dtype=np.int64)
        dims = np.zeros((n, 3))
        dims[:, 0] = pb.bounding
        kind[pb.box] = 0
        dims[pb.box] = pb.half
        kind[pb.cylinder] = 1
        dims[pb.cylinder, 0] = pb.cyl_radius
        dims[pb.cylinder, 1] = pb.cyl_half
        kind[pb.sphere] = 2
        dims[pb.sphere, 0] = pb.sph_radius
        self.env_shape = np.asarray(model.env_shape, dtype=np.int64)
        self.env_kind = kind
        self.env_rot_t = np.ascontiguousarray(pb.rotation_t)
        self.env_origin = np.ascontiguousarray(pb.origin)
        self.env_dims = dims
        self.self_a = np.asarray(model.self_a, dtype=np.int64)
        self.self_b = np.asarray(model.self_b, dtype=np.int64)
        self.self_allowance = float(model.self_allowance)

    def __call__(self, q: FloatArray, threshold: float) -> bool:
        """Tell whether every pair's lower bound at ``q`` is at least ``threshold`` [m]."""
        return bool(
            _clears(
                np.ascontiguousarray(q, dtype=np.float64),
                self.origins,
                self.axes,
                self.prismatic,
                self.frame,
                self.local,
                self.radius,
                self.env_shape,
                self.env_kind,
                self.env_rot_t,
                self.env_origin,
                self.env_dims,
                self.self_a,
                self.self_b,
                self.self_allowance,
                float(threshold),
            )
        )


def clears(model: CollisionModel, q: FloatArray, threshold: float) -> bool:
    """One-off :class:`FastCheck` call (planners keep their own instance)."""
    return FastCheck(model)(q, threshold)


def warm_up() -> None:
    """Compile (or load) the kernel on a one-joint chain with one box and one self pair."""
    _clears(
        np.zeros(1),
        np.eye(4)[None].copy(),
        np.array([[0.0, 0.0, 1.0]]),
        np.zeros(1, dtype=np.bool_),
        np.array([1, 1], dtype=np.int64),
        np.zeros((2, 3)),
        np.full(2, 0.1),
        np.array([0], dtype=np.int64),
        np.array([0], dtype=np.int64),
        np.eye(3)[None].copy(),
        np.zeros((1, 3)),
        np.ones((1, 3)),
        np.array([0], dtype=np.int64),
        np.array([1], dtype=np.int64),
        0.0,
        0.0,
    )
