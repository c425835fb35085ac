"""python-fcl, wrapped once: shapes to FCL geometry, and one signed distance per pair.

FCL's ``distance()`` returns ``-1.0`` both for a penetration (when signed
distance is off) and for a NaN transform, and its GJK/EPA penetration depth
with signed distance on comes with witness points that are not reliable. So:
a positive distance is taken with its nearest points; a zero or negative one
is re-measured with ``collide()`` and its contacts (the deepest contact's
``penetration_depth`` and ``normal``); a non-finite pose is refused before FCL
sees it. The normal returned is the direction in which moving the first
object (the robot's shape) increases the distance.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import fcl
import numpy as np
from numpy.typing import NDArray

from solvers.arm._shapes import Shape
from solvers.errors import SolverFailed

__all__ = ["FCL_TOLERANCE", "PairDistance", "fcl_object", "pair_distance", "set_pose"]

FloatArray = NDArray[np.float64]

#: Accuracy of FCL's distances [m] (GJK's tolerance, with room): every proven
#: bound subtracts it.
FCL_TOLERANCE = 1e-6

_DISTANCE = fcl.DistanceRequest(enable_nearest_points=True, enable_signed_distance=True)
_COLLIDE = fcl.CollisionRequest(num_max_contacts=8, enable_contact=True)


@dataclass(frozen=True)
class PairDistance:
    """Signed distance [m] (negative: penetration depth), witness points, separating normal."""

    distance: float
    point_a: FloatArray
    point_b: FloatArray
    normal: FloatArray


def _geometry(shape: Shape) -> fcl.CollisionGeometry:
    if shape.kind == "sphere":
        return fcl.Sphere(shape.radius)
    if shape.kind == "box":
        return fcl.Box(*(float(s) for s in shape.size))
    if shape.kind == "cylinder":
        return fcl.Cylinder(shape.radius, shape.height)
    if shape.kind == "capsule":
        return fcl.Capsule(shape.radius, shape.height)
    model = fcl.BVHModel()
    model.beginModel(len(shape.vertices), len(shape.faces))
    model.addSubModel(
        np.asarray(shape.vertices, dtype=float), np.asarray(shape.faces, dtype=np.int32)
    )
    model.endModel()
    return model


def fcl_object(shape: Shape, pose: FloatArray | None = None) -> fcl.CollisionObject:
    """An FCL collision object of ``shape`` at ``pose`` (default: the shape's own pose)."""
    obj = fcl.CollisionObject(_geometry(shape), fcl.Transform())
    set_pose(obj, shape.pose if pose is None else pose)
    return obj


def set_pose(obj: fcl.CollisionObject, pose: FloatArray) -> None:
    """Move ``obj`` to the 4 x 4 ``pose``; a non-finite pose is a solver failure, not a distance."""
    if not np.all(np.isfinite(pose)):
        raise SolverFailed("a collision shape's pose is not finite", loc=())
    obj.setTransform(
        fcl.Transform(np.ascontiguousarray(pose[:3, :3]), np.ascontiguousarray(pose[:3, 3]))
    )


def _unit(v: FloatArray, fallback: FloatArray) -> FloatArray:
    n = float(np.linalg.norm(v))
    if n > 1e-12:
        return v / n
    n = float(np.linalg.norm(fallback))
    return fallback / n if n > 1e-12 else np.array([0.0, 0.0, 1.0])


def pair_distance(a: fcl.CollisionObject, b: fcl.CollisionObject) -> PairDistance:
    """Signed distance between ``a`` (the robot's) and ``b``, witness points and normal."""
    result = fcl.DistanceResult()
    distance = float(fcl.distance(a, b, _DISTANCE, result))
    centre_gap = np.asarray(a.getTranslation() - b.getTranslation(), dtype=float)
    if math.isfinite(distance) and distance > 0.0:
        pa = np.asarray(result.nearest_points[0], dtype=float)
        pb = np.asarray(result.nearest_points[1], dtype=float)
        return PairDistance(distance, pa, pb, _unit(pa - pb, centre_gap))
    contact = fcl.CollisionResult()
    fcl.collide(a, b, _COLLIDE, contact)
    if not contact.contacts:
        if not math.isfinite(distance):
            raise SolverFailed("FCL returned a non-finite distance", loc=())
        # touching, or GJK's ~0 for a grazing pair: report the contact at zero depth
        pa = np.asarray(result.nearest_points[0], dtype=float)
        return PairDistance(min(distance, 0.0), pa, pa, _unit(centre_gap, centre_gap))
    deepest = max(contact.contacts, key=lambda c: float(c.penetration_depth))
    depth = float(deepest.penetration_depth)
    pos = np.asarray(deepest.pos, dtype=float)
    normal = -np.asarray(deepest.normal, dtype=float)  # FCL's normal points from a to b
    return PairDistance(-abs(depth), pos, pos, _unit(normal, centre_gap))
