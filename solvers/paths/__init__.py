"""Path planning in the plane: world, configuration space, collision checks, methods.

* :mod:`solvers.paths.world`: bounds, obstacles, occupancy grids, the robot's real shape.
* :mod:`solvers.paths.cspace`: :class:`ConfigurationSpace` (its docstring is the
  interface every method builds on).
* :mod:`solvers.paths.collision`: exact shapely distances and the one python-fcl wrapper.
* :mod:`solvers.paths.verify`: the certificate of a path.
* :mod:`solvers.paths.problem`: :class:`PathProblem`, :class:`PlannedPath`,
  :class:`Budget` and :func:`register_method` (how a method module plugs in).
* :mod:`solvers.paths.planner`: :func:`plan_path`, the dispatcher.
"""

from solvers.paths._astar import warm_up
from solvers.paths.cspace import ConfigurationSpace, ThetaSlice, grow_obstacle, minkowski_segment
from solvers.paths.planner import PathResult, plan_path
from solvers.paths.problem import (
    Budget,
    PathLimits,
    PathProblem,
    PlannedPath,
    get_method,
    method_names,
    register_method,
)
from solvers.paths.verify import PathCertificate, path_length, verify_path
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
    "Budget",
    "ConfigurationSpace",
    "Obstacle",
    "OccupancyGrid",
    "PathCertificate",
    "PathLimits",
    "PathProblem",
    "PathResult",
    "PlannedPath",
    "Robot",
    "ThetaSlice",
    "World",
    "box_obstacle",
    "circle_obstacle",
    "get_method",
    "grow_obstacle",
    "method_names",
    "minkowski_segment",
    "occupancy_from_rows",
    "path_length",
    "plan_path",
    "polygon_obstacle",
    "register_method",
    "verify_path",
    "warm_up",
]
