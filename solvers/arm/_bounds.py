"""Cheap lower bounds of pair distances, batched over configurations.

A robot shape lies inside its bounding sphere (centre ``c``, radius ``R``), so
``distance(shape, obstacle) >= sd(c, obstacle) - R`` where ``sd`` is the signed
distance of the point ``c`` to the obstacle: closed form for a sphere, a box
(in the box's frame, ``|max(|p| - h, 0)|`` outside, ``max(|p| - h)`` inside) and
a cylinder (radial and axial gaps); an obstacle of another kind uses its own
bounding sphere. For a spherical robot shape and a sphere, box or cylinder
obstacle the bound is the exact signed distance.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from solvers.arm._scene import Scene

__all__ = ["ObstacleBounds"]

FloatArray = NDArray[np.float64]


class ObstacleBounds:
    """Point-to-obstacle signed distances (or lower bounds) for every obstacle of a scene."""

    def __init__(self, scene: Scene) -> None:
        """Cache each obstacle's inverse pose and dimensions."""
        objects = scene.objects
        self.rotation = np.array([o.shape.pose[:3, :3] for o in objects]).reshape(-1, 3, 3)
        self.origin = np.array([o.shape.pose[:3, 3] for o in objects]).reshape(-1, 3)
        kinds = [o.shape.kind for o in objects]
        self.box = np.array([k == "box" for k in kinds], dtype=bool)
        self.cylinder = np.array([k == "cylinder" for k in kinds], dtype=bool)
        self.sphere = np.array([k == "sphere" for k in kinds], dtype=bool)
        self.exact = self.box | self.cylinder | self.sphere
        self.half = np.array([o.shape.size / 2.0 for o in objects]).reshape(-1, 3)
        self.radius = np.array([o.shape.radius for o in objects])
        self.half_height = np.array([o.shape.height / 2.0 for o in objects])
        self.bounding = np.array([o.shape.bounding_radius() for o in objects])

    def signed(self, points: FloatArray, obj: NDArray[np.int64]) -> FloatArray:
        """Signed distance (exact kinds) or lower bound of ``points[..., k]`` to ``obj[k]``.

        ``points``: ``(N, P, 3)``; ``obj``: ``(P,)`` obstacle indices. Returns ``(N, P)``.
        """
        rel = points - self.origin[obj]
        local = np.einsum("pji,npj->npi", self.rotation[obj], rel, optimize=True)
        out = np.sqrt(np.einsum("npi,npi->np", local, local)) - self.bounding[obj]
        box = self.box[obj]
        if box.any():
            q = np.abs(local[:, box]) - self.half[obj][box]
            outside = np.linalg.norm(np.maximum(q, 0.0), axis=-1)
            out[:, box] = outside + np.minimum(q.max(axis=-1), 0.0)
        cyl = self.cylinder[obj]
        if cyl.any():
            p = local[:, cyl]
            radial = np.hypot(p[..., 0], p[..., 1]) - self.radius[obj][cyl]
            axial = np.abs(p[..., 2]) - self.half_height[obj][cyl]
            outside = np.hypot(np.maximum(radial, 0.0), np.maximum(axial, 0.0))
            out[:, cyl] = outside + np.minimum(np.maximum(radial, axial), 0.0)
        sph = self.sphere[obj]
        if sph.any():
            out[:, sph] = np.linalg.norm(local[:, sph], axis=-1) - self.radius[obj][sph]
        return out
