"""The planners a navigation loop can drive with, behind one interface.

Each offers ``replan(changed, robot) -> Plan`` on the known lattice (a view
that the loop updates in place) and a name; times are of the search alone.

* :class:`DStarPlanner`: D* Lite, repaired incrementally.
* :class:`AStarPlanner`: A* from scratch on the lattice known at that moment
  (the numba A* of ``/v1/paths`` ``grid``, plain A*, not jump points, so its
  expansions are A*'s).
"""

from __future__ import annotations

import math
import time

import numpy as np
from numpy.typing import NDArray

from solvers.navigation.dstar_lite import DStarLite, Plan
from solvers.paths._astar import Lattice

__all__ = ["AStarPlanner", "DStarPlanner", "astar_plan"]


def astar_plan(
    free: NDArray[np.bool_],
    start: int,
    goal: int,
    *,
    corner_cutting: bool = False,
    jump_points: bool = False,
) -> tuple[Plan, float]:
    """A* from scratch on ``free`` between flat cells; the plan and the search time [s]."""
    _rows, cols = free.shape
    lattice = Lattice(
        free[None], diagonal=True, corner_cutting=corner_cutting, jump_points=jump_points
    )
    t0 = time.perf_counter()
    nodes, expanded, cost = lattice.search(
        [((0, start // cols, start % cols), 0.0)], [((0, goal // cols, goal % cols), 0.0)]
    )
    elapsed = time.perf_counter() - t0
    cells = (nodes[:, 1] * cols + nodes[:, 2]).astype(np.int64)
    return Plan(cells, float(cost) if len(cells) else math.inf, int(expanded)), elapsed


class DStarPlanner:
    """D* Lite: the first plan from scratch, then repairs."""

    name = "dstar_lite"

    def __init__(self, free: NDArray[np.bool_], goal: int, corner_cutting: bool) -> None:
        self.free = free
        self.goal = goal
        self.corner_cutting = corner_cutting
        self.search: DStarLite | None = None

    def replan(self, changed: NDArray[np.int64], robot: int) -> tuple[Plan, float]:
        """Plan (first call) or repair; the plan and its time [s]."""
        t0 = time.perf_counter()
        if self.search is None:
            self.search = DStarLite(self.free, robot, self.goal, corner_cutting=self.corner_cutting)
            plan = self.search.plan()
        else:
            plan = self.search.repair(changed, robot)
        return plan, time.perf_counter() - t0


class AStarPlanner:
    """A* from scratch at every replan."""

    name = "astar"

    def __init__(self, free: NDArray[np.bool_], goal: int, corner_cutting: bool) -> None:
        self.free = free
        self.goal = goal
        self.corner_cutting = corner_cutting

    def replan(self, changed: NDArray[np.int64], robot: int) -> tuple[Plan, float]:
        """Search again from the robot; the plan and the search time [s]."""
        return astar_plan(self.free, robot, self.goal, corner_cutting=self.corner_cutting)
