"""``POST /v1/paths``: request model -> :class:`PathProblem` -> response model."""

from __future__ import annotations

from dataclasses import replace
from typing import Any

import numpy as np

from schemas import Diagnostics
from schemas.paths import PathRequest, PathResponse
from service.adapters.motion import verification_model
from service.adapters.ros import as_occupancy
from service.settings import Settings
from solvers.budget import Budget
from solvers.errors import InvalidInput
from solvers.paths import (
    Obstacle,
    PathLimits,
    PathProblem,
    PathResult,
    Robot,
    World,
    box_obstacle,
    check_fields,
    circle_obstacle,
    occupancy_from_rows,
    plan_path,
    polygon_obstacle,
)
from solvers.paths.registry import describe_method, describe_methods

__all__ = [
    "check_request_fields",
    "documented_examples",
    "methods_description",
    "plan_request",
    "to_problem",
    "to_response",
]


def _obstacles(request: PathRequest) -> list[Obstacle]:
    out: list[Obstacle] = []
    for index, spec in enumerate(request.obstacles):
        if spec.type == "polygon":
            out.append(polygon_obstacle(np.asarray(spec.vertices, dtype=float), index))
        elif spec.type == "circle":
            out.append(circle_obstacle(spec.center, spec.radius, index))
        else:
            out.append(box_obstacle(spec.center, spec.size, spec.angle, index))
    return out


def check_request_fields(request: PathRequest) -> None:
    """Refuse a field the request's method does not read (explicitly set, not null)."""
    given = {name for name in request.model_fields_set if getattr(request, name) is not None}
    check_fields(request.method, given, request.options)


def _costs(request: PathRequest, shape: tuple[int, int] | None) -> np.ndarray | None:
    """The per-cell costs as an array of the occupancy's shape (refused otherwise)."""
    if request.costs is None:
        return None
    if shape is None:
        raise InvalidInput(
            "costs are per cell of an occupancy grid; give an occupancy, or leave costs out",
            loc=("costs",),
        )
    rows, cols = shape
    widths = sorted({len(row) for row in request.costs})
    if len(request.costs) != rows or widths != [cols]:
        got = f"{len(request.costs)} rows of " + " or ".join(str(w) for w in widths)
        raise InvalidInput(
            f"costs must have the occupancy's shape, {rows} rows of {cols}; got {got}",
            loc=("costs",),
            extras={"rows": rows, "cols": cols},
        )
    return np.asarray(request.costs, dtype=float)


def to_problem(request: PathRequest, settings: Settings) -> PathProblem:
    """Translate the request into plain inputs (fields checked, occupancy parsed).

    Parsing the occupancy grid and building the world count against the time
    budget: the planner gets what is left of it.
    """
    check_request_fields(request)
    budget = settings.solve_timeout
    if request.time_budget is not None:
        budget = min(budget, request.time_budget)
    limits = PathLimits(time_budget=budget)
    parsing = Budget(budget, hint="send a smaller or coarser occupancy grid")
    occupancy = None
    if request.occupancy is not None:
        spec = as_occupancy(request.occupancy)  # a ROS OccupancyGrid too
        occupancy = occupancy_from_rows(spec.rows, spec.resolution, spec.origin, limits.max_cells)
    if request.bounds is not None:
        x0, y0, x1, y1 = request.bounds
        bounds = (x0, y0, x1, y1)
    else:
        assert occupancy is not None  # the request model demands one of them
        bounds = occupancy.bounds
    obstacles = occupancy.obstacles() if occupancy is not None else _obstacles(request)
    world = World.build(bounds, obstacles, occupancy)
    parsing.check("parsing the occupancy grid and building the world")
    limits = replace(limits, time_budget=parsing.remaining)
    r = request.robot
    robot = Robot(
        shape=r.shape,
        radius=r.radius,
        width=r.width,
        length=r.length,
        turns=len(request.start) == 3,
        heading=r.heading,
    )
    return PathProblem(
        method=request.method,
        world=world,
        robot=robot,
        start=np.asarray(request.start, dtype=float),
        goal=np.asarray(request.goal, dtype=float),
        resolution=request.resolution,
        clearance=request.clearance,
        connectivity=request.connectivity,
        corner_cutting=request.corner_cutting,
        debug=request.debug,
        strict=request.strict,
        theta_slices=request.theta_slices,
        limits=limits,
        options=dict(request.options),
        costs=_costs(request, None if occupancy is None else occupancy.shape),
    )


def to_response(result: PathResult) -> PathResponse:
    """Translate a verified result to the wire."""
    planned = result.planned
    return PathResponse(
        method=result.method,
        path=result.path.tolist(),
        length=result.length,
        min_clearance=result.min_clearance,
        verification=verification_model(result.certificate.certificate),
        diagnostics=Diagnostics(
            formulation=planned.formulation,
            solver=planned.solver,
            status=planned.status,
            timings=result.timings,
            iterations=planned.iterations,
            notes=planned.notes,
        ),
        cost=planned.cost,
        debug=planned.debug,
    )


def plan_request(request: PathRequest, settings: Settings) -> PathResponse:
    """Run one path request end to end (in a worker thread)."""
    return to_response(plan_path(to_problem(request, settings)))


def methods_description(intro: str) -> str:
    """``intro``, then every method with the fields it reads (OpenAPI, from the registry)."""
    return f"{intro}\n\n{describe_methods()}"


def documented_examples(examples: dict[str, dict[str, Any]]) -> dict[str, dict[str, Any]]:
    """The named examples, each description ending with its method's fields (from the registry)."""
    out: dict[str, dict[str, Any]] = {}
    for name, example in examples.items():
        own = example.get("description", "")
        note = describe_method(example["value"]["method"])
        out[name] = {**example, "description": f"{own} {note}".strip()}
    return out
