"""Serial chains given joint by joint (as a URDF gives them), not by a DH table.

Joint ``i`` sits at ``origin_i`` (a fixed transform from the previous link's
frame, every fixed joint in between folded in) and moves the next link by a
rotation about (revolute) or a translation along (prismatic) its unit
``axis_i``, expressed in the joint's frame. ``tip`` is the fixed transform
from the last joint's link to the hand. ``link_frames`` gives the frame of
every moving link; ``dh_frames`` gives frames whose z axis is each joint's
axis, the convention :func:`solvers.kinematics.jacobian` reads.
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np
from numpy.typing import NDArray

__all__ = ["JointChain", "axis_rotation"]

FloatArray = NDArray[np.float64]


def axis_rotation(axis: FloatArray, angle: FloatArray) -> FloatArray:
    """Rotations about the unit ``axis`` by each ``angle`` [rad] (Rodrigues): ``(N, 3, 3)``."""
    x, y, z = (float(v) for v in axis)
    k = np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])
    s = np.sin(angle)[:, None, None]
    c = np.cos(angle)[:, None, None]
    return np.asarray(np.eye(3) + s * k + (1.0 - c) * (k @ k), dtype=float)


def _align_z(axis: FloatArray) -> FloatArray:
    """A rotation whose z column is ``axis``."""
    z = axis / np.linalg.norm(axis)
    helper = np.array([1.0, 0.0, 0.0]) if abs(z[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    x = np.cross(helper, z)
    x /= np.linalg.norm(x)
    return np.column_stack([x, np.cross(z, x), z])


@dataclass(frozen=True, eq=False)
class JointChain:
    """Joint origins ``(n, 4, 4)``, unit axes ``(n, 3)``, prismatic flags, tip ``(4, 4)``."""

    origins: FloatArray
    axes: FloatArray
    prismatic: tuple[bool, ...]
    tip: FloatArray

    @property
    def dof(self) -> int:
        """Number of moving joints."""
        return len(self.prismatic)

    def _rodrigues(self) -> tuple[FloatArray, FloatArray]:
        """Per joint, the cross-product matrix ``K`` of its axis and ``K^2`` (cached)."""
        cached = self.__dict__.get("_k")
        if cached is None:
            k = np.zeros((self.dof, 3, 3))
            for i, (x, y, z) in enumerate(self.axes):
                k[i] = [[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]]
            cached = (k, k @ k)
            object.__setattr__(self, "_k", cached)
        return cached

    def link_frames(self, q: FloatArray) -> FloatArray:
        """Frames of the base and of the link after each joint: ``(N, n+1, 4, 4)``."""
        count = q.shape[0]
        k, k2 = self._rodrigues()
        out = np.zeros((count, self.dof + 1, 4, 4))
        out[:, 0] = np.eye(4)
        s, c = np.sin(q), np.cos(q)
        motion = np.zeros((count, self.dof, 4, 4))
        motion[..., 3, 3] = 1.0
        eye = np.eye(3)
        for i in range(self.dof):
            if self.prismatic[i]:
                motion[:, i, :3, :3] = eye
                motion[:, i, :3, 3] = q[:, i, None] * self.axes[i]
            else:
                motion[:, i, :3, :3] = (
                    eye + s[:, i, None, None] * k[i] + (1.0 - c[:, i, None, None]) * k2[i]
                )
        current = out[:, 0]
        for i in range(self.dof):
            current = (current @ self.origins[i]) @ motion[:, i]
            out[:, i + 1] = current
        return out

    def dh_frames(self, q: FloatArray) -> FloatArray:
        """Frames whose z axis and origin are joint ``i``'s (last: the hand): ``(N, n+1, 4, 4)``.

        A revolute joint's rotation keeps its axis and the origin on it, so the
        moved link's frame rotated onto the axis serves; for a prismatic joint
        only the axis is read.
        """
        links = self.link_frames(q)
        out = np.empty_like(links)
        for i in range(self.dof):
            out[:, i] = links[:, i + 1]
            out[:, i, :3, :3] = links[:, i + 1, :3, :3] @ _align_z(self.axes[i])
        out[:, self.dof] = links[:, self.dof] @ self.tip
        return out

    def casadi_pose(self, q: ca.SX) -> tuple[ca.SX, ca.SX]:
        """Symbolic hand position and rotation (CasADi)."""
        t = ca.SX.eye(4)
        for i in range(self.dof):
            x, y, z = (float(v) for v in self.axes[i])
            motion = ca.SX.eye(4)
            if self.prismatic[i]:
                motion[:3, 3] = q[i] * ca.DM([x, y, z])
            else:
                k = ca.DM([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])
                motion[:3, :3] = ca.DM.eye(3) + ca.sin(q[i]) * k + (1 - ca.cos(q[i])) * (k @ k)
            t = ca.mtimes(ca.mtimes(t, ca.DM(self.origins[i])), motion)
        t = ca.mtimes(t, ca.DM(self.tip))
        return t[:3, 3], t[:3, :3]

    def offsets(self, lower: FloatArray, upper: FloatArray) -> FloatArray:
        """Per joint, the largest distance its origin can be from the previous one [m]."""
        out = np.array([float(np.linalg.norm(o[:3, 3])) for o in self.origins])
        for i in range(1, self.dof):
            if self.prismatic[i - 1]:
                out[i] += max(abs(lower[i - 1]), abs(upper[i - 1]))
        return out

    def reach_tail(self, lower: FloatArray, upper: FloatArray) -> FloatArray:
        """Per joint ``i``, a bound on the hand's distance from joint ``i``'s origin [m]."""
        steps = self.offsets(lower, upper)
        tail = float(np.linalg.norm(self.tip[:3, 3]))
        if self.prismatic[-1]:
            tail += max(abs(lower[-1]), abs(upper[-1]))
        out = np.zeros(self.dof)
        for i in range(self.dof - 1, -1, -1):
            out[i] = tail
            tail += steps[i]
        return out

    def reach(self, lower: FloatArray, upper: FloatArray) -> float:
        """A bound on the hand's distance from the base origin [m]."""
        return float(self.reach_tail(lower, upper)[0] + self.offsets(lower, upper)[0])
