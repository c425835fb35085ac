"""Path planning in the plane: world, configuration space, collision checks, methods.

* :mod:`solvers.paths.world`: bounds, obstacles, occupancy grids, the robot's real shape.
* :mod:`solvers.paths.cspace`: :class:`ConfigurationSpace` (its docstring is the
  interface every method builds on).
* :mod:`solvers.paths.collision`: exact shapely distances and the one python-fcl wrapper.
* :mod:`solvers.paths.verify`: the certificate of a path.
* :mod:`solvers.paths.problem`: :class:`PathProblem`, :class:`PlannedPath`.
* :mod:`solvers.paths.registry`: :data:`PATH_METHODS`, the method registry, and
  :func:`check_fields` (a request field its method does not read is refused).
* :mod:`solvers.paths.methods`: one module per method (grid, quadtree,
  visibility, triangulation, topological, potential_field).
* :mod:`solvers.paths.planner`: :func:`plan_path`, the dispatcher.

:class:`Budget` is :class:`solvers.budget.Budget`, the one time budget type.
"""

from solvers.budget import Budget
from solvers.paths._astar import Lattice, move_mask, warm_up
from solvers.paths._astar import astar as grid_astar
from solvers.paths.cspace import ConfigurationSpace, ThetaSlice, grow_obstacle, minkowski_segment
from solvers.paths.planner import PathResult, plan_path, start_budget
from solvers.paths.problem import (
    PathLimits,
    PathProblem,
    PlannedPath,
    get_method,
    method_names,
    register_method,
)
from solvers.paths.registry import PATH_METHODS, PathMethod, check_fields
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
    "PATH_METHODS",
    "Budget",
    "ConfigurationSpace",
    "Lattice",
    "Obstacle",
    "OccupancyGrid",
    "PathCertificate",
    "PathLimits",
    "PathMethod",
    "PathProblem",
    "PathResult",
    "PlannedPath",
    "Robot",
    "ThetaSlice",
    "World",
    "box_obstacle",
    "check_fields",
    "circle_obstacle",
    "get_method",
    "grid_astar",
    "grow_obstacle",
    "method_names",
    "minkowski_segment",
    "move_mask",
    "occupancy_from_rows",
    "path_length",
    "plan_path",
    "polygon_obstacle",
    "register_method",
    "start_budget",
    "verify_path",
    "warm_up",
]
