"""Worlds shared by the grid and quadtree tests, and an independent shapely gap."""

from __future__ import annotations

import numpy as np
import shapely

from solvers.paths import World, box_obstacle, circle_obstacle, polygon_obstacle

__all__ = ["polyline_gap", "room"]


def room() -> World:
    """10 x 10 m: a non-convex polygon, a disc and a turned box."""
    return World.build(
        (0.0, 0.0, 10.0, 10.0),
        [
            polygon_obstacle(
                np.array([[2, 2], [4.5, 2], [4.5, 3], [3, 3], [3, 5], [2, 5]], float), 0
            ),
            circle_obstacle((6.5, 6.5), 1.0, 1),
            box_obstacle((7.0, 2.5), (1.0, 2.0), 0.4, 2),
        ],
    )


def polyline_gap(world: World, path: np.ndarray, inflation: float) -> float:
    """Distance of the path polyline to the exact obstacles and the walls, less ``inflation``."""
    line = shapely.LineString(path[:, :2]) if len(path) > 1 else shapely.Point(path[0, :2])
    gaps = [line.distance(shapely.box(*world.bounds).exterior)]
    for obstacle in world.obstacles:
        if obstacle.kind == "circle":
            assert obstacle.center is not None and obstacle.radius is not None
            gaps.append(line.distance(shapely.Point(obstacle.center)) - obstacle.radius)
        else:
            gaps.append(line.distance(obstacle.region))
    return min(gaps) - inflation
