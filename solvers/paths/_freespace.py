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
* :func:`corridors` and :meth:`PlanarSetup.through_corridors`: free space is
  *closed* (a configuration is free iff the robot keeps at least the clearance
  from every obstacle, equality included). Where two C-obstacles touch along a
  piece of boundary (two obstacles exactly ``2 (r + clearance)`` apart), that
  piece is free, but it has no area, so the polygonal free region (the bounds
  minus the union of the C-obstacles) loses it. Such *corridors* are the
  pieces of the C-obstacles' boundaries that lie in no C-obstacle's interior
  and not on the free region; when the method finds no path inside one free
  part, the route runs through them: a shortest chain start -> corridor ->
  ... -> goal (Dijkstra), each leg inside one free part planned by the
  method itself, each corridor walked along its boundary pieces.
"""

from __future__ import annotations

import heapq
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np
import shapely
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
    "Leg",
    "PlanarSetup",
    "attach",
    "component_of",
    "corridors",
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
#: Most corridor ends that join the free parts (the legs between them grow with the square).
MAX_CORRIDOR_PORTS = 64

Leg = Callable[[NDArray[np.float64], NDArray[np.float64]], NDArray[np.float64] | None]
"""A method's planar path between two points of one free part (``k x 2``), or ``None``."""


def corridors(space: ConfigurationSpace, free: BaseGeometry) -> NDArray[np.float64]:
    """Boundary pieces ``(n, 2, 2)`` of the C-obstacles that are free but have no area.

    The C-obstacles' boundaries are noded together; a piece is a corridor when
    its midpoint lies inside the bounds, in no C-obstacle's interior and not
    on the free region (between two pieces' nodes nothing changes, so the
    midpoint decides for the whole piece). None when the disc the obstacles
    grow by is zero (obstacles that merely touch would leave seams).
    """
    parts = [p for p in space.parts() if not p.is_empty]
    grows = space.clearance + space.robot.inflation > 0.0
    if not parts or not grows:
        return np.zeros((0, 2, 2))
    lines = shapely.union_all(shapely.boundary(np.asarray(parts, dtype=object)))
    coords = [np.asarray(g.coords, dtype=float) for g in getattr(lines, "geoms", [lines])]
    pieces = [np.stack([c[:-1], c[1:]], axis=1) for c in coords if len(c) > 1]
    if not pieces:
        return np.zeros((0, 2, 2))
    segments = np.concatenate(pieces)
    mids = shapely.points(0.5 * (segments[:, 0] + segments[:, 1]))
    x0, y0, x1, y1 = space.bounds
    keep = shapely.covered_by(mids, shapely.box(x0, y0, x1, y1)) & ~shapely.covered_by(mids, free)
    inside = shapely.STRtree(parts).query(mids, predicate="within")[0]
    keep[inside] = False
    return segments[keep]


def _corridor_route(
    setup: PlanarSetup, leg: Leg, check: Callable[[str], None]
) -> list[NDArray[np.float64]] | None:
    """Shortest start -> ... -> goal chain of legs (one free part each) and corridors."""
    segments = corridors(setup.space, setup.free)
    if segments.shape[0] == 0:
        return None
    ends, index = np.unique(segments.reshape(-1, 2), axis=0, return_inverse=True)
    index = index.reshape(-1, 2)
    nodes = [setup.start, setup.goal, *ends]
    adjacency: dict[int, list[tuple[int, float, NDArray[np.float64]]]] = {}
    for a, b in index:
        a, b = int(a) + 2, int(b) + 2
        step = float(np.hypot(*(nodes[b] - nodes[a])))
        adjacency.setdefault(a, []).append((b, step, np.stack([nodes[a], nodes[b]])))
        adjacency.setdefault(b, []).append((a, step, np.stack([nodes[b], nodes[a]])))
    part_of = {k: component_of(setup.free, nodes[k]) for k in range(len(nodes))}
    ports = [k for k in range(len(nodes)) if part_of[k] is not None]
    if len(ports) > MAX_CORRIDOR_PORTS + 2:
        return None
    for i, a in enumerate(ports):
        for b in ports[i + 1 :]:
            if part_of[a] != part_of[b]:
                continue
            check("routing through zero-width corridors")
            found = leg(nodes[a], nodes[b])
            if found is None:
                continue
            length = float(np.sum(np.hypot(*np.diff(found, axis=0).T)))
            adjacency.setdefault(a, []).append((b, length, found))
            adjacency.setdefault(b, []).append((a, length, found[::-1]))
    best = {0: 0.0}
    back: dict[int, tuple[int, NDArray[np.float64]]] = {}
    queue = [(0.0, 0)]
    while queue:
        cost, k = heapq.heappop(queue)
        if k == 1:
            break
        if cost > best.get(k, np.inf):
            continue
        for n, step, piece in adjacency.get(k, []):
            if cost + step < best.get(n, np.inf):
                best[n] = cost + step
                back[n] = (k, piece)
                heapq.heappush(queue, (cost + step, n))
    if 1 not in back:
        return None
    chain: list[NDArray[np.float64]] = []
    k = 1
    while k != 0:
        k, piece = back[k]
        chain[:0] = list(piece)
    return chain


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
    routed: list[str] = field(default_factory=list)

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

    def through_corridors(self, leg: Leg, budget: Budget) -> list[NDArray[np.float64]] | None:
        """Planar points start -> goal through the corridors (module docstring), or ``None``.

        ``budget`` is checked before every leg (it raises ``SolverTimeout``).
        """
        chain = _corridor_route(self, leg, budget.check)
        if chain is not None:
            self.routed.append(
                "the route passes a corridor of zero width (C-obstacles touching along their "
                "boundary: the robot keeps exactly the clearance there)"
            )
        return chain

    def notes(self) -> list[str]:
        """What a user should know about how the ends and the heading were handled."""
        out = list(self.routed)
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
