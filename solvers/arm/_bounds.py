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

__all__ = ["PairBounds"]

FloatArray = NDArray[np.float64]
IndexArray = NDArray[np.int64]


class PairBounds:
    """Point-to-obstacle signed distances (or lower bounds) for a fixed list of pairs."""

    def __init__(self, scene: Scene, obj: IndexArray) -> None:
        """Cache, per pair ``k`` (obstacle ``obj[k]``), the obstacle's pose and dimensions."""
        shapes = [scene.objects[int(o)].shape for o in obj]
        kinds = np.array([s.kind for s in shapes], dtype=object)
        self.count = len(shapes)
        # rotate into the obstacle's frame: local = R^T (p - t)
        self.rotation_t = np.array([s.pose[:3, :3].T for s in shapes]).reshape(-1, 3, 3)
        self.origin = np.array([s.pose[:3, 3] for s in shapes]).reshape(-1, 3)
        self.bounding = np.array([s.bounding_radius() for s in shapes])
        self.box = np.flatnonzero(kinds == "box")
        self.cylinder = np.flatnonzero(kinds == "cylinder")
        self.sphere = np.flatnonzero(kinds == "sphere")
        self.half = np.array([s.size / 2.0 for s in shapes]).reshape(-1, 3)[self.box]
        self.cyl_radius = np.array([s.radius for s in shapes])[self.cylinder]
        self.cyl_half = np.array([s.height / 2.0 for s in shapes])[self.cylinder]
        self.sph_radius = np.array([s.radius for s in shapes])[self.sphere]
        self.exact = np.zeros(self.count, dtype=bool)
        self.exact[np.concatenate([self.box, self.cylinder, self.sphere])] = True

    def signed(self, points: FloatArray) -> FloatArray:
        """Signed distance (exact kinds) or lower bound of ``points[:, k]`` to pair k's obstacle.

        ``points``: ``(N, P, 3)``. Returns ``(N, P)``.
        """
        rel = points - self.origin
        local = np.matmul(self.rotation_t, rel[..., None])[..., 0]
        out = np.sqrt(np.einsum("npi,npi->np", local, local))
        sph = out[:, self.sphere] - self.sph_radius
        out -= self.bounding
        if self.box.size:
            q = np.abs(local[:, self.box]) - self.half
            outside = np.sqrt(np.einsum("npi,npi->np", *(2 * (np.maximum(q, 0.0),))))
            out[:, self.box] = outside + np.minimum(q.max(axis=-1), 0.0)
        if self.cylinder.size:
            p = local[:, self.cylinder]
            radial = np.sqrt(p[..., 0] ** 2 + p[..., 1] ** 2) - self.cyl_radius
            axial = np.abs(p[..., 2]) - self.cyl_half
            outside = np.sqrt(np.maximum(radial, 0.0) ** 2 + np.maximum(axial, 0.0) ** 2)
            out[:, self.cylinder] = outside + np.minimum(np.maximum(radial, axial), 0.0)
        if self.sphere.size:
            out[:, self.sphere] = sph
        return out
