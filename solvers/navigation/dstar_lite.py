"""D* Lite on a known-so-far grid: a first plan, then incremental repairs.

:class:`DStarLite` keeps the search state of :mod:`solvers.navigation._dstar`
(``g``, ``rhs``, the indexed heap, ``km``, the last start) between repairs.
:meth:`DStarLite.repair` takes the lattice cells whose freedom changed and,
optionally, the robot's new cell: ``km`` grows by the heuristic from the last
start to the new one, the changed cells' neighbourhoods are brought up to
date and ComputeShortestPath runs again. :meth:`arrays` and
:meth:`from_arrays` give the whole state as plain arrays (a session stored
between requests).
"""

from __future__ import annotations

import math
import time

import numpy as np
from numpy.typing import NDArray

from solvers.errors import SolverTimeout
from solvers.navigation import _dstar

__all__ = ["CHUNK", "DStarLite", "GridSearch", "Plan", "warm_up"]

#: Queue pops of one compiled ComputeShortestPath call between two looks at the clock
#: (a few milliseconds: the time budget is honoured within about that much).
CHUNK = 20_000


class Plan:
    """A lattice path: flat cells from the robot to the goal (empty: no path) and its cost."""

    def __init__(self, cells: NDArray[np.int64], cost: float, expansions: int) -> None:
        self.cells = cells
        self.cost = cost
        self.expansions = expansions

    @property
    def found(self) -> bool:
        """True when a path exists on the known map."""
        return len(self.cells) > 0


def octile_cells(a: int, b: int, cols: int) -> float:
    """Octile distance [cells] between flat cells ``a`` and ``b``."""
    di, dj = abs(a // cols - b // cols), abs(a % cols - b % cols)
    return (di + dj) + (math.sqrt(2.0) - 2.0) * min(di, dj)


class GridSearch:
    """What an incremental search on the lattice ``free`` (rows x cols) holds in any case."""

    def __init__(self, free: NDArray[np.bool_], goal: int, corner_cutting: bool) -> None:
        rows, cols = free.shape
        self.rows, self.cols = int(rows), int(cols)
        self.free = free.reshape(-1)  # a view: the caller's lattice updates show through
        self.goal = int(goal)
        self.corner_cutting = bool(corner_cutting)

    def _limit(self, limit: int | None) -> int:
        """A path's cell limit: ``None`` is the whole map; at least the robot and one step."""
        return self.rows * self.cols if limit is None else max(limit, 2)


class DStarLite(GridSearch):
    """D* Lite from the robot (``start``) to ``goal`` on the lattice ``free`` (rows x cols)."""

    def __init__(
        self,
        free: NDArray[np.bool_],
        start: int,
        goal: int,
        *,
        corner_cutting: bool = False,
        state: dict[str, NDArray[np.generic]] | None = None,
    ) -> None:
        super().__init__(free, goal, corner_cutting)
        n = self.rows * self.cols
        if state is None:
            self.g = np.empty(n)
            self.rhs = np.empty(n)
            self.heap = np.empty(n, dtype=np.int64)
            self.k1 = np.empty(n)
            self.k2 = np.empty(n)
            self.pos = np.empty(n, dtype=np.int64)
            self.start = self.last = int(start)
            self.km = 0.0
            self.size = int(
                _dstar.initialize(
                    self.g,
                    self.rhs,
                    self.heap,
                    self.k1,
                    self.k2,
                    self.pos,
                    self.goal,
                    self.start,
                    self.cols,
                )
            )
            self.fresh = True
        else:
            self.g = np.asarray(state["g"], dtype=np.float64)
            self.rhs = np.asarray(state["rhs"], dtype=np.float64)
            self.heap = np.asarray(state["heap"], dtype=np.int64)
            self.k1 = np.asarray(state["k1"], dtype=np.float64)
            self.k2 = np.asarray(state["k2"], dtype=np.float64)
            self.pos = np.asarray(state["pos"], dtype=np.int64)
            scalars = state["scalars"]
            self.start, self.last, self.size = (int(v) for v in scalars[:3])
            self.km = float(state["km"][0])
            self.fresh = False
            if int(state.get("key_order", np.array([1]))[0]) != _dstar.KEY_ORDER:
                # A session stored before the tie rule changed: the same values, its
                # open list re-ordered (the heap is shared with the caller's arrays).
                _dstar.rekey(self.g, self.rhs, self.heap, self.k1, self.k2, self.pos, self.size)

    def arrays(self) -> dict[str, NDArray[np.generic]]:
        """The search state as arrays (heap entries past ``size`` are dropped)."""
        return {
            "g": self.g,
            "rhs": self.rhs,
            "heap": self.heap,
            "k1": self.k1,
            "k2": self.k2,
            "pos": self.pos,
            "scalars": np.array([self.start, self.last, self.size], dtype=np.int64),
            "km": np.array([self.km]),
            "key_order": np.array([_dstar.KEY_ORDER], dtype=np.int64),
        }

    def _compute(self, deadline: float | None) -> int:
        """ComputeShortestPath in chunks of :data:`CHUNK` pops, the clock checked between.

        Past ``deadline`` (``time.perf_counter()`` seconds) it raises
        :class:`SolverTimeout`; the state stays consistent (a later call
        continues the search where it stopped).
        """
        total = 0
        while True:
            self.size, expanded, done = _dstar.compute(
                self.free, self.g, self.rhs, self.heap, self.k1, self.k2, self.pos, self.size,
                self.goal, self.start, self.km, self.rows, self.cols, self.corner_cutting, CHUNK,
            )  # fmt: skip
            total += int(expanded)
            if done:
                return total
            if deadline is not None and time.perf_counter() > deadline:
                raise SolverTimeout(
                    f"D* Lite ran out of its time budget after {total} expansions",
                    loc=("time_budget",),
                )

    def plan(self, limit: int | None = None, deadline: float | None = None) -> Plan:
        """The first plan (ComputeShortestPath from scratch); ``limit``: as in :meth:`path`."""
        return self.path(self._compute(deadline), limit)

    def _move(self, start: int | None) -> None:
        """The robot at ``start`` (if given): ``km`` grows by the heuristic from the last start."""
        if start is not None:
            self.start = int(start)
        if self.start != self.last:
            self.km += octile_cells(self.last, self.start, self.cols)
            self.last = self.start

    def update(
        self, changed: NDArray[np.int64], start: int | None = None, deadline: float | None = None
    ) -> int:
        """Move the robot to ``start`` (if given), update ``changed`` cells, recompute.

        This is the paper's replanning step; the robot then moves to the
        neighbour minimising ``c + g`` (:meth:`path` extracts the whole walk).
        Returns the number of expansions; past ``deadline`` (``time.perf_counter()``
        seconds), :class:`SolverTimeout`.
        """
        self._move(start)
        if changed.size:
            self.size = int(
                _dstar.update_cells(
                    self.free, self.g, self.rhs, self.heap, self.k1, self.k2, self.pos,
                    self.size, changed.astype(np.int64), self.goal, self.start, self.km,
                    self.rows, self.cols, self.corner_cutting,
                )
            )  # fmt: skip
        return self._compute(deadline)

    def repair(
        self,
        changed: NDArray[np.int64],
        start: int | None = None,
        limit: int | None = None,
        deadline: float | None = None,
    ) -> Plan:
        """:meth:`update`, then the repaired path (``limit``: as in :meth:`path`).

        One compiled call when the repair fits one chunk of :data:`CHUNK` pops
        (the usual case); otherwise the search goes on chunk by chunk as in
        :meth:`update`.
        """
        self._move(start)
        self.size, expanded, done, cells = _dstar.repair(
            self.free, self.g, self.rhs, self.heap, self.k1, self.k2, self.pos, self.size,
            changed.astype(np.int64, copy=False), self.goal, self.start, self.km, self.rows,
            self.cols, self.corner_cutting, CHUNK, self._limit(limit),
        )  # fmt: skip
        if not done:
            if deadline is not None and time.perf_counter() > deadline:
                raise SolverTimeout(
                    f"D* Lite ran out of its time budget after {expanded} expansions",
                    loc=("time_budget",),
                )
            return self.path(int(expanded) + self._compute(deadline), limit)
        cost = float(self.rhs[self.start]) if len(cells) else math.inf
        return Plan(cells, cost, int(expanded))

    def path(self, expanded: int = 0, limit: int | None = None, start: int | None = None) -> Plan:
        """The path from the robot (or ``start``) to the goal on the current values.

        ``expanded``: reported; ``limit``: at most that many cells (a prefix
        when the path is longer; :meth:`path` from its last cell continues it).
        """
        here = self.start if start is None else int(start)
        cells = _dstar.extract_path(
            self.free, self.g, self.rhs, here, self.goal, self.rows, self.cols,
            self.corner_cutting, self._limit(limit),
        )  # fmt: skip
        cost = float(self.rhs[here]) if len(cells) else math.inf
        return Plan(np.asarray(cells, dtype=np.int64), cost, expanded)


def warm_up() -> None:
    """Compile (or load from numba's cache) D* Lite, MPGAA*, the sensors and the loop's steps.

    A 3 x 3 lattice: a plan, an update, a repair, a path, both sensors, a
    session's reported cells (:meth:`KnownMap.observe`); then a whole
    simulated loop on 5 x 5 cells (also with a disc robot: the dilation); then
    MPGAA*'s (:func:`solvers.navigation.mpgaa.warm_up`).
    """
    from solvers.navigation.known_map import UNKNOWN, KnownMap
    from solvers.navigation.mpgaa import warm_up as warm_up_mpgaa
    from solvers.navigation.sensor import sense
    from solvers.navigation.simulate import SimulationProblem, simulate

    free = np.ones((3, 3), dtype=np.bool_)
    search = DStarLite(free, 0, 8)
    search.plan()
    free[1, 1] = False
    search.update(np.array([4], dtype=np.int64), start=1)
    search.path(0)
    free[1, 1] = True
    search.repair(np.array([4], dtype=np.int64), start=1, limit=2)
    sense(~free, (0, 0), 2.0, "rays")
    known = KnownMap(np.full((3, 3), UNKNOWN, dtype=np.uint8), 1.0, (0.0, 0.0), 0.0)
    known.observe(np.array([4], dtype=np.int64), np.array([0, 1], dtype=np.int64))
    for model, reach in (("disc", 0.0), ("rays", 0.2)):
        simulate(
            SimulationProblem(
                truth=np.zeros((5, 5), dtype=np.bool_), resolution=1.0, origin=(0.0, 0.0),
                reach_cells=reach, start=(2, 1), goal=(2, 3), range_cells=4.0, model=model,
            )
        )  # fmt: skip
    warm_up_mpgaa()
