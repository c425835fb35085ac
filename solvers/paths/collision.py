"""Collision and clearance in the plane: the one python-fcl wrapper, and exact shapely distances.

Two independent measurements of the gap between the robot and the obstacles:

* :class:`PlanarDistances` (shapely/GEOS): exact planar distances to the exact
  obstacles (a circle obstacle is its centre and radius, not a polygon);
* :class:`FclScene` (python-fcl): every obstacle is a prism tall in z (a
  convex polygon as one prism, a non-convex one as the prisms of its
  constrained Delaunay triangles, a circle as a cylinder), the robot a thin
  slab or a capsule at z = 0. With tall prisms FCL's 3-D penetration depth
  is the planar one. FCL's ``distance()`` returns ``-1.0`` both for
  penetration and for a NaN transform: :meth:`FclScene.signed_distance`
  rejects non-finite input first and asks ``collide()`` for the depth when
  ``distance()`` answers ``-1``.

Queries are planar shapes: a point (a sphere when the robot is a disc), a
segment (a thin slab; a disc robot's radius is subtracted from its distance),
or a convex polygon (a rectangle robot or its sweep).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from functools import lru_cache

import fcl
import numpy as np
import shapely
from numpy.typing import NDArray
from shapely.geometry import LineString, Point, Polygon
from shapely.geometry.base import BaseGeometry

from solvers.errors import SolverFailed
from solvers.paths.obstacles import Obstacle

__all__ = ["FclScene", "PlanarDistances"]

#: Half width [m] of the slab that stands for a segment in FCL.
SLAB_HALF_WIDTH = 5e-10


class PlanarDistances:
    """Exact planar distances from query shapes to a set of obstacles (shapely)."""

    def __init__(self, obstacles: Sequence[Obstacle]) -> None:
        self.obstacles = tuple(obstacles)
        self._polygons = [o for o in self.obstacles if o.kind != "circle"]
        self._circles = [o for o in self.obstacles if o.kind == "circle"]
        self._polygon_pos = np.array(
            [i for i, o in enumerate(self.obstacles) if o.kind != "circle"], dtype=int
        )
        self._circle_pos = np.array(
            [i for i, o in enumerate(self.obstacles) if o.kind == "circle"], dtype=int
        )
        self._regions = np.empty(len(self._polygons), dtype=object)
        self._regions[:] = [o.region for o in self._polygons]
        self._tree = shapely.STRtree(self._regions)
        self._centers = shapely.points(
            np.array([o.center for o in self._circles], dtype=float).reshape(-1, 2)
        )
        self._radii = np.array([o.radius for o in self._circles], dtype=float)

    def nearest(self, shapes: Sequence[BaseGeometry]) -> tuple[NDArray[np.float64], list[int]]:
        """Distance [m] from each shape to its nearest obstacle, and that obstacle's position.

        The position indexes ``self.obstacles``. A distance of 0 means contact;
        an overlap is negative: minus the penetration depth (exact for disc
        obstacles; for polygons the largest distance from the overlapping part,
        sampled every 1/64 of its size, to the obstacle's boundary, at least
        1e-12).
        """
        queries = np.asarray(shapes, dtype=object)
        n = len(queries)
        best = np.full(n, np.inf)
        which = np.full(n, -1, dtype=int)
        if self._polygons:
            pairs, dist = self._tree.query_nearest(queries, return_distance=True, all_matches=False)
            # one row per query (ties dropped): keep the first match of each
            q_idx, t_idx = pairs
            order = np.unique(q_idx, return_index=True)[1]
            best[q_idx[order]] = dist[order]
            which[q_idx[order]] = self._polygon_pos[t_idx[order]]
            for q in np.nonzero(best == 0.0)[0]:
                depth, hit = self._penetration(queries[q])
                if depth > 0.0:
                    best[q] = -depth
                    which[q] = hit
        chunk = max(1, 2_000_000 // max(1, len(self._circles)))
        for lo in range(0, n if self._circles else 0, chunk):
            block = queries[lo : lo + chunk]
            gaps = shapely.distance(block[:, None], self._centers[None, :]) - self._radii[None, :]
            arg = np.argmin(gaps, axis=1)
            gap = gaps[np.arange(len(block)), arg]
            closer = gap < best[lo : lo + chunk]
            best[lo : lo + chunk][closer] = gap[closer]
            which[lo : lo + chunk][closer] = self._circle_pos[arg][closer]
        return best, [int(w) for w in which]

    def closest_within(self, shapes: NDArray[np.object_], limit: float) -> tuple[int, float] | None:
        """The shape nearest to an obstacle among those closer than ``limit`` [m], or None.

        Returns its index and its exact distance (an overlap counts as 0, an
        upper bound of the signed distance: no penetration depth is computed).
        Cheap where most shapes are far: one STRtree ``dwithin`` query.
        """
        best, where = math.inf, -1
        if self._polygons and limit > 0.0:
            q, t = self._tree.query(shapes, predicate="dwithin", distance=limit)
            if q.size:
                dist = shapely.distance(shapes[q], self._regions[t])
                i = int(np.argmin(dist))
                best, where = float(dist[i]), int(q[i])
        if self._circles and len(shapes):
            gaps = np.maximum(
                shapely.distance(shapes[:, None], self._centers[None, :]) - self._radii[None, :],
                0.0,
            ).min(axis=1)
            i = int(np.argmin(gaps))
            if gaps[i] < best:
                best, where = float(gaps[i]), i
        return (where, best) if best < limit else None

    def _penetration(self, shape: BaseGeometry) -> tuple[float, int]:
        """Depth [m] by which ``shape`` enters a polygon obstacle (0: it only touches)."""
        deepest, hit = 0.0, -1
        for t in self._tree.query(shape, predicate="intersects"):
            region = self._polygons[t].region
            if not shapely.relate_pattern(shape, region, "T********"):
                continue  # boundaries meet, interiors do not
            part = shape.intersection(region)
            size = max(float(np.ptp(shapely.get_coordinates(part), axis=0).max()), 1e-9)
            dense = shapely.segmentize(part, size / 64.0)  # lines and polygon rings
            samples = np.vstack(
                [
                    shapely.get_coordinates(dense),
                    shapely.get_coordinates(part.representative_point()),
                ]
            )
            depth = float(np.max(shapely.distance(shapely.points(samples), region.boundary)))
            depth = max(depth, 1e-12)
            if depth > deepest:
                deepest, hit = depth, int(self._polygon_pos[t])
        return deepest, hit


@lru_cache(maxsize=128)
def _prism_faces(n: int) -> NDArray[np.int32]:
    """Face list of a prism over an n-gon: bottom, top, then n quads (FCL's flat format)."""
    faces: list[int] = [n, *range(n - 1, -1, -1), n, *range(n, 2 * n)]
    for i in range(n):
        j = (i + 1) % n
        faces += [4, i, j, n + j, n + i]
    out = np.array(faces, dtype=np.int32)
    out.setflags(write=False)
    return out


def _prism(ring: NDArray[np.float64], z0: float, z1: float) -> fcl.Convex:
    """Convex prism over a convex counter-clockwise ring (without the closing point)."""
    n = len(ring)
    vertices = np.empty((2 * n, 3))
    vertices[:n, :2] = ring
    vertices[n:, :2] = ring
    vertices[:n, 2] = z0
    vertices[n:, 2] = z1
    return fcl.Convex(vertices, n + 2, _prism_faces(n))


def _ccw_ring(polygon: Polygon) -> NDArray[np.float64]:
    ring = shapely.geometry.polygon.orient(polygon, 1.0).exterior.coords
    return np.asarray(ring, dtype=float)[:-1, :2]


def _aligned_boxes(regions: Sequence[Polygon]) -> NDArray[np.bool_]:
    """Which polygons are axis-aligned rectangles (4 vertices on their bounding box's corners)."""
    if not regions:
        return np.zeros(0, dtype=bool)
    geoms = np.asarray(regions, dtype=object)
    counts = shapely.get_num_coordinates(geoms)
    coords = shapely.get_coordinates(geoms)
    bounds = shapely.bounds(geoms)
    owner = np.repeat(np.arange(len(geoms)), counts)
    b = bounds[owner]
    on_corner = ((coords[:, 0] == b[:, 0]) | (coords[:, 0] == b[:, 2])) & (
        (coords[:, 1] == b[:, 1]) | (coords[:, 1] == b[:, 3])
    )
    all_on = np.logical_and.reduceat(on_corner, np.cumsum(counts) - counts)
    box_area = (bounds[:, 2] - bounds[:, 0]) * (bounds[:, 3] - bounds[:, 1])
    # four corners of the box, none twice (a repeated corner halves the area)
    full = shapely.area(geoms) >= 0.75 * box_area
    holes = shapely.get_num_interior_rings(geoms) > 0
    return (counts == 5) & all_on & full & (box_area > 0.0) & ~holes


def _box_object(
    centre: NDArray[np.float64], size: tuple[float, float, float], angle: float = 0.0
) -> fcl.CollisionObject:
    """An FCL box of ``size`` about ``centre`` (x, y, z), turned by ``angle`` about z."""
    c, s = math.cos(angle), math.sin(angle)
    rotation = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    return fcl.CollisionObject(fcl.Box(*size), fcl.Transform(rotation, centre))


def _convex_pieces(polygon: Polygon) -> list[Polygon]:
    """Split a polygon into convex pieces (itself, or its constrained Delaunay triangles)."""
    if abs(polygon.convex_hull.area - polygon.area) <= 1e-12 * max(1.0, polygon.area):
        return [polygon]
    triangles = shapely.constrained_delaunay_triangles(polygon)
    return [t for t in triangles.geoms if isinstance(t, Polygon) and t.area > 0.0]


class FclScene:
    """The obstacles as tall prisms in an FCL broad-phase manager."""

    def __init__(self, obstacles: Sequence[Obstacle], half_height: float) -> None:
        self.half_height = float(half_height)
        self._objects: list[fcl.CollisionObject] = []
        h = self.half_height
        boxes = _aligned_boxes([o.region for o in obstacles])
        for obstacle, aligned in zip(obstacles, boxes, strict=True):
            if obstacle.kind == "circle":
                assert obstacle.center is not None and obstacle.radius is not None
                cx, cy = obstacle.center
                geom = fcl.Cylinder(obstacle.radius, 2.0 * h)
                self._objects.append(
                    fcl.CollisionObject(geom, fcl.Transform(np.array([cx, cy, 0.0])))
                )
                continue
            if aligned:  # occupancy cells, walls: FCL's own box, cheaper than a prism
                x0, y0, x1, y1 = obstacle.region.bounds
                centre = np.array([(x0 + x1) / 2, (y0 + y1) / 2, 0.0])
                self._objects.append(_box_object(centre, (x1 - x0, y1 - y0, 2.0 * h)))
                continue
            for piece in _convex_pieces(obstacle.region):
                self._objects.append(fcl.CollisionObject(_prism(_ccw_ring(piece), -h, h)))
        self._manager = fcl.DynamicAABBTreeCollisionManager()
        self._manager.registerObjects(self._objects)
        self._manager.setup()

    def _query_object(
        self, shape: BaseGeometry, inflation: float
    ) -> tuple[fcl.CollisionObject, float]:
        """FCL object for a planar query, and the inflation still to subtract from its distance.

        A point is a sphere of radius ``inflation`` (exact in FCL). A segment is
        a slab one nanometre thick (FCL's capsule-cylinder distance is off by up
        to 0.17 m here, the slab by ~1e-6), and its inflation is subtracted
        afterwards: the distance of a segment grown by ``r`` is the segment's
        distance minus ``r``.
        """
        coords = np.asarray(shapely.get_coordinates(shape), dtype=float)
        if not np.all(np.isfinite(coords)) or not math.isfinite(inflation):
            raise SolverFailed("a collision query had a non-finite coordinate", loc=("path",))
        slab = min(1.0, self.half_height / 2)
        if isinstance(shape, Point):
            centre = np.array([coords[0, 0], coords[0, 1], 0.0])
            return fcl.CollisionObject(fcl.Sphere(inflation), fcl.Transform(centre)), 0.0
        if isinstance(shape, LineString) and len(coords) == 2:
            a, b = coords[0], coords[1]
            d = b - a
            length = float(np.hypot(d[0], d[1]))
            if length == 0.0:
                return self._query_object(Point(a), inflation)
            centre = np.array([(a[0] + b[0]) / 2, (a[1] + b[1]) / 2, 0.0])
            size = (length, 2.0 * SLAB_HALF_WIDTH, 2.0 * slab)
            return _box_object(centre, size, math.atan2(d[1], d[0])), inflation
        if isinstance(shape, Polygon):
            hull = shape.convex_hull
            if isinstance(hull, Polygon) and hull.area > 0.0:
                return fcl.CollisionObject(_prism(_ccw_ring(hull), -slab, slab)), inflation
            line = np.asarray(shapely.get_coordinates(hull), dtype=float)
            return self._query_object(LineString([line[0], line[-1]]), inflation)
        raise SolverFailed(f"unsupported collision query {shape.geom_type}", loc=("path",))

    def signed_distance(self, shape: BaseGeometry, inflation: float = 0.0) -> float:
        """Planar distance [m] from ``shape`` grown by ``inflation`` to the nearest obstacle.

        Negative values are the penetration depth; 0 means touching.
        """
        query, remaining = self._query_object(shape, inflation)
        data = fcl.DistanceData()
        self._manager.distance(query, data, fcl.defaultDistanceCallback)
        distance = float(data.result.min_distance)
        if distance >= 0.0 and math.isfinite(distance):
            return distance - remaining
        request = fcl.CollisionRequest(num_max_contacts=64, enable_contact=True)
        collision = fcl.CollisionData(request=request)
        self._manager.collide(query, collision, fcl.defaultCollisionCallback)
        if not collision.result.is_collision:
            # exact contact (a point robot at an obstacle vertex): distance() says -1,
            # collide() finds no overlap; the input was checked finite above
            return 0.0
        depths = [float(c.penetration_depth) for c in collision.result.contacts]
        return -(max(depths) if depths else 0.0) - remaining
