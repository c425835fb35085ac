"""Collision shapes: sphere, box, cylinder, capsule and triangle mesh, each with a pose.

Every shape is centred on its own frame; a cylinder's and a capsule's axis is
the frame's z axis (``height`` is the length of the cylinder part, so a
capsule is ``height + 2 radius`` long overall), a box has full side lengths
``size``. Poses are 4 x 4 homogeneous transforms into the frame the shape is
attached to (a link frame or the scene's base frame).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from solvers.errors import InvalidInput

__all__ = ["SHAPE_KINDS", "Shape", "pose_matrix"]

FloatArray = NDArray[np.float64]

SHAPE_KINDS = ("sphere", "box", "cylinder", "capsule", "mesh")


def pose_matrix(position: FloatArray, quaternion_wxyz: FloatArray | None = None) -> FloatArray:
    """A 4 x 4 transform from a position [m] and a unit quaternion ``[w, x, y, z]``."""
    out = np.eye(4)
    out[:3, 3] = position
    if quaternion_wxyz is not None:
        w, x, y, z = (
            float(v) for v in np.asarray(quaternion_wxyz) / np.linalg.norm(quaternion_wxyz)
        )
        out[:3, :3] = [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    return out


@dataclass(frozen=True, eq=False)
class Shape:
    """One collision shape: ``kind``, its dimensions [m] and its ``pose`` in its parent frame."""

    kind: str
    pose: FloatArray
    radius: float = 0.0
    height: float = 0.0
    size: FloatArray = field(default_factory=lambda: np.zeros(3))
    vertices: FloatArray = field(default_factory=lambda: np.zeros((0, 3)))
    faces: NDArray[np.int64] = field(default_factory=lambda: np.zeros((0, 3), dtype=np.int64))
    name: str = ""

    def __post_init__(self) -> None:
        where = self.name or self.kind
        if self.kind not in SHAPE_KINDS:
            raise InvalidInput(
                f"{where}: shape type {self.kind!r} is not one of {list(SHAPE_KINDS)}",
                loc=("type",),
            )
        positive = {
            "sphere": ("radius",),
            "cylinder": ("radius", "height"),
            "capsule": ("radius",),
            "box": (),
            "mesh": (),
        }[self.kind]
        for name in positive:
            value = float(getattr(self, name))
            if not (math.isfinite(value) and value > 0.0):
                raise InvalidInput(f"{where}: {name} = {value:g} must be positive", loc=(name,))
        if self.kind == "box" and not bool(np.all(np.asarray(self.size) > 0.0)):
            raise InvalidInput(f"{where}: every box size must be positive", loc=("size",))
        if self.kind == "mesh":
            v, f = np.asarray(self.vertices), np.asarray(self.faces)
            if v.ndim != 2 or v.shape[1] != 3 or v.shape[0] < 4 or f.ndim != 2 or f.shape[1] != 3:
                raise InvalidInput(
                    f"{where}: a mesh needs at least 4 vertices [x, y, z] and triangle faces",
                    loc=("vertices",),
                )
            if f.size and (f.min() < 0 or f.max() >= v.shape[0]):
                raise InvalidInput(
                    f"{where}: a face index is outside 0..{v.shape[0] - 1}", loc=("faces",)
                )

    def bounding_radius(self) -> float:
        """The largest distance from the shape's own origin to any of its points [m]."""
        if self.kind == "sphere":
            return self.radius
        if self.kind == "box":
            return float(np.linalg.norm(self.size)) / 2.0
        if self.kind == "cylinder":
            return math.hypot(self.radius, self.height / 2.0)
        if self.kind == "capsule":
            return self.radius + self.height / 2.0
        return float(np.max(np.linalg.norm(self.vertices, axis=1)))

    def reach(self) -> float:
        """The largest distance from the parent frame's origin to any point [m]."""
        return float(np.linalg.norm(self.pose[:3, 3])) + self.bounding_radius()

    def describe(self) -> str:
        """A short human description."""
        dims = {
            "sphere": f"radius {self.radius:g}",
            "box": f"size {[round(float(s), 6) for s in self.size]}",
            "cylinder": f"radius {self.radius:g}, height {self.height:g}",
            "capsule": f"radius {self.radius:g}, height {self.height:g}",
            "mesh": f"{len(self.vertices)} vertices",
        }[self.kind]
        return f"{self.kind} ({dims})"
