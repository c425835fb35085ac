"""Path planning in the plane: world, configuration space, collision checks, methods.

See :mod:`solvers.paths.cspace` for the C-space interface every method builds on.
"""

from solvers.paths.cspace import ConfigurationSpace, ThetaSlice, grow_obstacle, minkowski_segment
from solvers.paths.world import (
    Obstacle,
    OccupancyGrid,
    Robot,
    World,
    box_obstacle,
    circle_obstacle,
    occupancy_from_rows,
    polygon_obstacle,
)

__all__ = [
    "ConfigurationSpace",
    "Obstacle",
    "OccupancyGrid",
    "Robot",
    "ThetaSlice",
    "World",
    "box_obstacle",
    "circle_obstacle",
    "grow_obstacle",
    "minkowski_segment",
    "occupancy_from_rows",
    "polygon_obstacle",
]
