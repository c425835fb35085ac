"""Plain inputs and outputs of a path method: :class:`PathProblem`, :class:`PlannedPath`.

A path method is one module of :mod:`solvers.paths.methods` that registers a
function ``plan(problem, cspace, budget) -> PlannedPath`` in
:data:`solvers.paths.registry.PATH_METHODS` (see that module). The dispatcher
(:func:`solvers.paths.planner.plan_path`) has already checked that the start
and the goal lie in the bounds and are collision-free; the method returns a
path whose first row is ``problem.start`` and last row ``problem.goal``
exactly, and the dispatcher verifies it. The time budget is the shared
:class:`solvers.budget.Budget`.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from solvers.budget import Budget
from solvers.errors import TooLarge
from solvers.paths.registry import PATH_METHODS, PathMethod
from solvers.paths.world import Robot, World

__all__ = [
    "Budget",
    "PathLimits",
    "PathMethod",
    "PathProblem",
    "PlannedPath",
    "empty_motion",
    "get_method",
    "method_names",
    "path_budget",
    "register_method",
]


@dataclass(frozen=True)
class PathLimits:
    """Caps against abuse; a request over one gets :class:`TooLarge` naming it."""

    max_cells: int = 4_000_000
    max_vertices: int = 20_000
    max_theta_slices: int = 360
    max_path_points: int = 200_000
    max_shape_work: int = 50_000
    time_budget: float = 20.0

    def check_shapes(self, obstacles: int, slices: int) -> None:
        """Raise :class:`TooLarge` when growing the obstacles for every slice is too much work."""
        work = obstacles * slices
        if work > self.max_shape_work:
            raise TooLarge(
                f"growing {obstacles} obstacle polygons for {slices} heading slices is "
                f"{work} Minkowski sums; the limit is {self.max_shape_work} (max_shape_work): "
                "use fewer theta_slices, or a coarser occupancy",
                loc=("theta_slices",) if slices > 1 else ("occupancy",),
                extras={"limit": self.max_shape_work, "work": work},
            )

    def check_cells(self, cells: int, what: str, loc: tuple[str | int, ...]) -> None:
        """Raise :class:`TooLarge` when ``cells`` exceeds ``max_cells``."""
        if cells > self.max_cells:
            raise TooLarge(
                f"{what} needs {cells} cells; the limit is {self.max_cells} (max_cells)",
                loc=loc,
                extras={"limit": self.max_cells, "cells": cells},
            )


@dataclass(frozen=True)
class PathProblem:
    """One planning request as plain values.

    ``start`` and ``goal`` have 2 entries (``x, y`` [m]) or 3 for a turning
    robot (``x, y, theta`` [rad]); ``resolution`` [m] is the grid cell size
    (``None``: the method's default); ``clearance`` [m] the required gap
    between the robot and every obstacle; ``options`` carries method-specific
    settings by name; ``costs`` (``(rows, cols)`` of the occupancy grid, finite,
    >= 1; ``None``: uniform) are per-cell traversal cost multipliers (``grid`` only).
    """

    method: str
    world: World
    robot: Robot
    start: NDArray[np.float64]
    goal: NDArray[np.float64]
    resolution: float | None = None
    clearance: float = 0.0
    connectivity: int = 8
    corner_cutting: bool = False
    debug: bool = False
    strict: bool = True
    theta_slices: int = 32
    limits: PathLimits = field(default_factory=PathLimits)
    options: Mapping[str, object] = field(default_factory=dict)
    costs: NDArray[np.float64] | None = None


@dataclass
class PlannedPath:
    """What a method returns: the waypoints and how they were found.

    ``path`` is ``(N, 2)`` or ``(N, 3)``, from ``start`` to ``goal`` exactly;
    ``debug`` holds the decomposition for drawing (cells, regions, edges) when
    the request asked for it; ``cost`` the total weighted cost of a search on
    per-cell costs (``None`` without them).
    """

    path: NDArray[np.float64]
    formulation: str
    solver: str
    status: str = "found"
    iterations: int | None = None
    notes: list[str] = field(default_factory=list)
    timings: dict[str, float] = field(default_factory=dict)
    debug: dict[str, object] | None = None
    cost: float | None = None


def path_budget(limits: PathLimits) -> Budget:
    """The :class:`Budget` of one path request (its message says what to change)."""
    return Budget(limits.time_budget, hint="use a coarser resolution or a smaller map")


def empty_motion(problem: PathProblem) -> PlannedPath | None:
    """The two-point path of a request whose start equals its goal (no search), else None."""
    if not np.array_equal(problem.start, problem.goal):
        return None
    return PlannedPath(
        path=np.array([problem.start, problem.goal]),
        formulation="start equals goal: the empty motion",
        solver="none",
        iterations=0,
        notes=["start equals goal; no search"],
    )


def register_method(
    name: str,
    *,
    fields: frozenset[str] | set[str] = frozenset(),
    flags: frozenset[str] | set[str] = frozenset(),
    summary: str = "",
) -> Callable[[PathMethod], PathMethod]:
    """Register ``fn`` as method ``name`` in :data:`PATH_METHODS` (decorator).

    Kept for plug-ins outside :mod:`solvers.paths.methods` (the built-in
    methods call ``PATH_METHODS.register`` themselves).
    """
    return PATH_METHODS.register(name, fields=fields, flags=flags, summary=summary)


def method_names() -> list[str]:
    """Every method name a request may use."""
    return list(PATH_METHODS.names())


def get_method(name: str) -> PathMethod:
    """The plan function registered as ``name`` (:class:`InvalidInput` if unknown)."""
    return PATH_METHODS.info(name).plan
