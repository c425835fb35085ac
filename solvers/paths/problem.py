"""Plain inputs and outputs of a path method, its time budget and the method registry.

A path method is a function ``plan(problem, cspace, budget) -> PlannedPath``
registered under its request name::

    from solvers.paths.problem import PlannedPath, register_method

    @register_method("visibility")
    def plan_visibility(problem, cspace, budget) -> PlannedPath:
        ...

The module of a built-in method (``solvers.paths.<name>``) is imported on first
use by :func:`get_method`, so registering is all a method module has to do.
The dispatcher (:func:`solvers.paths.planner.plan_path`) has already checked
that the start and the goal lie in the bounds and are collision-free; the
method returns a path whose first row is ``problem.start`` and last row
``problem.goal`` exactly, and the dispatcher verifies it.
"""

from __future__ import annotations

import importlib
import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from importlib.util import find_spec

import numpy as np
from numpy.typing import NDArray

from solvers.errors import InvalidInput, SolverTimeout, TooLarge
from solvers.paths.cspace import ConfigurationSpace
from solvers.paths.world import Robot, World

__all__ = [
    "METHOD_MODULES",
    "Budget",
    "PathLimits",
    "PathMethod",
    "PathProblem",
    "PlannedPath",
    "empty_motion",
    "get_method",
    "method_names",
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
    settings by name.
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


@dataclass
class PlannedPath:
    """What a method returns: the waypoints and how they were found.

    ``path`` is ``(N, 2)`` or ``(N, 3)``, from ``start`` to ``goal`` exactly;
    ``debug`` holds the decomposition for drawing (cells, regions, edges) when
    the request asked for it.
    """

    path: NDArray[np.float64]
    formulation: str
    solver: str
    status: str = "found"
    iterations: int | None = None
    notes: list[str] = field(default_factory=list)
    timings: dict[str, float] = field(default_factory=dict)
    debug: dict[str, object] | None = None


class Budget:
    """Wall-clock budget of one request [s]; :meth:`check` raises when it is spent."""

    def __init__(self, seconds: float) -> None:
        self.seconds = float(seconds)
        self.started = time.perf_counter()
        self.deadline = self.started + self.seconds

    @property
    def remaining(self) -> float:
        """Seconds left (negative once spent)."""
        return self.deadline - time.perf_counter()

    def check(self, phase: str) -> None:
        """Raise :class:`SolverTimeout` if the budget is spent, naming ``phase``."""
        if time.perf_counter() > self.deadline:
            raise SolverTimeout(
                f"{phase} exceeded the time budget of {self.seconds:g} s per request "
                "(time_budget); use a coarser resolution or a smaller map",
                loc=("time_budget",),
                extras={"limit": self.seconds},
            )


PathMethod = Callable[[PathProblem, ConfigurationSpace, Budget], PlannedPath]

#: Request name -> module that registers the method on import.
METHOD_MODULES: dict[str, str] = {
    "grid": "solvers.paths.grid",
    "quadtree": "solvers.paths.quadtree",
    "visibility": "solvers.paths.visibility",
    "triangulation": "solvers.paths.triangulation",
    "topological": "solvers.paths.topological",
    "potential_field": "solvers.paths.potential_field",
}

_REGISTRY: dict[str, PathMethod] = {}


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


def register_method(name: str) -> Callable[[PathMethod], PathMethod]:
    """Register ``fn`` as the planner of method ``name`` (decorator)."""

    def decorate(fn: PathMethod) -> PathMethod:
        _REGISTRY[name] = fn
        return fn

    return decorate


def method_names() -> list[str]:
    """Every method name a request may use."""
    return sorted(set(METHOD_MODULES) | set(_REGISTRY))


def get_method(name: str) -> PathMethod:
    """Return the planner registered as ``name`` (importing its module on first use)."""
    if name not in _REGISTRY and name in METHOD_MODULES:
        try:
            importlib.import_module(METHOD_MODULES[name])
        except ModuleNotFoundError as exc:
            if exc.name != METHOD_MODULES[name]:
                raise
    if name not in _REGISTRY:
        present = sorted(
            set(_REGISTRY) | {m for m, module in METHOD_MODULES.items() if find_spec(module)}
        )
        raise InvalidInput(
            f"method = {name!r} is not available in this build; available: {present}",
            loc=("method",),
        )
    return _REGISTRY[name]
