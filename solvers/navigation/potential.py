"""A potential field that reacts to obstacles as they are sensed (one lattice step at a time).

The lecture's online use of the potential field (the ideas of
:mod:`solvers.paths.potential_field`, on the lattice): the potential of a
cell is a conic attraction, its distance [cells] to the goal, plus Khatib's
repulsion ``eta/2 (1/d - 1/d0)^2`` from the nearest *known* blocked cell at
gap ``d < d0`` (centre distance less the robot's radius), with
``eta = d0^3 / 4`` (the repulsion balances the unit pull at ``d = d0 / 2``).
The robot steps to the allowed neighbour (free on the known lattice, both
side cells free for a diagonal) of least potential. It is stuck, and says
so, in a local minimum (no neighbour lower than its cell) or when it comes
back to a cell for the third time (an oscillation).
"""

from __future__ import annotations

import math

import numpy as np

from solvers.navigation._dstar import DI, DJ
from solvers.navigation.known_map import BLOCKED, KnownMap

__all__ = ["PotentialStepper"]

#: Influence distance [cells] of the repulsion beyond the robot's radius.
INFLUENCE = 3.0
#: Visits of one cell that count as an oscillation.
MAX_VISITS = 3


class PotentialStepper:
    """Greedy descent on the sensed potential; :meth:`step` is ``None`` when stuck."""

    def __init__(self, known: KnownMap, goal: int, corner_cutting: bool) -> None:
        self.known = known
        self.goal = goal
        self.corner_cutting = corner_cutting
        self.d0 = INFLUENCE
        self.eta = self.d0**3 / 4.0
        self.visits: dict[int, int] = {}
        self.evaluations = 0
        self.note: str | None = None

    def potential(self, cell: int) -> float:
        """Attraction plus repulsion of ``cell`` on the map known now."""
        self.evaluations += 1
        rows, cols = self.known.shape
        i, j = divmod(cell, cols)
        gi, gj = divmod(self.goal, cols)
        value = math.hypot(i - gi, j - gj)
        reach = self.known.reach_cells
        k = math.ceil(self.d0 + reach) + 1
        i0, i1, j0, j1 = max(0, i - k), min(rows, i + k + 1), max(0, j - k), min(cols, j + k + 1)
        bi, bj = np.nonzero(self.known.state[i0:i1, j0:j1] == BLOCKED)
        if bi.size:
            gap = float(np.min(np.hypot(bi + i0 - i, bj + j0 - j))) - reach
            gap = max(gap, 1e-3)
            if gap < self.d0:
                value += 0.5 * self.eta * (1.0 / gap - 1.0 / self.d0) ** 2
        return value

    def step(self, robot: int) -> int | None:
        """The next cell, or ``None`` (and :attr:`note`) when stuck."""
        rows, cols = self.known.shape
        self.visits[robot] = self.visits.get(robot, 0) + 1
        if self.visits[robot] >= MAX_VISITS:
            self.note = f"stuck: came back to cell {list(divmod(robot, cols))} {MAX_VISITS} times"
            return None
        free = self.known.free
        i, j = divmod(robot, cols)
        here = self.potential(robot)
        best, best_value = None, here
        for m in range(8):
            ni, nj = i + int(DI[m]), j + int(DJ[m])
            if not (0 <= ni < rows and 0 <= nj < cols) or not free[ni, nj]:
                continue
            if m >= 4 and not self.corner_cutting and not (free[ni, j] and free[i, nj]):
                continue
            value = self.potential(ni * cols + nj)
            if value < best_value:
                best, best_value = ni * cols + nj, value
        if best is None:
            self.note = f"stuck: cell {[i, j]} is a local minimum of the sensed potential"
        return best
