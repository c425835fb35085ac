"""An arm with collision geometry: a joint chain, its links' shapes and self-collision pairs.

Frame ``k`` (``0 <= k <= dof``) is the base for ``k = 0`` and the link moved by
joint ``k - 1`` otherwise. Every collision shape is attached to one frame
(links off the chain, such as fingers, are folded into the frame of their
chain ancestor at their ``fixed_joints`` values). ``lever[i]`` bounds how far
any point of a shape beyond joint ``i`` can move per unit of joint ``i``'s
motion: the largest distance from joint ``i``'s axis to such a point (a
configuration-independent bound from the joint offsets), or 1 for a
prismatic joint.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from solvers.arm._shapes import Shape
from solvers.kinematics import JointChain, Robot

__all__ = ["ArmModel", "LinkShape"]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True, eq=False)
class LinkShape:
    """A collision shape of link ``link``, attached to chain frame ``frame``."""

    link: str
    frame: int
    shape: Shape


@dataclass(frozen=True, eq=False)
class ArmModel:
    """A kinematic robot with its collision model and self-collision pairs."""

    robot: Robot
    joint_names: tuple[str, ...]
    base_link: str
    tip_link: str
    shapes: tuple[LinkShape, ...]
    self_pairs: tuple[tuple[int, int], ...] = ()
    disabled: frozenset[frozenset[str]] = field(default_factory=frozenset)
    lever: FloatArray = field(default_factory=lambda: np.zeros(0))

    def __post_init__(self) -> None:
        if self.lever.size == 0:
            object.__setattr__(self, "lever", self._levers())

    @property
    def chain(self) -> JointChain:
        """The joint chain (always set for an arm read from a URDF or a preset)."""
        assert self.robot.chain is not None
        return self.robot.chain

    @property
    def dof(self) -> int:
        """Moving joints."""
        return self.robot.dof

    @property
    def links(self) -> tuple[str, ...]:
        """Names of the links that have collision shapes, in order of first shape."""
        return tuple(dict.fromkeys(s.link for s in self.shapes))

    def _levers(self) -> FloatArray:
        chain = self.chain
        steps = chain.offsets(self.robot.limits.lower, self.robot.limits.upper)
        out = np.zeros(self.dof)
        for i in range(self.dof):
            if chain.prismatic[i]:
                out[i] = 1.0
                continue
            best = 0.0
            for item in self.shapes:
                if item.frame <= i:
                    continue
                # joint i's origin is frame i+1's origin; frames i+1 .. frame are
                # separated by the origins of joints i+1 .. frame-1.
                between = float(np.sum(steps[i + 1 : item.frame]))
                best = max(best, between + item.shape.reach())
            out[i] = best
        return out

    def frame_transforms(self, q: FloatArray) -> FloatArray:
        """Frames of every chain link, batched: ``(N, dof+1, 4, 4)``."""
        return self.chain.link_frames(np.atleast_2d(np.asarray(q, dtype=float)))

    def shape_poses(self, q: FloatArray) -> FloatArray:
        """World pose of every collision shape: ``(N, S, 4, 4)``."""
        frames = self.frame_transforms(q)
        index = np.array([s.frame for s in self.shapes], dtype=np.int64)
        local = np.stack([s.shape.pose for s in self.shapes])
        return np.asarray(frames[:, index] @ local, dtype=float)

    def point_jacobian(self, frames: FloatArray, frame: int, point: FloatArray) -> FloatArray:
        """``d point / d q`` (3 x dof) of a point fixed to chain frame ``frame``.

        ``frames``: one configuration's link frames ``(dof+1, 4, 4)``;
        ``point``: the point in the base frame [m].
        """
        chain = self.chain
        out = np.zeros((3, self.dof))
        for i in range(min(frame, self.dof)):
            link = frames[i + 1]
            axis = link[:3, :3] @ chain.axes[i]
            if chain.prismatic[i]:
                out[:, i] = axis
            else:
                out[:, i] = np.cross(axis, point - link[:3, 3])
        return out

    def hand_frames(self, q: FloatArray) -> FloatArray:
        """The tip link's pose, batched ``(N, 4, 4)``."""
        frames = self.frame_transforms(q)
        return np.asarray(frames[:, -1] @ self.chain.tip, dtype=float)
