"""Vectorized footprints and the cheap closeness query agree with their exact one-by-one forms."""

from __future__ import annotations

import itertools

import numpy as np
import pytest
import shapely
import shapely.affinity

from solvers.paths import Robot, World, box_obstacle, circle_obstacle
from solvers.paths.cspace import minkowski_segment

ROBOTS = [
    Robot("point"),
    Robot("circle", radius=0.3),
    Robot("rod", length=1.2, turns=True),
    Robot("rectangle", length=1.0, width=0.4, turns=True),
]


@pytest.mark.parametrize("robot", ROBOTS, ids=lambda r: r.shape)
def test_footprints_equal_footprint(robot: Robot) -> None:
    rng = np.random.default_rng(3)
    x, y, theta = rng.uniform(-5, 5, 50), rng.uniform(-5, 5, 50), rng.uniform(-7, 7, 50)
    many = robot.footprints(x, y, theta)
    for i in range(50):
        one = robot.footprint(float(x[i]), float(y[i]), float(theta[i]))
        np.testing.assert_allclose(
            shapely.get_coordinates(many[i]), shapely.get_coordinates(one), rtol=0, atol=1e-12
        )


def test_closest_within_matches_exact_distances() -> None:
    world = World.build(
        (0.0, 0.0, 10.0, 10.0),
        [box_obstacle((5.0, 5.0), (2.0, 1.0), 0.4, 0), circle_obstacle((2.0, 7.0), 0.8, 1)],
    )
    robot = Robot("rod", length=1.0, turns=True)
    rng = np.random.default_rng(11)
    q = rng.uniform([0.5, 0.5, -3.0], [9.5, 9.5, 3.0], (400, 3))
    shapes = robot.footprints(q[:, 0], q[:, 1], q[:, 2])
    signed, _ = world.distances.nearest(list(shapes))
    exact = np.maximum(signed, 0.0)  # an overlap counts as 0
    for limit in (0.05, 0.3, 1.0, 3.0):
        hit = world.distances.closest_within(shapes, limit)
        below = exact < limit
        if not below.any():
            assert hit is None
            continue
        assert hit is not None
        index, distance = hit
        assert distance == pytest.approx(float(exact.min()), abs=1e-12)
        assert exact[index] == pytest.approx(distance, abs=1e-12)


def _union_sum(polygon: shapely.Polygon, half: tuple[float, float]) -> shapely.Geometry:
    """P + S as the union of both translates and every edge swept along the segment."""
    ring = np.asarray(polygon.exterior.coords)
    shift = np.asarray(half)
    quads = [
        shapely.Polygon([p - shift, q - shift, q + shift, p + shift])
        for p, q in itertools.pairwise(ring)
    ]
    moved = [
        shapely.affinity.translate(polygon, *half),
        shapely.affinity.translate(polygon, *-shift),
    ]
    return shapely.union_all(moved + [q for q in quads if q.area > 0.0])


@pytest.mark.parametrize("seed", range(12))
def test_minkowski_segment_of_a_convex_polygon_is_the_hull_of_its_translates(seed: int) -> None:
    rng = np.random.default_rng(seed)
    points = shapely.multipoints(rng.uniform(-2.0, 2.0, (int(rng.integers(3, 12)), 2)))
    convex = shapely.convex_hull(points)
    half = (float(rng.uniform(-1, 1)), float(rng.uniform(-1, 1)))
    ours = minkowski_segment(convex, half)
    exact = _union_sum(convex, half)
    assert ours.symmetric_difference(exact).area <= 1e-9 * exact.area
    # a non-convex polygon (an L) takes the union path and is not its hull
    ell = shapely.Polygon([(0, 0), (3, 0), (3, 1), (1, 1), (1, 3), (0, 3)])
    summed = minkowski_segment(ell, (0.2, 0.1))
    assert summed.symmetric_difference(_union_sum(ell, (0.2, 0.1))).area <= 1e-12
    assert summed.area < summed.convex_hull.area
