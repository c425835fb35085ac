"""Independent checks of a returned path and a brute-force shortest-path oracle.

Nothing here shares code with the planners or the certificate: obstacles are
rebuilt from their exact description (a circle is its centre and radius), the
robot's swept shape is built with plain shapely, and the oracle is the
textbook visibility graph over *all* vertex pairs with shapely ``covers``.
"""

from __future__ import annotations

import heapq
import itertools
import math

import numpy as np
import shapely
from numpy.typing import NDArray
from shapely.geometry import LineString, Point, Polygon
from shapely.geometry.base import BaseGeometry

from solvers.paths import (
    Obstacle,
    PathProblem,
    Robot,
    World,
    box_obstacle,
    circle_obstacle,
    polygon_obstacle,
)

__all__ = [
    "ROOM",
    "assert_path_clear",
    "brute_force_length",
    "footprint",
    "free_point",
    "make_problem",
    "random_polygons",
]


#: The room of the examples: an L-shaped polygon, a circle and a turned box in [0, 10]^2.
ROOM = [
    polygon_obstacle(
        np.array([[2, 2], [4.5, 2], [4.5, 3], [3, 3], [3, 5], [2, 5]], dtype=float), 0
    ),
    circle_obstacle((6.5, 6.5), 1.0, 1),
    box_obstacle((7.0, 2.5), (1.0, 2.0), 0.4, 2),
]


def footprint(robot: Robot, x: float, y: float, theta: float) -> BaseGeometry:
    """The robot's real shape (a circle as its centre; subtract the radius from distances)."""
    if robot.shape in ("point", "circle"):
        return Point(x, y)
    c, s = math.cos(theta), math.sin(theta)
    h = robot.length / 2
    if robot.shape == "rod":
        return LineString([(x - c * h, y - s * h), (x + c * h, y + s * h)])
    w = robot.width / 2
    return Polygon(
        [(x + c * u - s * v, y + s * u + c * v) for u, v in [(-h, -w), (h, -w), (h, w), (-h, w)]]
    )


def _distance(world: World, shape: BaseGeometry) -> float:
    best = math.inf
    x0, y0, x1, y1 = world.bounds
    inside = shapely.box(x0, y0, x1, y1)
    best = min(best, float(shape.distance(inside.exterior)) if inside.covers(shape) else 0.0)
    for obstacle in world.obstacles:
        if obstacle.kind == "circle":
            assert obstacle.center is not None and obstacle.radius is not None
            gap = float(shape.distance(Point(obstacle.center))) - obstacle.radius
        else:
            gap = float(shape.distance(obstacle.region))
        best = min(best, gap)
    return best


def assert_path_clear(
    path: NDArray[np.float64],
    world: World,
    robot: Robot,
    clearance: float,
    start: NDArray[np.float64],
    goal: NDArray[np.float64],
    tol: float = 1e-9,
) -> float:
    """Assert exact ends and clearance along every straight piece; return the smallest gap.

    Translating pieces use the exact swept shape (a segment for a disc robot,
    the convex hull of both end shapes otherwise); turning pieces are sampled
    so finely that the motion between samples is below ``1e-4`` of the map.
    """
    assert path.ndim == 2 and path.shape[0] >= 2
    assert np.array_equal(path[0], np.asarray(start, dtype=float)), (path[0], start)
    assert np.array_equal(path[-1], np.asarray(goal, dtype=float)), (path[-1], goal)
    assert np.all(np.isfinite(path))
    turning = path.shape[1] == 3
    inflation = robot.radius if robot.shape == "circle" else 0.0
    scale = max(world.bounds[2] - world.bounds[0], world.bounds[3] - world.bounds[1])
    worst = math.inf
    for a, b in itertools.pairwise(path):
        ta = float(a[2]) if turning else robot.heading
        tb = float(b[2]) if turning else robot.heading
        if ta == tb:
            if robot.shape in ("point", "circle"):
                shape: BaseGeometry = (
                    LineString([a[:2], b[:2]]) if np.any(a[:2] != b[:2]) else Point(a[:2])
                )
            else:
                ends = [footprint(robot, a[0], a[1], ta), footprint(robot, b[0], b[1], tb)]
                shape = shapely.union_all(ends).convex_hull
            gap = _distance(world, shape) - inflation
        else:
            reach = math.hypot(robot.length / 2, robot.width / 2)
            motion = math.hypot(b[0] - a[0], b[1] - a[1]) + reach * abs(tb - ta)
            steps = max(1, math.ceil(motion / (2e-4 * scale)))
            slack = motion / (2 * steps)
            gap = min(
                _distance(world, footprint(robot, *(a + s * (b - a)))) - slack
                for s in np.linspace(0.0, 1.0, steps + 1)
            )
        worst = min(worst, gap)
    assert worst >= clearance - tol * max(1.0, scale), f"clearance {worst} < {clearance}"
    return worst


def brute_force_length(
    free: BaseGeometry, start: NDArray[np.float64], goal: NDArray[np.float64]
) -> float:
    """Shortest length by the full visibility graph: all vertex pairs, ``covers``, Dijkstra."""
    if np.array_equal(start, goal):
        return 0.0
    points = [tuple(map(float, start)), tuple(map(float, goal))]
    for poly in getattr(free, "geoms", [free]):
        for ring in [poly.exterior, *poly.interiors]:
            points += [tuple(c) for c in ring.coords[:-1]]
    points = list(dict.fromkeys(points))
    coords = np.array(points)
    n = len(points)
    shapely.prepare(free)
    i, j = np.triu_indices(n, 1)
    visible = shapely.covers(free, shapely.linestrings(np.stack([coords[i], coords[j]], axis=1)))
    adjacency: list[list[tuple[int, float]]] = [[] for _ in range(n)]
    for a, b in zip(i[visible], j[visible], strict=True):
        d = math.dist(points[a], points[b])
        adjacency[a].append((b, d))
        adjacency[b].append((a, d))
    dist = [math.inf] * n
    dist[0] = 0.0
    heap = [(0.0, 0)]
    while heap:
        d, u = heapq.heappop(heap)
        if d > dist[u]:
            continue
        for v, w in adjacency[u]:
            if d + w < dist[v]:
                dist[v] = d + w
                heapq.heappush(heap, (d + w, v))
    return dist[1]


def random_polygons(rng: np.random.Generator, lattice: bool = False) -> list[Polygon]:
    """1 to 8 polygons in [0, 100]^2: star-shaped (non-convex, overlapping) or lattice boxes."""
    polygons = []
    for _ in range(int(rng.integers(1, 9))):
        if lattice:
            x, y = rng.integers(5, 85, 2)
            w, h = rng.integers(1, 20, 2)
            polygons.append(shapely.box(float(x), float(y), float(x + w), float(y + h)))
            continue
        center = rng.uniform(10, 90, 2)
        count = int(rng.integers(3, 9))
        angles = np.sort(rng.uniform(0, 2 * np.pi, count))
        radii = rng.uniform(1, 15, count)
        poly = Polygon(
            np.c_[center[0] + radii * np.cos(angles), center[1] + radii * np.sin(angles)]
        )
        if poly.is_valid and poly.area > 1e-2:
            polygons.append(poly)
    return polygons


def free_point(
    rng: np.random.Generator, free: BaseGeometry, lattice: bool = False
) -> NDArray[np.float64]:
    """A random point of ``free`` in [0, 100]^2 (on the integer lattice if asked)."""
    for _ in range(10_000):
        p = rng.uniform(0, 100, 2)
        if lattice:
            p = np.round(p)
        if free.covers(Point(p)):
            return p
    raise AssertionError("no free point")


def make_problem(
    method: str,
    obstacles: list[Obstacle],
    robot: Robot,
    start: list[float],
    goal: list[float],
    **settings: object,
) -> PathProblem:
    """A request in the 10 m x 10 m room ``[0, 10]^2`` (``settings``: PathProblem fields)."""
    world = World.build((0.0, 0.0, 10.0, 10.0), obstacles)
    return PathProblem(
        method,
        world,
        robot,
        np.array(start, float),
        np.array(goal, float),
        **settings,  # type: ignore[arg-type]
    )
