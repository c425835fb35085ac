"""The planners a navigation loop can drive with, behind one interface.

Each offers ``replan(changed, robot) -> Plan`` on the known lattice (a view
that the loop updates in place) and a name; times are of the search alone.

* :class:`DStarPlanner`: D* Lite, repaired incrementally.
* :class:`MPGAAPlanner`: MPGAA*, forward A* with a learnt heuristic and reused paths.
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
from solvers.navigation.mpgaa import MPGAAStar
from solvers.paths import Lattice, move_mask

__all__ = ["LABELS", "STEER", "AStarPlanner", "DStarPlanner", "MPGAAPlanner", "astar_plan"]

#: each planner's name (``name``) as answers and certificates give it
LABELS = {"dstar_lite": "D* Lite", "mpgaa_star": "MPGAA*", "astar": "A*"}

#: Cells of D* Lite's path extracted within its timer: the robot's next steps (it rarely
#: walks further before the next change; then the path is extended, also timed).
STEER = 16


def astar_plan(
    free: NDArray[np.bool_],
    start: int,
    goal: int,
    *,
    corner_cutting: bool = False,
    jump_points: bool = False,
) -> tuple[Plan, float]:
    """A* from scratch on ``free`` between flat cells; the plan and the search time [s]."""
    lattice = Lattice(
        free[None], diagonal=True, corner_cutting=corner_cutting, jump_points=jump_points
    )
    return _search(lattice, start, goal, free.shape[1])


def _search(lattice: Lattice, start: int, goal: int, cols: int) -> tuple[Plan, float]:
    """One timed search on a prepared lattice between flat cells."""
    t0 = time.perf_counter()
    nodes, expanded, cost = lattice.search(
        [((0, start // cols, start % cols), 0.0)], [((0, goal // cols, goal % cols), 0.0)]
    )
    elapsed = time.perf_counter() - t0
    cells = (nodes[:, 1] * cols + nodes[:, 2]).astype(np.int64)
    return Plan(cells, float(cost) if len(cells) else math.inf, int(expanded)), elapsed


class DStarPlanner:
    """D* Lite: the first plan from scratch, then repairs (a subclass names another search)."""

    name = "dstar_lite"
    search_type: type[DStarLite | MPGAAStar] = DStarLite

    def __init__(self, free: NDArray[np.bool_], goal: int, corner_cutting: bool) -> None:
        self.free = free
        self.goal = goal
        self.corner_cutting = corner_cutting
        self.search: DStarLite | MPGAAStar | None = None

    def replan(
        self,
        changed: NDArray[np.int64],
        robot: int,
        prefix: int | None = None,
        deadline: float | None = None,
    ) -> tuple[Plan, float]:
        """Plan (first call) or repair; the plan (its first ``prefix`` cells) and its time [s].

        The time is of the search and of the first :data:`STEER` cells of the
        path (what the robot walks on next); a longer ``prefix`` (``None``: the
        whole path, for an oracle to compare) is extracted after the clock
        stopped. Past ``deadline`` (``time.perf_counter()`` seconds):
        :class:`SolverTimeout`.
        """
        steer = STEER if prefix is None else min(prefix, STEER)
        t0 = time.perf_counter()
        if self.search is None:
            self.search = self.search_type(
                self.free, robot, self.goal, corner_cutting=self.corner_cutting
            )
            plan = self.search.plan(steer, deadline)
        else:
            plan = self.search.repair(changed, robot, steer, deadline)
        elapsed = time.perf_counter() - t0
        if plan.found and (prefix is None or prefix > steer) and len(plan.cells) == steer:
            plan = self.search.path(plan.expansions, prefix)
        return plan, elapsed

    def extend(self, robot: int, prefix: int | None = None) -> Plan:
        """The same plan on from ``robot`` (a cell of it), no search: the next prefix."""
        assert self.search is not None
        return self.search.path(0, prefix, start=robot)


class MPGAAPlanner(DStarPlanner):
    """MPGAA*: a first search, then searches that reuse the heuristic and the paths."""

    name = "mpgaa_star"
    search_type = MPGAAStar


class AStarPlanner:
    """A* from scratch at every replan; its move mask is kept up to date window by window.

    The search itself starts afresh every time; only the lattice's per-cell
    move bits (which depend on the 3 x 3 block around a cell) are refreshed
    around the changed cells instead of being rebuilt for the whole map.
    """

    name = "astar"

    def __init__(
        self, free: NDArray[np.bool_], goal: int, corner_cutting: bool, from_goal: bool = False
    ) -> None:
        self.free = free
        self.goal = goal
        self.corner_cutting = corner_cutting
        #: search from the goal to the robot (D* Lite's direction); the plan still runs robot first
        self.from_goal = from_goal
        self.lattice: Lattice | None = None

    def _refresh(self, changed: NDArray[np.int64]) -> Lattice:
        rows, cols = self.free.shape
        if self.lattice is None:
            self.lattice = Lattice(
                self.free[None], diagonal=True, corner_cutting=self.corner_cutting,
                jump_points=False,
            )  # fmt: skip
            return self.lattice
        if changed.size == 0:
            return self.lattice
        ci, cj = changed // cols, changed % cols
        i0, i1 = max(0, int(ci.min()) - 2), min(rows, int(ci.max()) + 3)
        j0, j1 = max(0, int(cj.min()) - 2), min(cols, int(cj.max()) + 3)
        window = self.free[i0:i1, j0:j1]
        mask = move_mask(window[None], True, self.corner_cutting)[0]
        # a cell's bits need its 8 neighbours: trust the window's edge rows only at the map's
        a0, a1 = (i0 if i0 == 0 else i0 + 1), (i1 if i1 == rows else i1 - 1)
        b0, b1 = (j0 if j0 == 0 else j0 + 1), (j1 if j1 == cols else j1 - 1)
        self.lattice.flat_mask.reshape(rows, cols)[a0:a1, b0:b1] = mask[
            a0 - i0 : a1 - i0, b0 - j0 : b1 - j0
        ]
        self.lattice.flat_free.reshape(rows, cols)[i0:i1, j0:j1] = window
        return self.lattice

    def replan(
        self,
        changed: NDArray[np.int64],
        robot: int,
        prefix: int | None = None,
        deadline: float | None = None,
    ) -> tuple[Plan, float]:
        """Search again from the robot; the (whole) plan and the search time [s].

        One compiled search, not interrupted: the loop checks ``deadline``
        between plans (a search from scratch on the largest map allowed takes
        well under a second).
        """
        lattice = self._refresh(changed)
        if not self.from_goal:
            return _search(lattice, robot, self.goal, self.free.shape[1])
        plan, elapsed = _search(lattice, self.goal, robot, self.free.shape[1])
        return Plan(plan.cells[::-1].copy(), plan.cost, plan.expansions), elapsed

    def extend(self, robot: int, prefix: int | None = None) -> Plan:
        """Never needed: A*'s plans are whole (a search from ``robot`` would repeat it)."""
        raise AssertionError("A* plans are whole paths")
