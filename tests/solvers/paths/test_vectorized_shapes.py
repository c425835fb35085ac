"""Vectorized footprints and the cheap closeness query agree with their exact one-by-one forms."""

from __future__ import annotations

import numpy as np
import pytest
import shapely

from solvers.paths import Robot, World, box_obstacle, circle_obstacle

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
