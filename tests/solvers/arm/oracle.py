"""An oracle of the Panda's clearance that shares nothing with the planner.

Pinocchio places the collision spheres (its own URDF reader and forward
kinematics); closed-form sphere-box and sphere-cylinder distances measure them
against the MoveIt scene's primitives (read here from the MoveIt message, not
through waypath's scene adapter); scipy's ``PPoly`` evaluates a returned
polynomial. Used by the clearance tests and by ``bench/bench_arm.py``, which
re-checks every certified answer with it.
"""

from __future__ import annotations

import numpy as np
from scipy.interpolate import PPoly

from solvers.arm import preset_text
from solvers.trajectory import PiecewisePolynomial

__all__ = ["Oracle", "dense"]


def _sphere_box(c: np.ndarray, r: float, pose: np.ndarray, size: np.ndarray) -> np.ndarray:
    local = (c - pose[:3, 3]) @ pose[:3, :3]
    excess = np.abs(local) - size / 2
    positive = np.clip(excess, 0, None)
    outside = np.sqrt(np.einsum("...i,...i->...", positive, positive))
    inside = np.minimum(excess.max(axis=-1), 0)
    return outside + inside - r


def _sphere_cylinder(
    c: np.ndarray, r: float, pose: np.ndarray, radius: float, height: float
) -> np.ndarray:
    local = (c - pose[:3, 3]) @ pose[:3, :3]
    radial = np.hypot(local[..., 0], local[..., 1]) - radius
    axial = np.abs(local[..., 2]) - height / 2
    outside = np.hypot(np.clip(radial, 0, None), np.clip(axial, 0, None))
    return outside + np.minimum(np.maximum(radial, axial), 0) - r


class Oracle:
    """Pinocchio's sphere placements and closed-form distances to every obstacle."""

    def min_along(self, traj: PiecewisePolynomial, count: int) -> float:
        """Smallest distance [m] at ``count`` evenly spaced times of ``traj``."""
        return float(self.distances(dense(traj, count)).min())

    def __init__(self, world: dict) -> None:
        """Build pinocchio's model of the preset URDF and read the scene's primitives."""
        import tempfile
        from pathlib import Path

        import pinocchio as pin

        folder = Path(tempfile.mkdtemp())
        (folder / "panda.urdf").write_text(preset_text("panda.urdf"))
        self.model = pin.buildModelFromUrdf(str(folder / "panda.urdf"))
        self.geom = pin.buildGeomFromUrdf(
            self.model,
            str(folder / "panda.urdf"),
            pin.GeometryType.COLLISION,
            package_dirs=[str(folder)],
        )
        self.data = self.model.createData()
        self.gdata = pin.GeometryData(self.geom)
        self.radius = np.array([g.geometry.radius for g in self.geom.geometryObjects])
        self.parent = np.array([g.parentJoint for g in self.geom.geometryObjects])
        self.local = np.array([g.placement.translation for g in self.geom.geometryObjects])
        self.obstacles = []
        for obj in world["collision_objects"]:
            for prim, p in zip(obj["primitives"], obj["primitive_poses"], strict=True):
                x, y, z, w = p["orientation"]
                pose = np.eye(4)
                pose[:3, :3] = pin.Quaternion(w, x, y, z).toRotationMatrix()
                pose[:3, 3] = p["position"]
                self.obstacles.append(
                    (prim["type"], pose, np.array(prim["dimensions"], dtype=float))
                )

    def sphere_index(self, link: str, k: int) -> int:
        """Pinocchio's index of the ``k``-th collision sphere of ``link`` (URDF order)."""
        return int(self.geom.getGeometryId(f"{link}_{k}"))

    def self_distance(self, q: np.ndarray, pairs: np.ndarray) -> float:
        """Smallest signed distance [m] between the sphere pairs ``pairs`` (pinocchio indices)."""
        import pinocchio as pin

        pin.updateGeometryPlacements(self.model, self.data, self.geom, self.gdata, q)
        centres = np.array([m.translation for m in self.gdata.oMg])
        a, b = pairs[:, 0], pairs[:, 1]
        gaps = np.linalg.norm(centres[a] - centres[b], axis=1) - self.radius[a] - self.radius[b]
        return float(gaps.min())

    def distance(self, q: np.ndarray) -> float:
        """Smallest signed distance [m] of any sphere to any obstacle at ``q``."""
        return float(self.distances(q[None])[0])

    def distances(self, qs: np.ndarray) -> np.ndarray:
        """Smallest signed distance [m] of any sphere to any obstacle, per row of ``qs``."""
        if qs.shape[0] > 256:  # in chunks that stay in cache
            return np.concatenate(
                [self.distances(c) for c in np.array_split(qs, -(-len(qs) // 256))]
            )
        import pinocchio as pin

        # pinocchio's joint placements; each sphere rides on its parent joint's frame
        joints = np.empty((qs.shape[0], self.model.njoints, 4, 4))
        for n, q in enumerate(qs):
            pin.forwardKinematics(self.model, self.data, q)
            joints[n] = [m.homogeneous for m in self.data.oMi]
        frames = joints[:, self.parent]
        centres = (frames[..., :3, :3] @ self.local[:, :, None])[..., 0] + frames[..., :3, 3]
        best = np.full(qs.shape[0], np.inf)
        for kind, pose, dims in self.obstacles:
            if kind == "box":
                d = _sphere_box(centres, 0.0, pose, dims) - self.radius
            else:
                d = _sphere_cylinder(centres, 0.0, pose, dims[1], dims[0]) - self.radius
            best = np.minimum(best, d.min(axis=1))
        return best


def dense(traj: PiecewisePolynomial, count: int) -> np.ndarray:
    """``count`` evenly spaced configurations of ``traj`` (scipy's evaluation)."""
    poly = PPoly(traj.coefficients[:, :, ::-1].transpose(2, 0, 1), traj.breakpoints)
    return np.asarray(poly(np.linspace(traj.breakpoints[0], traj.breakpoints[-1], count)))
