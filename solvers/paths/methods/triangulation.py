"""Triangulation (the generalized-cone family): paths through a triangulated free space.

1. The closed polygonal free region (C-obstacles of the robot grown by the
   clearance removed from the bounds) is cut into triangles by a *constrained
   Delaunay triangulation* (Shewchuk's Triangle, ``triangle`` on PyPI): every
   ring edge of the region is a constrained segment, the obstacles are holes,
   no Steiner points are added.
2. Two triangles are adjacent when they share an edge that is not a
   constrained segment (a *free* edge, or portal). The search graph has one
   node per free edge, at its midpoint; two free edges of one triangle are
   joined by the straight piece between their midpoints (it lies in the
   triangle, which is convex and free). The start and the goal join the free
   edges of every triangle that contains them.
3. A* (straight-line heuristic) finds the shortest such midpoint path: the
   course's "safest" path, keeping as far from the obstacles as the portals
   allow.
4. With ``options.shorten = true`` the midpoint path is pulled taut inside its
   channel of triangles by the funnel algorithm (the shortest path inside a
   triangulated sleeve, Lee and Preparata / the "simple stupid funnel"). The
   channel lies in the free region, so the shortened path keeps the requested
   clearance; it is never longer than the midpoint path and never shorter than
   the visibility method's global optimum.
"""

from __future__ import annotations

import itertools
import time
from dataclasses import dataclass

import numpy as np
import triangle as shewchuk
from numpy.typing import NDArray
from shapely.geometry.base import BaseGeometry

from solvers.errors import InvalidInput, SolverFailed
from solvers.paths._boundary import polygons_of
from solvers.paths._freespace import join_pieces, no_path_between, prepare_planar
from solvers.paths._graph import Adjacency, astar
from solvers.paths.cspace import ConfigurationSpace
from solvers.paths.problem import Budget, PathProblem, PlannedPath
from solvers.paths.registry import PATH_METHODS, TURNING_AS_DISC

__all__ = [
    "Channel",
    "Triangulation",
    "funnel",
    "midpoint_channel",
    "plan_triangulation",
    "triangulate_free",
]


@dataclass(frozen=True)
class Triangulation:
    """A constrained Delaunay triangulation of a free region.

    ``vertices`` (``n x 2``) [m]; ``triangles`` (``m x 3``) counter-clockwise
    vertex indices; ``neighbours[t, k]`` the triangle across the edge opposite
    vertex ``k`` of ``t`` (``-1``: none); ``free_edge[t, k]`` whether that edge
    is a portal (shared, not constrained); ``edge_id[t, k]`` its index in
    ``edges`` (``e x 2`` vertex pairs of the portals).
    """

    vertices: NDArray[np.float64]
    triangles: NDArray[np.int64]
    neighbours: NDArray[np.int64]
    free_edge: NDArray[np.bool_]
    edge_id: NDArray[np.int64]
    edges: NDArray[np.int64]

    @property
    def midpoints(self) -> NDArray[np.float64]:
        """Midpoints (``e x 2``) of the portals [m]."""
        return 0.5 * (self.vertices[self.edges[:, 0]] + self.vertices[self.edges[:, 1]])

    def containing(self, point: NDArray[np.float64], tol: float) -> NDArray[np.int64]:
        """Triangles whose closed area holds ``point`` (within ``tol`` [m] of an edge)."""
        p = self.vertices[self.triangles]
        inside = np.ones(p.shape[0], dtype=bool)
        for k in range(3):
            a, b = p[:, k], p[:, (k + 1) % 3]
            e = b - a
            cross = e[:, 0] * (point[1] - a[:, 1]) - e[:, 1] * (point[0] - a[:, 0])
            inside &= cross >= -tol * np.hypot(e[:, 0], e[:, 1])
        return np.nonzero(inside)[0].astype(np.int64)


@dataclass(frozen=True)
class Channel:
    """A midpoint path and its sleeve.

    ``points`` (``k x 2``) start, portal midpoints, goal; ``portals`` the portal
    indices in order; ``triangles`` the sleeve (one more than the portals);
    ``length`` [m].
    """

    points: NDArray[np.float64]
    portals: list[int]
    triangles: list[int]
    length: float
    expanded: int


def _hole_points(free: BaseGeometry) -> NDArray[np.float64]:
    """One point inside each connected piece of the envelope outside ``free``."""
    outside = free.envelope.difference(free)
    points = [p.representative_point() for p in polygons_of(outside)]
    return np.array([[p.x, p.y] for p in points], dtype=float).reshape(-1, 2)


def triangulate_free(free: BaseGeometry) -> Triangulation:
    """Triangulate a closed polygonal region, constrained Delaunay (see the module docstring)."""
    rings: list[NDArray[np.float64]] = []
    for poly in polygons_of(free):
        for ring in [poly.exterior, *poly.interiors]:
            rings.append(np.asarray(ring.coords, dtype=float)[:-1])
    if not rings:
        raise SolverFailed("the free region has no boundary to triangulate", loc=("obstacles",))
    stacked = np.concatenate(rings)
    vertices, inverse = np.unique(stacked, axis=0, return_inverse=True)
    inverse = inverse.reshape(-1)
    segments: list[NDArray[np.int64]] = []
    offset = 0
    for ring in rings:
        idx = inverse[offset : offset + ring.shape[0]]
        segments.append(np.stack([idx, np.roll(idx, -1)], axis=1))
        offset += ring.shape[0]
    segs = np.concatenate(segments)
    segs = segs[segs[:, 0] != segs[:, 1]]
    data: dict[str, NDArray[np.float64] | NDArray[np.int64]] = {
        "vertices": vertices,
        "segments": segs.astype(np.int32),
    }
    holes = _hole_points(free)
    if holes.shape[0]:
        data["holes"] = holes
    out = shewchuk.triangulate(data, "pnQ")
    if "triangles" not in out or len(out["triangles"]) == 0:
        raise SolverFailed("Triangle returned no triangles for the free region", loc=("obstacles",))
    verts = np.asarray(out["vertices"], dtype=float)
    tris = np.asarray(out["triangles"], dtype=np.int64)
    nbrs = np.asarray(out["neighbors"], dtype=np.int64)
    constrained = {(int(min(a, b)), int(max(a, b))) for a, b in np.asarray(out["segments"])}
    free_edge = np.zeros(tris.shape, dtype=bool)
    edge_id = np.full(tris.shape, -1, dtype=np.int64)
    edges: dict[tuple[int, int], int] = {}
    for t in range(tris.shape[0]):
        for k in range(3):
            if nbrs[t, k] < 0:
                continue
            a, b = int(tris[t, (k + 1) % 3]), int(tris[t, (k + 2) % 3])
            key = (min(a, b), max(a, b))
            if key in constrained:
                continue
            free_edge[t, k] = True
            edge_id[t, k] = edges.setdefault(key, len(edges))
    edge_arr = np.array(list(edges), dtype=np.int64).reshape(-1, 2)
    return Triangulation(verts, tris, nbrs, free_edge, edge_id, edge_arr)


def midpoint_channel(
    tri: Triangulation, start: NDArray[np.float64], goal: NDArray[np.float64], tol: float
) -> Channel | None:
    """Shortest start -> portal midpoints -> goal path (``None`` if the goal is unreachable)."""
    s_tris = tri.containing(start, tol)
    g_tris = tri.containing(goal, tol)
    if s_tris.size == 0 or g_tris.size == 0:
        return None
    common = np.intersect1d(s_tris, g_tris)
    if common.size:
        pts = np.stack([start, goal])
        return Channel(pts, [], [int(common[0])], float(np.hypot(*(goal - start))), 0)
    n = tri.edges.shape[0]
    mids = tri.midpoints
    heads: list[NDArray[np.int64]] = []
    tails: list[NDArray[np.int64]] = []
    for a, b in ((0, 1), (1, 2), (0, 2)):
        both = tri.free_edge[:, a] & tri.free_edge[:, b]
        heads.append(tri.edge_id[both, a])
        tails.append(tri.edge_id[both, b])
    for node, tris in ((n, s_tris), (n + 1, g_tris)):
        ids = tri.edge_id[tris][tri.free_edge[tris]]
        heads.append(np.full(ids.size, node, dtype=np.int64))
        tails.append(ids.astype(np.int64))
    h, t = np.concatenate(heads), np.concatenate(tails)
    coords = np.concatenate([mids, start[None, :], goal[None, :]])
    lengths = np.hypot(*(coords[h] - coords[t]).T)
    found = astar(Adjacency.from_edges(n + 2, h, t, lengths), coords, n, n + 1)
    if found is None:
        return None
    route, _, expanded = found
    portals = route[1:-1]
    sleeve = _sleeve(tri, portals, s_tris, g_tris)
    points = coords[route]
    points[0], points[-1] = start, goal
    length = float(np.sum(np.hypot(*np.diff(points, axis=0).T)))
    return Channel(points, portals, sleeve, length, expanded)


def _triangles_of_edge(tri: Triangulation, edge: int) -> set[int]:
    rows = np.nonzero(np.any(tri.edge_id == edge, axis=1))[0]
    return {int(r) for r in rows}


def _sleeve(
    tri: Triangulation, portals: list[int], s_tris: NDArray[np.int64], g_tris: NDArray[np.int64]
) -> list[int]:
    """Triangles crossed in order: one containing the start, between portals, one with the goal."""
    sides = [_triangles_of_edge(tri, e) for e in portals]
    first = sides[0] & {int(t) for t in s_tris}
    last = sides[-1] & {int(t) for t in g_tris}
    middle = [min(a & b) for a, b in itertools.pairwise(sides)]
    return [min(first), *middle, min(last)]


def _cross(o: NDArray[np.float64], a: NDArray[np.float64], b: NDArray[np.float64]) -> float:
    """Twice the signed area of ``o, a, b``: positive when ``b`` is left of ``o -> a``."""
    return float((a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]))


def _oriented_portals(
    tri: Triangulation, channel: Channel
) -> list[tuple[NDArray[np.float64], NDArray[np.float64]]]:
    """Portals as ``(left, right)`` seen when walking from the start towards the goal."""
    out = []
    for i, edge in enumerate(channel.portals):
        behind = tri.triangles[channel.triangles[i]]
        a, b = (int(v) for v in tri.edges[edge])
        apex = next(int(v) for v in behind if int(v) not in (a, b))
        pa, pb, pc = tri.vertices[a], tri.vertices[b], tri.vertices[apex]
        # walking away from the apex across a -> b: b is on the left iff the apex is
        if _cross(pa, pb, pc) > 0.0:
            out.append((pb, pa))
        else:
            out.append((pa, pb))
    return out


def funnel(
    start: NDArray[np.float64],
    goal: NDArray[np.float64],
    portals: list[tuple[NDArray[np.float64], NDArray[np.float64]]],
) -> NDArray[np.float64]:
    """Shortest path from ``start`` to ``goal`` through ``(left, right)`` portals in order.

    The funnel (apex, left chain, right chain) narrows portal by portal; when a
    new side point crosses the other side, that side's point becomes a path
    vertex and the new apex.
    """
    gates = [(start, start), *portals, (goal, goal)]
    path = [start]
    apex, left, right = start, start, start
    apex_i = left_i = right_i = 0
    i = 1
    while i < len(gates):
        new_left, new_right = gates[i]
        corner: tuple[NDArray[np.float64], int] | None = None
        if _cross(apex, right, new_right) >= 0.0:  # the right side narrows (or holds)
            if np.array_equal(apex, right) or _cross(apex, left, new_right) < 0.0:
                right, right_i = new_right, i
            else:  # it would cross the left side: the left point is a corner
                corner = (left, left_i)
        if corner is None and _cross(apex, left, new_left) <= 0.0:
            if np.array_equal(apex, left) or _cross(apex, right, new_left) > 0.0:
                left, left_i = new_left, i
            else:
                corner = (right, right_i)
        if corner is None:
            i += 1
            continue
        apex, apex_i = corner
        path.append(apex)
        left = right = apex
        left_i = right_i = apex_i
        i = apex_i + 1
    path.append(goal)
    return join_pieces(path)


def _shorten_option(problem: PathProblem) -> bool:
    value = problem.options.get("shorten", False)
    if not isinstance(value, bool):
        raise InvalidInput(
            f"options.shorten = {value!r} must be true or false", loc=("options", "shorten")
        )
    unknown = sorted(set(problem.options) - {"shorten"})
    if unknown:
        raise InvalidInput(
            f"options {unknown} are not settings of the triangulation method (known: shorten)",
            loc=("options", unknown[0]),
        )
    return value


@PATH_METHODS.register(
    "triangulation",
    fields={"options.shorten"},
    flags={TURNING_AS_DISC},
    summary="constrained Delaunay triangulation of the free space, through shared edge midpoints",
)
def plan_triangulation(
    problem: PathProblem, cspace: ConfigurationSpace, budget: Budget
) -> PlannedPath:
    """Plan through the constrained Delaunay triangulation of free space (module docstring)."""
    shorten = _shorten_option(problem)
    setup = prepare_planar(problem, cspace, budget, "triangulation")
    t1 = time.perf_counter()
    tri = triangulate_free(setup.free)
    budget.check("triangulation: triangulating")
    t2 = time.perf_counter()
    tol = 1e-12 * max(1.0, float(np.abs(tri.vertices).max()))

    def leg(a: NDArray[np.float64], b: NDArray[np.float64]) -> NDArray[np.float64] | None:
        found = midpoint_channel(tri, a, b, tol)
        if found is None:
            return None
        if shorten and found.portals:
            return np.asarray(funnel(a, b, _oriented_portals(tri, found)), dtype=float)
        return found.points

    channel = midpoint_channel(tri, setup.start, setup.goal, tol)
    if channel is None:
        chain = setup.through_corridors(leg, budget)
        if chain is None:
            raise no_path_between(setup.free, setup.start, setup.goal, problem, "triangulation")
        points = np.asarray(chain, dtype=float)
        channel = Channel(points, [], [], float(np.sum(np.hypot(*np.diff(points, axis=0).T))), 0)
    planar = channel.points
    if shorten and channel.portals:
        planar = funnel(setup.start, setup.goal, _oriented_portals(tri, channel))
    t3 = time.perf_counter()
    notes = [
        f"{tri.triangles.shape[0]} triangles, {tri.edges.shape[0]} free edges; "
        f"channel of {len(channel.triangles)} triangles",
        f"midpoint path length {channel.length:.12g} m",
        *(["shortened by the funnel algorithm inside the channel"] if shorten else []),
        *setup.notes(),
    ]
    debug = None
    if problem.debug:
        debug = {
            "vertices": tri.vertices.tolist(),
            "triangles": tri.triangles.tolist(),
            "edges": tri.edges.tolist(),
            "channel": channel.triangles,
            "midpoint_path": channel.points.tolist(),
        }
    return PlannedPath(
        path=setup.finish(list(planar)),
        formulation="constrained Delaunay triangulation of free space; path through the "
        "midpoints of shared edges" + (", funnel-shortened" if shorten else ""),
        solver="Triangle (Shewchuk) + waypath A*",
        iterations=channel.expanded,
        notes=notes,
        timings={"free_space": setup.seconds, "triangulate": t2 - t1, "search": t3 - t2},
        debug=debug,
    )
