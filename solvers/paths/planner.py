"""The dispatcher: check the request, build the C-space, run a method, verify its path.

:func:`plan_path` is the only entry point the service calls. It owns every
check that does not depend on the method: start and goal inside the bounds and
of the right length, start and goal clear of every obstacle by ``clearance``
with the robot's real shape (:class:`StartInCollision` /
:class:`GoalInCollision`), the time budget, and the certificate: a path that
fails :func:`solvers.paths.verify.verify_path` raises
:class:`VerificationFailed` unless ``problem.strict`` is false.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from solvers.budget import Budget
from solvers.errors import (
    GoalInCollision,
    InvalidInput,
    StartInCollision,
    TooLarge,
    VerificationFailed,
)
from solvers.paths._astar import warm_up
from solvers.paths.cspace import ConfigurationSpace
from solvers.paths.problem import PathProblem, PlannedPath, path_budget
from solvers.paths.registry import NUMBA_KERNELS, PATH_METHODS
from solvers.paths.verify import PathCertificate, verify_path

__all__ = ["PathResult", "plan_path", "start_budget"]


@dataclass(frozen=True)
class PathResult:
    """A verified path: waypoints, planar length [m], proven clearance [m], how it was found."""

    method: str
    path: NDArray[np.float64]
    length: float
    min_clearance: float
    certificate: PathCertificate
    planned: PlannedPath
    timings: dict[str, float] = field(default_factory=dict)


def _fmt(values: NDArray[np.float64]) -> str:
    return "[" + ", ".join(f"{float(v):g}" for v in values) + "]"


def _check_endpoint(problem: PathProblem, which: str) -> None:
    point = problem.start if which == "start" else problem.goal
    world = problem.world
    dims = 3 if problem.robot.turns else 2
    if len(point) != dims:
        what = "(x, y, theta) for a turning robot" if dims == 3 else "(x, y)"
        raise InvalidInput(
            f"{which} has {len(point)} entries; this robot needs {dims}: {what}", loc=(which,)
        )
    if not world.contains(point):
        b = world.bounds
        raise InvalidInput(
            f"{which} = {_fmt(point)} lies outside bounds [{b[0]:g}, {b[1]:g}, {b[2]:g}, {b[3]:g}]",
            loc=(which,),
        )
    theta = float(point[2]) if dims == 3 else None
    footprint = problem.robot.footprint(float(point[0]), float(point[1]), theta)
    gaps, nearest = world.distances.nearest([footprint])
    gap = float(gaps[0]) - problem.robot.inflation
    if gap < problem.clearance:
        error = StartInCollision if which == "start" else GoalInCollision
        obstacle = world.all_obstacles[nearest[0]]
        relation = "overlaps" if gap <= 0.0 else f"is {gap:.6g} m from"
        raise error(
            f"{which} = {_fmt(point)}: the robot {relation} {obstacle.label}, "
            f"closer than clearance = {problem.clearance:g} m",
            loc=(which,),
            extras={"distance": max(gap, 0.0), "clearance": problem.clearance},
        )


def _check_problem(problem: PathProblem) -> None:
    limits = problem.limits
    if problem.robot.turns and not problem.robot.elongated:
        raise InvalidInput(
            f"a {problem.robot.shape} robot does not turn: give start and goal as [x, y]",
            loc=("start",),
        )
    if problem.theta_slices > limits.max_theta_slices:
        raise TooLarge(
            f"theta_slices = {problem.theta_slices} exceeds the limit "
            f"{limits.max_theta_slices} (max_theta_slices)",
            loc=("theta_slices",),
            extras={"limit": limits.max_theta_slices},
        )
    world = problem.world
    vertices = (
        0 if world.occupancy else sum(len(o.region.exterior.coords) - 1 for o in world.obstacles)
    )
    if vertices > limits.max_vertices:
        raise TooLarge(
            f"the obstacles have {vertices} vertices in all; the limit is "
            f"{limits.max_vertices} (max_vertices)",
            loc=("obstacles",),
            extras={"limit": limits.max_vertices},
        )
    if problem.connectivity not in (4, 8):
        raise InvalidInput(
            f"connectivity = {problem.connectivity} must be 4 or 8", loc=("connectivity",)
        )


def start_budget(problem: PathProblem) -> Budget:
    """Start the request's :class:`Budget` (after compiling the method's kernels, if cold)."""
    if PATH_METHODS.info(problem.method).has(NUMBA_KERNELS):
        warm_up()  # a cold numba compile is not the request's time
    return path_budget(problem.limits)


def plan_path(problem: PathProblem, budget: Budget | None = None) -> PathResult:
    """Plan, verify and return a path (see the module docstring).

    ``budget``: the request's budget when the caller started it (``/v1/plans``);
    by default one starts here.
    """
    if budget is None:
        budget = start_budget(problem)
    t0 = time.perf_counter()
    _check_problem(problem)
    method = PATH_METHODS.info(problem.method).plan
    _check_endpoint(problem, "start")
    _check_endpoint(problem, "goal")
    cspace = ConfigurationSpace(
        problem.world, problem.robot, problem.clearance, problem.theta_slices, budget.check
    )
    t1 = time.perf_counter()
    planned = method(problem, cspace, budget)
    t2 = time.perf_counter()
    path = np.asarray(planned.path, dtype=float)
    if len(path) > problem.limits.max_path_points:
        raise TooLarge(
            f"the path has {len(path)} waypoints; the limit is "
            f"{problem.limits.max_path_points} (max_path_points)",
            loc=("resolution",),
            extras={"limit": problem.limits.max_path_points},
        )
    budget.check(f"method {problem.method!r}")
    certificate = verify_path(
        path, problem.world, problem.robot, problem.clearance, problem.start, problem.goal
    )
    t3 = time.perf_counter()
    if not certificate.ok and problem.strict:
        failed = [c for c in certificate.checks if not c.ok]
        first = failed[0]
        where = f" at piece {first.segment}" if first.segment is not None else ""
        raise VerificationFailed(
            f"the {problem.method} path failed its certificate: {first.kind} {first.quantity}"
            f"{where} is {first.actual:.9g}, expected {first.expected:.9g} ({first.note})",
            loc=("method",),
            extras={
                "failed_checks": [
                    {
                        "kind": c.kind,
                        "quantity": c.quantity,
                        "expected": c.expected,
                        "actual": c.actual,
                        "segment": c.segment,
                    }
                    for c in failed
                ]
            },
        )
    min_clearance = certificate.min_clearance
    if not math.isfinite(min_clearance):
        min_clearance = float(np.finfo(float).max)
    timings = {"prepare": t1 - t0, "plan": t2 - t1, "verify": t3 - t2, **planned.timings}
    return PathResult(
        method=problem.method,
        path=path,
        length=certificate.length,
        min_clearance=min_clearance,
        certificate=certificate,
        planned=planned,
        timings=timings,
    )
