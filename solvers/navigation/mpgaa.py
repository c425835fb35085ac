"""MPGAA* on a known-so-far grid: forward A* that learns its heuristic and reuses paths.

:class:`MPGAAStar` keeps the state of :mod:`solvers.navigation._mpgaa` (the
heuristic ``h`` and the stored path pointers ``nxt``) between searches, and
offers the interface of :class:`solvers.navigation.dstar_lite.DStarLite`:
:meth:`plan`, :meth:`repair` (the changed cells and the robot's cell),
:meth:`path`, :meth:`arrays` (a session stored between requests).

Every search starts afresh from the robot, as A* from scratch does, and is
exact on the known map for the same reason (an admissible heuristic); what is
kept only makes it shorter: a heuristic raised by earlier searches, and the
stop at the first cell whose stored path to the goal is still intact.
"""

from __future__ import annotations

import math
import time

import numpy as np
from numpy.typing import NDArray

from solvers.errors import SolverTimeout
from solvers.navigation import _mpgaa
from solvers.navigation.dstar_lite import CHUNK, GridSearch, Plan

__all__ = ["MPGAAStar", "octile_to"]


def octile_to(goal: int, rows: int, cols: int) -> NDArray[np.float64]:
    """The octile distance [cells] from every cell to ``goal``: the heuristic before any search."""
    di = np.abs(np.arange(rows) - goal // cols)[:, None]
    dj = np.abs(np.arange(cols) - goal % cols)[None, :]
    return ((di + dj) + (math.sqrt(2.0) - 2.0) * np.minimum(di, dj)).reshape(-1).astype(float)


class MPGAAStar(GridSearch):
    """MPGAA* from the robot (``start``) to ``goal`` on the lattice ``free`` (rows x cols)."""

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
        self.start = int(start)
        n = self.rows * self.cols
        self.h = octile_to(self.goal, self.rows, self.cols)
        if state is None:
            self.nxt = np.full(n, -1, dtype=np.int64)
            self.cost = math.inf  # of the last plan from self.start
        else:  # the octile distance, and the learnt values where they differ from it
            learnt = np.asarray(state["learnt"], dtype=np.int64)
            self.h[learnt] = np.asarray(state["learnt_h"], dtype=np.float64)
            self.nxt = np.asarray(state["nxt"], dtype=np.int64)
            self.start = int(state["scalars"][0])
            self.cost = float(state["cost"][0])
        # per-search scratch: search numbers, so nothing is reset between searches
        self.g = np.empty(n)
        # (search numbers fit 32 bits: a search object lives for one loop or one request)
        self.seen = np.zeros(n, dtype=np.int32)
        self.closed = np.zeros(n, dtype=np.int32)
        self.bad = np.zeros(n, dtype=np.int32)
        self.bad_line = np.zeros(n, dtype=np.int32)
        self.bad_bend = np.zeros(n, dtype=np.int32)
        self.parent = np.empty(n, dtype=np.int64)
        self.heap = np.empty(n, dtype=np.int64)
        self.k1 = np.empty(n)
        self.k2 = np.empty(n)
        self.pos = np.full(n, -1, dtype=np.int64)
        self.order = np.empty(n, dtype=np.int64)
        self.counter = 0

    def arrays(self) -> dict[str, NDArray[np.generic]]:
        """What is kept between searches, as arrays.

        The heuristic is stored where it differs from the octile distance
        (which is recomputed on load): the learnt cells are few, and the octile
        values of a whole map compress badly (2.4 MB for 2^20 cells, against
        0.1 MB for D* Lite's state).
        """
        learnt = np.flatnonzero(self.h != octile_to(self.goal, self.rows, self.cols))
        return {
            "learnt": learnt,
            "learnt_h": self.h[learnt],
            "nxt": self.nxt,
            "scalars": np.array([self.start], dtype=np.int64),
            "cost": np.array([self.cost]),
        }

    def _search(self, deadline: float | None) -> tuple[int, int]:
        """One A* from ``self.start`` in chunks of :data:`CHUNK` pops; (reached cell, pops)."""
        self.counter += 1
        size, n_closed, total = -1, 0, 0
        while True:
            size, n_closed, pops, reached, done = _mpgaa.search(
                self.free, self.h, self.nxt, self.g, self.seen, self.closed, self.parent,
                self.heap, self.k1, self.k2, self.pos, self.bad, self.bad_line, self.bad_bend,
                self.order,
                self.counter,
                size, n_closed, self.start, self.goal, self.rows, self.cols,
                self.corner_cutting, CHUNK,
            )  # fmt: skip
            total += int(pops)
            if done:
                return int(reached), total
            if deadline is not None and time.perf_counter() > deadline:
                self.pos[self.heap[:size]] = -1  # the open list is dropped with the search
                raise SolverTimeout(
                    f"MPGAA* ran out of its time budget after {total} expansions",
                    loc=("time_budget",),
                )

    def plan(self, limit: int | None = None, deadline: float | None = None) -> Plan:
        """A search from the robot's cell; ``limit``: as in :meth:`path`."""
        reached, pops = self._search(deadline)
        self.cost = float(self.g[reached] + self.h[reached]) if reached >= 0 else math.inf
        return self.path(pops, limit)

    def repair(
        self,
        changed: NDArray[np.int64],
        start: int | None = None,
        limit: int | None = None,
        deadline: float | None = None,
    ) -> Plan:
        """The robot at ``start`` (if given), the ``changed`` cells taken in, a new search.

        Cells that became free lower the heuristic first (:func:`._mpgaa.lower`);
        cells that became blocked need nothing: the heuristic stays consistent
        and a stored path through them fails its check.
        """
        if start is not None:
            self.start = int(start)
        changed = changed.astype(np.int64, copy=False)
        if changed.size:  # only the freed ones count
            _mpgaa.lower(
                self.free, self.h, self.nxt, self.heap, self.k1, self.k2, self.pos, changed,
                self.goal, self.rows, self.cols, self.corner_cutting,
            )  # fmt: skip
        return self.plan(limit, deadline)

    def path(self, expanded: int = 0, limit: int | None = None, start: int | None = None) -> Plan:
        """The last plan from the robot (or ``start``, a cell of it) along the stored pointers.

        ``expanded``: reported; ``limit``: at most that many cells (a prefix
        when the path is longer; :meth:`path` from its last cell continues it).
        """
        here = self.start if start is None else int(start)
        if self.cost == math.inf:
            return Plan(np.empty(0, dtype=np.int64), math.inf, expanded)
        cells = _mpgaa.extract(self.nxt, here, self.goal, self._limit(limit))
        cost = self.cost if here == self.start else float(self.h[here])
        return Plan(np.asarray(cells, dtype=np.int64), cost, expanded)


def warm_up() -> None:
    """Compile (or load from numba's cache) MPGAA*: a plan, a block, a freed cell, a path."""
    free = np.ones((3, 3), dtype=np.bool_)
    search = MPGAAStar(free, 0, 8)
    search.plan()
    free[1, 1] = False
    search.repair(np.array([4], dtype=np.int64), start=1)
    free[1, 1] = True
    search.repair(np.array([4], dtype=np.int64), start=1, limit=2)
    search.path(0)
