"""Robot models: serial chains described by a standard Denavit-Hartenberg table.

Joint ``i`` (0-based) moves frame ``i`` to frame ``i+1`` by the standard DH
transform ``T_i = Rz(theta_i) Tz(d_i) Tx(a_i) Rx(alpha_i)``. For a revolute
joint ``theta_i = q_i + theta_offset_i``; for a prismatic joint
``d_i = q_i + d_offset_i``. A planar arm of links ``l_1 .. l_n`` is the chain
with ``a_i = l_i`` and every other parameter zero; its hand moves in the
x-y plane and its orientation is the angle ``phi = q_1 + ... + q_n``.
"""

from __future__ import annotations

import enum
import functools
import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from solvers.errors import InvalidInput
from solvers.kinematics._chain import JointChain

__all__ = ["DHJoint", "JointLimits", "Robot", "Task"]

FloatArray = NDArray[np.float64]


class Task(enum.Enum):
    """What inverse kinematics must match: the hand's position only, or its full pose."""

    POSITION = "position"
    POSE = "pose"


@dataclass(frozen=True)
class DHJoint:
    """One row of a standard DH table: lengths [m], angles [rad]."""

    a: float
    alpha: float
    d: float
    theta: float
    prismatic: bool = False


@dataclass(frozen=True, eq=False)
class JointLimits:
    """Per-joint limits: position [rad or m], velocity [rad/s or m/s], acceleration [/s^2]."""

    lower: FloatArray
    upper: FloatArray
    velocity: FloatArray
    acceleration: FloatArray

    def __post_init__(self) -> None:
        arrays = [np.asarray(getattr(self, name), dtype=float) for name in self._fields()]
        n = arrays[0].size
        for name, arr in zip(self._fields(), arrays, strict=True):
            if arr.shape != (n,):
                raise InvalidInput(
                    f"joint limits: {name} has {arr.size} entries, expected {n}",
                    loc=("robot", "joint_limits"),
                )
            object.__setattr__(self, name, arr)
        for i in range(n):
            if not self.lower[i] < self.upper[i]:
                raise InvalidInput(
                    f"joint_limits.position[{i}] = [{self.lower[i]:g}, {self.upper[i]:g}] "
                    "is empty: the lower limit must be below the upper limit",
                    loc=("robot", "joint_limits", "position", i),
                )
            for name in ("velocity", "acceleration"):
                value = float(getattr(self, name)[i])
                if not value > 0.0:
                    raise InvalidInput(
                        f"joint_limits.{name}[{i}] = {value:g} must be positive",
                        loc=("robot", "joint_limits", name, i),
                    )

    @staticmethod
    def _fields() -> tuple[str, ...]:
        return ("lower", "upper", "velocity", "acceleration")

    def with_motion_limits(
        self, velocity: FloatArray | None, acceleration: FloatArray | None
    ) -> JointLimits:
        """Return these position limits with the velocity/acceleration limits replaced."""
        return JointLimits(
            self.lower,
            self.upper,
            self.velocity if velocity is None else np.asarray(velocity, dtype=float),
            self.acceleration if acceleration is None else np.asarray(acceleration, dtype=float),
        )

    def violation(
        self, q: FloatArray, slack: float = 0.0
    ) -> tuple[int, float, float, float] | None:
        """First joint outside its position limits: (joint, value, lower, upper), else ``None``."""
        for i, value in enumerate(np.asarray(q, dtype=float)):
            if value < self.lower[i] - slack or value > self.upper[i] + slack:
                return i, float(value), float(self.lower[i]), float(self.upper[i])
        return None


@dataclass(frozen=True, eq=False)
class Robot:
    """A serial arm: DH table (or a joint-by-joint ``chain``), joint limits, planar or not.

    A robot read from a URDF has ``chain`` set and ``joints`` empty; every
    kinematic function reads whichever is given.
    """

    name: str
    joints: tuple[DHJoint, ...]
    limits: JointLimits
    planar: bool = False
    chain: JointChain | None = None

    def __post_init__(self) -> None:
        if not self.joints and self.chain is None:
            raise InvalidInput("a robot needs at least one joint", loc=("robot",))
        if self.limits.lower.size != self.dof:
            raise InvalidInput(
                f"joint limits have {self.limits.lower.size} entries for {self.dof} joints",
                loc=("robot", "joint_limits"),
            )

    @property
    def dof(self) -> int:
        """Number of joints."""
        return self.chain.dof if self.chain is not None else len(self.joints)

    def is_prismatic(self, i: int) -> bool:
        """Tell whether joint ``i`` slides (else it turns)."""
        return self.chain.prismatic[i] if self.chain is not None else self.joints[i].prismatic

    @functools.cached_property
    def prismatic(self) -> NDArray[np.bool_]:
        """Per joint, whether it slides (read-only)."""
        out = np.array([self.is_prismatic(i) for i in range(self.dof)], dtype=bool)
        out.flags.writeable = False
        return out

    @functools.cached_property
    def dh_columns(self) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
        """The DH table's columns ``(theta, d, a, alpha)`` as arrays (offsets; read-only)."""
        columns = tuple(
            np.array([getattr(joint, name) for joint in self.joints], dtype=float)
            for name in ("theta", "d", "a", "alpha")
        )
        for column in columns:
            column.flags.writeable = False
        return columns  # type: ignore[return-value]

    @property
    def position_dim(self) -> int:
        """Coordinates of the hand's position: 2 for a planar arm, else 3."""
        return 2 if self.planar else 3

    @property
    def pose_dim(self) -> int:
        """Task coordinates of a full pose: 3 (x, y, phi) planar, 6 spatial."""
        return 3 if self.planar else 6

    def task_dim(self, task: Task) -> int:
        """Rows of the task Jacobian for ``task``."""
        return self.pose_dim if task is Task.POSE else self.position_dim

    def can_orient(self) -> bool:
        """Tell whether the arm has enough joints to control the hand's full pose."""
        return self.dof >= self.pose_dim

    def reach(self) -> float:
        """Bound the distance of the hand from the base origin [m] from above.

        Each joint moves the next frame by ``d_i`` along one axis and ``a_i``
        along a perpendicular one, so the hand is at most
        ``sum_i sqrt(a_i^2 + d_i^2)`` from the base (prismatic ``d`` at its
        largest magnitude within the limits).
        """
        if self.chain is not None:
            return self.chain.reach(self.limits.lower, self.limits.upper)
        total = 0.0
        for i, joint in enumerate(self.joints):
            d = abs(joint.d)
            if joint.prismatic:
                d = max(abs(joint.d + self.limits.lower[i]), abs(joint.d + self.limits.upper[i]))
            total += math.hypot(joint.a, d)
        return total

    def lever_arms(self) -> FloatArray:
        """Per joint, an upper bound on |d(hand position)/d q_i| [m/rad, or 1 for prismatic].

        A revolute joint moves the hand at ``|z_i x (p - o_i)| <= |p - o_i|``,
        at most the reach of the rest of the chain; a prismatic one at speed 1.
        """
        if self.chain is not None:
            tails = self.chain.reach_tail(self.limits.lower, self.limits.upper)
            return np.where(np.array(self.chain.prismatic), 1.0, tails)
        out = np.zeros(self.dof)
        tail = 0.0
        for i in range(self.dof - 1, -1, -1):
            joint = self.joints[i]
            d = abs(joint.d)
            if joint.prismatic:
                d = max(abs(joint.d + self.limits.lower[i]), abs(joint.d + self.limits.upper[i]))
            tail += math.hypot(joint.a, d)
            out[i] = 1.0 if joint.prismatic else tail
        return out

    @staticmethod
    def planar_arm(
        links: Sequence[float],
        limits: JointLimits | None = None,
        name: str = "planar",
    ) -> Robot:
        """Build a planar arm of revolute joints with the given link lengths [m]."""
        joints = tuple(DHJoint(a=float(length), alpha=0.0, d=0.0, theta=0.0) for length in links)
        return Robot(name, joints, limits or default_limits(joints), planar=True)


def default_limits(joints: Sequence[DHJoint]) -> JointLimits:
    """Defaults for a user-defined chain: revolute +-pi, 1 rad/s, 4 rad/s^2.

    A prismatic joint has no sensible default stroke; it must be given.
    """
    n = len(joints)
    for i, joint in enumerate(joints):
        if joint.prismatic:
            raise InvalidInput(
                f"robot.dh[{i}] is prismatic: give its stroke in joint_limits.position[{i}]",
                loc=("robot", "joint_limits", "position"),
            )
    return JointLimits(np.full(n, -math.pi), np.full(n, math.pi), np.full(n, 1.0), np.full(n, 4.0))
