"""A navigation session: a known map, an incremental search and the robot, kept between requests.

The search is D* Lite (:mod:`.dstar_lite`) or MPGAA* (:mod:`.mpgaa`), named
by ``meta["planner"]`` (stored with the session; D* Lite when absent).

:meth:`NavigationSession.open` makes the first plan; :meth:`observe` records
cells seen blocked and free (and the robot's new cell) and repairs the plan.
:meth:`certificate` checks a plan afresh: every step on the known lattice
dilated again from the cell states, and the length against A* from scratch
on that lattice (jump point search, exact counts of moves).
:meth:`to_bytes` / :meth:`from_bytes` store the whole state as one
``np.savez_compressed`` blob (cell states, the search's arrays, a JSON header).
"""

from __future__ import annotations

import io
import json
from typing import Any

import numpy as np
from numpy.typing import NDArray

from solvers.certificate import Certificate, combine
from solvers.errors import GoalInCollision, StartInCollision
from solvers.navigation.checks import goal_check, length_check, length_excess, steps_check
from solvers.navigation.dstar_lite import DStarLite, Plan
from solvers.navigation.known_map import BLOCKED, KnownMap, dilate
from solvers.navigation.mpgaa import MPGAAStar
from solvers.navigation.planners import LABELS, astar_plan

__all__ = ["SEARCHES", "NavigationSession"]

#: the incremental planners a session can keep, by name
SEARCHES: dict[str, type[DStarLite | MPGAAStar]] = {
    "dstar_lite": DStarLite,
    "mpgaa_star": MPGAAStar,
}


class NavigationSession:
    """What a session knows; ``meta`` is JSON-ready (sensor, counters, times)."""

    def __init__(
        self,
        known: KnownMap,
        search: DStarLite | MPGAAStar,
        meta: dict[str, Any],
    ) -> None:
        self.known = known
        self.search = search
        self.meta = meta

    @classmethod
    def open(
        cls,
        known: KnownMap,
        start: tuple[int, int],
        goal: tuple[int, int],
        corner_cutting: bool,
        meta: dict[str, Any],
        deadline: float | None = None,
    ) -> tuple[NavigationSession, Plan]:
        """Check the start and goal cells on the known lattice and make the first plan.

        ``meta["planner"]`` names the search (:data:`SEARCHES`; D* Lite when absent).

        Past ``deadline`` (``time.perf_counter()`` seconds) the search stops
        with :class:`solvers.errors.SolverTimeout`.
        """
        cols = known.shape[1]
        for name, cell, error in (
            ("start", start, StartInCollision),
            ("goal", goal, GoalInCollision),
        ):
            if not known.free[cell]:
                raise error(
                    f"{name} cell {list(cell)} is blocked on the known map "
                    f"(robot radius {known.reach_cells:g} cells)",
                    loc=(name,),
                )
        search = SEARCHES[meta.get("planner", "dstar_lite")](
            known.free, start[0] * cols + start[1], goal[0] * cols + goal[1],
            corner_cutting=corner_cutting,
        )  # fmt: skip
        session = cls(known, search, dict(meta, observations=0))
        return session, search.plan(deadline=deadline)

    def observe(
        self,
        blocked: NDArray[np.int64],
        free: NDArray[np.int64],
        position: tuple[int, int] | None,
        deadline: float | None = None,
    ) -> Plan:
        """Record the cells, move the robot, repair; the robot's cell must stay free.

        Past ``deadline`` (``time.perf_counter()`` seconds) the repair stops
        with :class:`solvers.errors.SolverTimeout` (this object is then not to
        be stored: its map has the observation, its search only part of it).
        """
        changed = self.known.observe(blocked, free)
        self.meta["observations"] = int(self.meta.get("observations", 0)) + 1
        cols = self.known.shape[1]
        robot = self.search.start if position is None else position[0] * cols + position[1]
        if not self.known.free.reshape(-1)[robot]:
            raise StartInCollision(
                f"the robot's cell {[robot // cols, robot % cols]} is blocked on the known map",
                loc=("position",),
            )
        return self.search.repair(changed, robot, deadline=deadline)

    @property
    def label(self) -> str:
        """The search's name as the certificate and diagnostics give it."""
        return LABELS[self.meta.get("planner", "dstar_lite")]

    def path(self) -> Plan:
        """The current plan (no search)."""
        return self.search.path()

    def certificate(self, plan: Plan) -> Certificate:
        """Steps, length and ends of ``plan`` checked afresh on the known map."""
        cols = self.known.shape[1]
        lattice = ~dilate(self.known.state == BLOCKED, self.known.reach_cells)
        oracle, _ = astar_plan(
            lattice, self.search.start, self.search.goal,
            corner_cutting=self.search.corner_cutting,
            jump_points=not self.search.corner_cutting,
        )  # fmt: skip
        cells = plan.cells.tolist()
        checks = [
            steps_check(lattice, cells, cols, self.search.corner_cutting, "the known map"),
            length_check(
                length_excess(plan, oracle, cols, self.known.resolution), 1, self.label, "A*"
            ),
        ]
        if cells:
            checks.append(goal_check(cells, self.search.goal, cols, self.known.resolution))
        return combine(0.0, checks)

    def to_bytes(self) -> bytes:
        """The whole state as one compressed ``.npz`` blob."""
        header = {
            **self.meta,
            "resolution": self.known.resolution,
            "origin": list(self.known.origin),
            "reach_cells": self.known.reach_cells,
            "goal": self.search.goal,
            "corner_cutting": self.search.corner_cutting,
        }
        buffer = io.BytesIO()
        arrays: dict[str, Any] = dict(
            self.search.arrays(),
            state=self.known.state,
            header=np.frombuffer(json.dumps(header).encode(), dtype=np.uint8),
        )
        np.savez_compressed(buffer, **arrays)
        return buffer.getvalue()

    @classmethod
    def from_bytes(cls, blob: bytes) -> NavigationSession:
        """Rebuild a session from :meth:`to_bytes`."""
        with np.load(io.BytesIO(blob)) as data:
            arrays = {name: data[name] for name in data.files}
        header = json.loads(arrays.pop("header").tobytes().decode())
        known = KnownMap(
            arrays.pop("state"),
            float(header.pop("resolution")),
            tuple(header.pop("origin")),
            float(header.pop("reach_cells")),
        )
        search = SEARCHES[header.get("planner", "dstar_lite")](
            known.free, 0, int(header.pop("goal")),
            corner_cutting=bool(header.pop("corner_cutting")), state=arrays,
        )  # fmt: skip
        return cls(known, search, header)
