"""Shared plumbing of the polygonal (x, y) methods: which C-space, joining it, headings.

* :func:`planar_space`: the C-space a polygonal method plans in. A translating
  robot uses its own; a turning robot (rod, rectangle) is planned as its
  *enclosing disc* of radius ``reach``, which contains the robot at every
  heading, so the heading may change anywhere along the path. The disc is
  grown by the certificate's sweep tolerance, the margin by which its sampled
  bound of a turning piece may undershoot.
* :func:`attach`: C-obstacles are conservative polygons (straight edges
  exact, arcs circumscribed, :func:`solvers.paths.growth.safe_buffer`),
  slightly larger than the exact grown obstacles at corners and circles. A
  start or goal that keeps the clearance exactly may lie in that thin margin;
  it joins the polygonal free region by a short straight piece to the nearest
  free point, proven with exact distances
  (:func:`solvers.paths.verify.segment_clearances`) or rejected as
  :class:`NoPath`.
* :func:`with_heading`: a planar path becomes ``(x, y, theta)`` rows for a
  turning robot, the heading interpolated by arc length from the start's to
  the goal's.
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from shapely.geometry import Point
from shapely.geometry.base import BaseGeometry
from shapely.ops import nearest_points

from solvers.errors import NoPath
from solvers.paths.cspace import ConfigurationSpace
from solvers.paths.problem import Budget, PathProblem
from solvers.paths.verify import segment_clearances, sweep_tolerance, world_scale
from solvers.paths.world import Robot

__all__ = [
    "PlanarSetup",
    "attach",
    "component_of",
    "drop_repeats",
    "growth_text",
    "join_pieces",
    "no_path_between",
    "planar_robot",
    "planar_space",
    "prepare_planar",
    "with_heading",
]

#: Relative tolerance (times the world's size) of the exact clearance of a joining piece.
_JOIN_TOLERANCE = 1e-9


def planar_robot(problem: PathProblem, cspace: ConfigurationSpace) -> Robot:
    """Return the robot a polygonal method plans for: itself, or its enclosing disc if it turns."""
    if cspace.turning:
        return Robot("circle", radius=problem.robot.reach + sweep_tolerance(problem.world))
    return problem.robot


def growth_text(problem: PathProblem) -> str:
    """How far the C-obstacles of a polygonal method are grown, in words and metres."""
    robot, clearance = problem.robot, problem.clearance
    if robot.turns and robot.elongated:
        radius = robot.reach + sweep_tolerance(problem.world)
        return (
            f"the turning {robot.shape}'s enclosing disc radius {radius:g} m plus clearance "
            f"{clearance:g} m = {radius + clearance:g} m"
        )
    if robot.shape == "circle":
        return (
            f"the robot's radius {robot.radius:g} m plus clearance {clearance:g} m "
            f"= {robot.radius + clearance:g} m"
        )
    if robot.shape == "point":
        return f"clearance = {clearance:g} m (a point robot)"
    return f"the {robot.shape}'s shape (Minkowski sum) plus clearance = {clearance:g} m"


def planar_space(problem: PathProblem, cspace: ConfigurationSpace) -> ConfigurationSpace:
    """C-space of :func:`planar_robot` (``cspace`` itself for a translating robot)."""
    if not cspace.turning:
        return cspace
    return ConfigurationSpace(problem.world, planar_robot(problem, cspace), problem.clearance)


def component_of(free: BaseGeometry, point: NDArray[np.float64]) -> int | None:
    """Index of the polygon of ``free`` that covers ``point`` (``None`` if none does)."""
    parts = list(getattr(free, "geoms", [free]))
    where = Point(float(point[0]), float(point[1]))
    for k, part in enumerate(parts):
        if part.covers(where):
            return k
    return None


def attach(
    problem: PathProblem,
    cspace: ConfigurationSpace,
    free: BaseGeometry,
    which: str,
) -> list[NDArray[np.float64]]:
    """Planar points from the request's ``which`` end (``start``/``goal``) into ``free``.

    One point if the end lies in the closed free region; else the end and the
    nearest point of the region, when the joining piece keeps the clearance by
    exact distances. Raises :class:`NoPath` otherwise (or if ``free`` is empty).
    """
    point = np.asarray(problem.start if which == "start" else problem.goal, dtype=float)[:2]
    if free.is_empty:
        raise NoPath(
            f"the free space is empty: the obstacles grown by {growth_text(problem)} "
            "cover the whole bounds",
            loc=(which,),
        )
    if free.covers(Point(point[0], point[1])):
        return [point]
    nearest = nearest_points(free, Point(point[0], point[1]))[0]
    entry = np.array([nearest.x, nearest.y])
    robot = planar_robot(problem, cspace)
    piece = np.stack([point, entry]) if which == "start" else np.stack([entry, point])
    gap = float(segment_clearances(piece, problem.world, robot)[0]) - problem.clearance
    margin = float(np.hypot(*(entry - point)))
    if gap >= -_JOIN_TOLERANCE * world_scale(problem.world):
        return [point, entry]
    subject = (
        "the robot" if robot is problem.robot else f"its enclosing disc (radius {robot.radius:g} m)"
    )
    raise NoPath(
        f"{which} = [{point[0]:g}, {point[1]:g}] lies {margin:.3g} m inside the polygonal "
        f"C-obstacles and {subject} cannot reach their outside keeping clearance = "
        f"{problem.clearance:g} m (it comes within {problem.clearance + gap:.6g} m)",
        loc=(which,),
        extras={"distance_to_free_space": margin},
    )


def drop_repeats(rows: Sequence[NDArray[np.float64]]) -> NDArray[np.float64]:
    """Stack equal-length rows into a path, dropping exact repeats (at least two rows)."""
    path = np.array([np.asarray(r, dtype=float) for r in rows], dtype=float)
    keep = np.ones(path.shape[0], dtype=bool)
    keep[1:] = np.any(path[1:] != path[:-1], axis=1)
    path = path[keep]
    return path if path.shape[0] > 1 else np.concatenate([path, path])


def join_pieces(points: Sequence[NDArray[np.float64]]) -> NDArray[np.float64]:
    """Stack planar points (the first two entries of each) into a path without repeats."""
    return drop_repeats([np.asarray(p, dtype=float)[:2] for p in points])


def with_heading(
    planar: NDArray[np.float64], start: NDArray[np.float64], goal: NDArray[np.float64]
) -> NDArray[np.float64]:
    """Add the heading column for a turning robot (linear in arc length); ends exact."""
    if start.shape[0] < 3:
        out = planar.copy()
    else:
        steps = np.hypot(*np.diff(planar, axis=0).T)
        along = np.concatenate([[0.0], np.cumsum(steps)])
        total = along[-1]
        fraction = along / total if total > 0.0 else np.linspace(0.0, 1.0, planar.shape[0])
        theta = start[2] + (goal[2] - start[2]) * fraction
        out = np.column_stack([planar, theta])
    out[0] = start
    out[-1] = goal
    return out


def no_path_between(
    free: BaseGeometry,
    start: NDArray[np.float64],
    goal: NDArray[np.float64],
    problem: PathProblem,
    what: str,
) -> NoPath:
    """Build the :class:`NoPath` of a polygonal method, saying which free parts hold the ends."""
    parts = len(getattr(free, "geoms", [free]))
    a, b = component_of(free, start), component_of(free, goal)
    where = (
        f"the start lies in part {a} and the goal in part {b} of the {parts} disconnected "
        "parts of the free space"
        if a is not None and b is not None and a != b
        else "the goal is not reachable from the start"
    )
    return NoPath(
        f"no collision-free path ({what}): {where}; the obstacles are grown by "
        f"{growth_text(problem)}",
        loc=("goal",),
        extras={"free_space_parts": parts},
    )


@dataclass(frozen=True)
class PlanarSetup:
    """The polygonal free region of one request and its ends joined to it.

    ``head`` is the request's start followed by its entry point into ``free``
    when it lies in the conservative margin (see :func:`attach`); ``tail`` the
    goal's entry point (if any) followed by the goal. ``seconds`` [s] is the
    time spent building the region.
    """

    problem: PathProblem
    turning: bool
    space: ConfigurationSpace
    free: BaseGeometry
    head: list[NDArray[np.float64]]
    tail: list[NDArray[np.float64]]
    seconds: float

    @property
    def start(self) -> NDArray[np.float64]:
        """Planar start inside the free region [m]."""
        return self.head[-1]

    @property
    def goal(self) -> NDArray[np.float64]:
        """Planar goal inside the free region [m]."""
        return self.tail[0]

    def finish(self, planar: Sequence[NDArray[np.float64]]) -> NDArray[np.float64]:
        """The request's path: joining pieces around ``planar``, headings for a turning robot."""
        rows = join_pieces([*self.head[:-1], *planar, *self.tail[1:]])
        return with_heading(rows, self.problem.start, self.problem.goal)

    def notes(self) -> list[str]:
        """What a user should know about how the ends and the heading were handled."""
        out = []
        if len(self.head) > 1 or len(self.tail) > 1:
            out.append(
                "an end in the conservative margin of the C-obstacles joins by a short piece"
            )
        if self.turning:
            out.append(
                f"turning robot planned as its enclosing disc (radius {self.problem.robot.reach:g}"
                " m plus the sweep tolerance); heading interpolated along the path"
            )
        return out


def prepare_planar(
    problem: PathProblem, cspace: ConfigurationSpace, budget: Budget, method: str
) -> PlanarSetup:
    """Build the free region of :func:`planar_space` and join the start and goal to it."""
    began = time.perf_counter()
    space = planar_space(problem, cspace)
    free = space.free
    head = attach(problem, space, free, "start")
    tail = attach(problem, space, free, "goal")
    budget.check(f"{method}: building the free space")
    return PlanarSetup(
        problem, cspace.turning, space, free, head, tail, time.perf_counter() - began
    )
