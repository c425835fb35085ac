"""Topological method: regions, their connectivity network, a topological path, then geometry.

Turning robot (rod, rectangle; configurations ``(x, y, theta)``)
-----------------------------------------------------------------
The C-space comes in heading slices (:attr:`ConfigurationSpace.slices`): in
slice ``k`` the robot may take every heading of ``[theta_k - w/2, theta_k + w/2]``
at the points of ``F_k``. The plane then splits into the course's classes:

* *free*: points in every ``F_k`` (the robot turns freely there);
* *semi-free*: points in some ``F_k`` only (it turns within some angles);
* *obstacle*: points in no ``F_k`` (no heading fits).

Regions are the connected components of each ``F_k`` (a place and a range of
free headings). Two regions are connected in the network when they belong to
neighbouring slices and overlap: at a common point the robot turns in place
from one slice's heading to the other's (both intervals together cover the
turn). Headings are not wrapped in a path, so the network is lifted: slice
``j`` runs over the integers (``j mod n`` is the slice), from one turn below
the start's and the goal's headings to one turn above.

Translating robot
-----------------
The free region is cut into *convex* regions: its constrained Delaunay
triangles merged across shared edges while the union stays convex
(Hertel-Mehlhorn, at most four times the fewest convex pieces). Regions
sharing a free edge are connected.

Search and geometry
-------------------
The topological path is a BFS (fewest regions) when the network has at most
:data:`BFS_LIMIT` regions, else A* (turning: cost ``reach * w`` per slice
change, heuristic the slices still to turn; translating: distances between
region centroids, straight-line heuristic). Inside each region the geometric
path is exact: a straight piece between shared-edge midpoints in a convex
region (the shared edges chosen by dynamic programming along the topological
path), or the visibility-graph shortest path inside a slice's region at the
slice's heading, turning in place at the point of the overlap nearest to
where the robot arrived.
"""

from __future__ import annotations

import itertools
import math
import time
from collections import defaultdict
from dataclasses import dataclass

import numpy as np
import shapely
from numpy.typing import NDArray
from shapely.geometry import Point, Polygon
from shapely.geometry.base import BaseGeometry
from shapely.ops import nearest_points

from solvers.errors import NoPath
from solvers.paths._boundary import polygons_of
from solvers.paths._freespace import drop_repeats, no_path_between, prepare_planar
from solvers.paths._graph import Adjacency, astar, bfs
from solvers.paths.cspace import ConfigurationSpace
from solvers.paths.methods.triangulation import Triangulation, triangulate_free
from solvers.paths.methods.visibility import VisibilityGraph, build_visibility_graph
from solvers.paths.problem import Budget, PathProblem, PlannedPath
from solvers.paths.registry import PATH_METHODS, TURNING_ROBOTS

__all__ = [
    "BFS_LIMIT",
    "ConvexRegions",
    "classify_headings",
    "convex_regions",
    "plan_topological",
]

#: Largest network searched breadth-first; larger ones use A*.
BFS_LIMIT = 256


@dataclass(frozen=True)
class ConvexRegions:
    """Convex regions of a triangulated free region.

    ``polygons[r]``: counter-clockwise vertex indices of region ``r`` into
    ``tri.vertices``; ``region_of[t]``: the region of triangle ``t``;
    ``links``: ``(region a, region b, vertex u, vertex v)`` for every shared free
    edge ``u v`` between two different regions.
    """

    tri: Triangulation
    polygons: list[list[int]]
    region_of: NDArray[np.int64]
    links: list[tuple[int, int, int, int]]

    def centroids(self) -> NDArray[np.float64]:
        """Area centroid (``r x 2``) of every region [m]."""
        return np.array(
            [np.asarray(Polygon(self.tri.vertices[p]).centroid.coords[0]) for p in self.polygons]
        ).reshape(-1, 2)


def _turn(a: NDArray[np.float64], b: NDArray[np.float64], c: NDArray[np.float64]) -> float:
    return float((b[0] - a[0]) * (c[1] - b[1]) - (b[1] - a[1]) * (c[0] - b[0]))


def _merge(first: list[int], second: list[int], u: int, v: int) -> list[int]:
    """Union of two CCW cycles sharing the edge ``u -> v`` (in ``first``), as one CCW cycle."""
    i = first.index(v)
    a = first[i:] + first[:i]  # v ... u
    j = second.index(u)
    b = second[j:] + second[:j]  # u ... v
    return a + b[1:-1]


def convex_regions(tri: Triangulation) -> ConvexRegions:
    """Hertel-Mehlhorn: drop shared edges, longest first, while both ends stay convex."""
    verts = tri.vertices
    polygons: dict[int, list[int]] = {
        t: [int(v) for v in tri.triangles[t]] for t in range(len(tri.triangles))
    }
    owner = np.arange(len(tri.triangles), dtype=np.int64)
    pairs: dict[tuple[int, int], list[int]] = defaultdict(list)
    for t in range(len(tri.triangles)):
        for k in range(3):
            if tri.free_edge[t, k]:
                pairs[tuple(int(x) for x in tri.edges[tri.edge_id[t, k]])].append(t)  # type: ignore[index]
    order = sorted(pairs, key=lambda e: -float(np.hypot(*(verts[e[0]] - verts[e[1]]))))

    def root(t: int) -> int:
        while owner[t] != t:
            owner[t] = owner[owner[t]]
            t = int(owner[t])
        return t

    for edge in order:
        t1, t2 = pairs[edge]
        r1, r2 = root(t1), root(t2)
        if r1 == r2:
            continue
        p1, p2 = polygons[r1], polygons[r2]
        u, v = edge
        if _edge_in(p1, v, u):
            u, v = v, u
        if not _edge_in(p1, u, v) or not _edge_in(p2, v, u):
            continue
        merged = _merge(p1, p2, u, v)
        if not all(_convex_at(verts, merged, w) for w in (u, v)):
            continue
        polygons[r1] = merged
        del polygons[r2]
        owner[r2] = r1
    roots = sorted(polygons)
    index = {r: i for i, r in enumerate(roots)}
    region_of = np.array([index[root(t)] for t in range(len(tri.triangles))], dtype=np.int64)
    links = []
    for (u, v), (t1, t2) in pairs.items():
        a, b = int(region_of[t1]), int(region_of[t2])
        if a != b:
            links.append((a, b, u, v))
    return ConvexRegions(tri, [polygons[r] for r in roots], region_of, links)


def _edge_in(cycle: list[int], u: int, v: int) -> bool:
    i = cycle.index(u) if u in cycle else -1
    return i >= 0 and cycle[(i + 1) % len(cycle)] == v


def _convex_at(verts: NDArray[np.float64], cycle: list[int], w: int) -> bool:
    i = cycle.index(w)
    a, b, c = verts[cycle[i - 1]], verts[w], verts[cycle[(i + 1) % len(cycle)]]
    return _turn(a, b, c) >= -1e-12 * float(np.hypot(*(b - a)) * np.hypot(*(c - b)))


def _region_path(regions: ConvexRegions, src: int, dst: int) -> list[int] | None:
    count = len(regions.polygons)
    if not regions.links:
        return [src] if src == dst else None
    heads = np.array([a for a, _, _, _ in regions.links], dtype=np.int64)
    tails = np.array([b for _, b, _, _ in regions.links], dtype=np.int64)
    cents = regions.centroids()
    if count <= BFS_LIMIT:
        graph = Adjacency.from_edges(count, heads, tails, np.ones(heads.size))
        return bfs(graph, src, dst)
    graph = Adjacency.from_edges(count, heads, tails, np.hypot(*(cents[heads] - cents[tails]).T))
    found = astar(graph, cents, src, dst)
    return None if found is None else found[0]


def _portal_choice(
    regions: ConvexRegions, route: list[int], start: NDArray[np.float64], goal: NDArray[np.float64]
) -> list[NDArray[np.float64]]:
    """Shortest start -> shared-edge midpoints -> goal along ``route`` (dynamic programming)."""
    verts = regions.tri.vertices
    layers: list[list[NDArray[np.float64]]] = []
    for a, b in itertools.pairwise(route):
        mids = [0.5 * (verts[u] + verts[v]) for x, y, u, v in regions.links if {x, y} == {a, b}]
        layers.append(mids)
    costs = [0.0]
    points = [start]
    back: list[list[int]] = []
    for layer in layers:
        new_costs, choice = [], []
        for m in layer:
            best = min(range(len(points)), key=lambda i: costs[i] + math.dist(points[i], m))
            new_costs.append(costs[best] + math.dist(points[best], m))
            choice.append(best)
        back.append(choice)
        costs, points = new_costs, layer
    last = min(range(len(points)), key=lambda i: costs[i] + math.dist(points[i], goal))
    out = [goal]
    k = last
    for depth in range(len(layers) - 1, -1, -1):
        out.append(layers[depth][k])
        k = back[depth][k]
    out.append(start)
    return out[::-1]


def _translating(problem: PathProblem, cspace: ConfigurationSpace, budget: Budget) -> PlannedPath:
    t0 = time.perf_counter()
    setup = prepare_planar(problem, cspace, budget, "topological")
    tri = triangulate_free(setup.free)
    regions = convex_regions(tri)
    budget.check("topological: decomposing free space into convex regions")
    t1 = time.perf_counter()
    tol = 1e-12 * max(1.0, float(np.abs(tri.vertices).max()))

    def topological_route(a: NDArray[np.float64], b: NDArray[np.float64]) -> list[int] | None:
        a_tris, b_tris = tri.containing(a, tol), tri.containing(b, tol)
        if not (a_tris.size and b_tris.size):
            return None
        a_regs = {int(regions.region_of[t]) for t in a_tris}
        b_regs = {int(regions.region_of[t]) for t in b_tris}
        common = a_regs & b_regs
        if common:
            return [min(common)]
        routes = [_region_path(regions, u, v) for u in sorted(a_regs) for v in sorted(b_regs)]
        found = [r for r in routes if r is not None]
        return min(found, key=len) if found else None

    def leg(a: NDArray[np.float64], b: NDArray[np.float64]) -> NDArray[np.float64] | None:
        found = topological_route(a, b)
        return None if found is None else np.asarray(_portal_choice(regions, found, a, b))

    route = topological_route(setup.start, setup.goal)
    if route is None:
        chain = setup.through_corridors(leg, budget)
        if chain is None:
            raise no_path_between(
                setup.free, setup.start, setup.goal, problem, "topological network"
            )
        planar = list(chain)
        route = []
    else:
        planar = _portal_choice(regions, route, setup.start, setup.goal)
    t2 = time.perf_counter()
    count = len(regions.polygons)
    debug = None
    if problem.debug:
        debug = {
            "regions": [
                {"class": "free", "polygon": tri.vertices[p].tolist()} for p in regions.polygons
            ],
            "network": sorted({(min(a, b), max(a, b)) for a, b, _, _ in regions.links}),
            "route": route,
        }
    return PlannedPath(
        path=setup.finish(planar),
        formulation="convex regions of free space (Hertel-Mehlhorn on the constrained Delaunay "
        "triangulation), region network, straight pieces through shared-edge midpoints",
        solver="BFS" if count <= BFS_LIMIT else "waypath A*",
        iterations=len(route),
        notes=[
            f"{count} convex regions, {len(regions.links)} shared edges; "
            f"topological path through {len(route)} regions",
            *setup.notes(),
        ],
        timings={"decompose": t1 - t0, "search": t2 - t1},
        debug=debug,
    )


def classify_headings(cspace: ConfigurationSpace) -> dict[str, BaseGeometry]:
    """The course's classes of the plane for a turning robot: free, semi-free, obstacle."""
    frees = [s.free for s in cspace.slices]
    everywhere = shapely.intersection_all(frees)
    somewhere = shapely.union_all(frees)
    box = shapely.box(*cspace.bounds)
    return {
        "free": everywhere,
        "semi-free": somewhere.difference(everywhere),
        "obstacle": box.difference(somewhere),
    }


@dataclass(frozen=True)
class _Lifted:
    """The lifted network of slice regions: node ``(j, c)``, ``j`` an unwrapped slice index."""

    first: int
    components: list[list[Polygon]]
    offsets: NDArray[np.int64]
    heads: NDArray[np.int64]
    tails: NDArray[np.int64]
    overlaps: dict[tuple[int, int], BaseGeometry]

    def node(self, j: int, c: int) -> int:
        n = len(self.components)
        return int(self.offsets[j - self.first] + c) if n else -1

    def decode(self, node: int) -> tuple[int, int]:
        level = int(np.searchsorted(self.offsets, node, side="right") - 1)
        return level + self.first, node - int(self.offsets[level])


def _lifted(cspace: ConfigurationSpace, lo: int, hi: int) -> _Lifted:
    n = cspace.theta_slices
    components = [polygons_of(s.free) for s in cspace.slices]
    sizes = [len(components[j % n]) for j in range(lo, hi + 1)]
    offsets = np.concatenate([[0], np.cumsum(sizes)]).astype(np.int64)
    overlaps: dict[tuple[int, int], BaseGeometry] = {}
    base_pairs: dict[int, list[tuple[int, int, BaseGeometry]]] = {}
    for k in range(n):
        pairs = []
        tree = shapely.STRtree(components[(k + 1) % n]) if components[(k + 1) % n] else None
        for a, poly in enumerate(components[k]):
            hits = tree.query(poly, "intersects") if tree is not None else []
            for b in hits:
                common = poly.intersection(components[(k + 1) % n][int(b)])
                pieces = polygons_of(common)
                if pieces:
                    pairs.append((a, int(b), max(pieces, key=lambda p: p.area)))
        base_pairs[k] = pairs
    heads, tails = [], []
    lifted = _Lifted(
        lo, components, offsets, np.zeros(0, np.int64), np.zeros(0, np.int64), overlaps
    )
    for j in range(lo, hi):
        for a, b, common in base_pairs[j % n]:
            u, v = lifted.node(j, a), lifted.node(j + 1, b)
            heads.append(u)
            tails.append(v)
            overlaps[(u, v)] = overlaps[(v, u)] = common
    return _Lifted(
        lo, components, offsets, np.array(heads, np.int64), np.array(tails, np.int64), overlaps
    )


def _slice_region(
    lifted: _Lifted, cspace: ConfigurationSpace, j: int, point: NDArray[np.float64]
) -> int | None:
    where = Point(float(point[0]), float(point[1]))
    for c, poly in enumerate(lifted.components[j % cspace.theta_slices]):
        if poly.covers(where):
            return lifted.node(j, c)
    return None


def _drawing(polygon: Polygon) -> dict[str, object]:
    """A polygon for drawing: its exterior ring and its holes, as coordinate lists."""
    return {
        "polygon": np.asarray(polygon.exterior.coords).tolist(),
        "holes": [np.asarray(r.coords).tolist() for r in polygon.interiors],
    }


def _turning(problem: PathProblem, cspace: ConfigurationSpace, budget: Budget) -> PlannedPath:
    t0 = time.perf_counter()
    n = cspace.theta_slices
    width = cspace.slice_width
    start, goal = np.asarray(problem.start, float), np.asarray(problem.goal, float)
    j_s, j_g = round(start[2] / width), round(goal[2] / width)
    lo, hi = min(j_s, j_g) - n, max(j_s, j_g) + n
    slices = cspace.slices
    budget.check("topological: building the heading slices")
    lifted = _lifted(cspace, lo, hi)
    budget.check("topological: building the region network")
    t1 = time.perf_counter()
    s_node = _slice_region(lifted, cspace, j_s, start)
    g_node = _slice_region(lifted, cspace, j_g, goal)
    for which, node, j in (("start", s_node, j_s), ("goal", g_node, j_g)):
        if node is None:
            point = start if which == "start" else goal
            raise NoPath(
                f"{which} = [{point[0]:g}, {point[1]:g}, {point[2]:g}] lies outside the free "
                f"region of its heading slice {j % n} (headings {slices[j % n].theta:.4g} +- "
                f"{width / 2:.4g} rad): the robot cannot turn through that slice there; "
                f"more theta_slices (now {n}) make the slices tighter",
                loc=(which,),
                extras={"slice": j % n},
            )
    assert s_node is not None and g_node is not None
    total = int(lifted.offsets[-1])
    turn_cost = max(problem.robot.reach, 1e-9) * width
    if total <= BFS_LIMIT:
        route = bfs(
            Adjacency.from_edges(total, lifted.heads, lifted.tails, np.ones(lifted.heads.size)),
            s_node,
            g_node,
        )
        solver = "BFS"
    else:
        levels = np.array([lifted.decode(v)[0] for v in range(total)], dtype=float)
        coords = np.column_stack([levels * turn_cost, np.zeros(total)])
        graph = Adjacency.from_edges(
            total, lifted.heads, lifted.tails, np.full(lifted.heads.size, turn_cost)
        )
        found = astar(graph, coords, s_node, g_node)
        route = None if found is None else found[0]
        solver = "waypath A*"
    if route is None:
        raise NoPath(
            f"no collision-free path for the turning {problem.robot.shape}: the region network "
            f"of {total} slice regions ({n} heading slices) does not connect the start to the "
            "goal",
            loc=("goal",),
            extras={"regions": total},
        )
    graphs: dict[tuple[int, int], VisibilityGraph] = {}

    def inside(node: int, a: NDArray[np.float64], b: NDArray[np.float64]) -> NDArray[np.float64]:
        j, c = lifted.decode(node)
        key = (j % n, c)
        if key not in graphs:
            graphs[key] = build_visibility_graph(lifted.components[j % n][c], budget)
        found = graphs[key].shortest_path(a, b)
        if found is None:  # pragma: no cover - a and b lie in one connected polygon
            raise NoPath(f"no path inside slice region {key}", loc=("goal",))
        return found.points

    rows: list[NDArray[np.float64]] = [start]
    here = start[:2]
    for a, b in itertools.pairwise(route):
        overlap = lifted.overlaps[(a, b)]
        turn_at = np.asarray(
            nearest_points(overlap, Point(float(here[0]), float(here[1])))[0].coords[0]
        )
        j = lifted.decode(a)[0]
        rows.extend(np.append(p, j * width) for p in inside(a, here, turn_at))
        rows.append(np.append(turn_at, lifted.decode(b)[0] * width))
        here = turn_at
        budget.check("topological: geometric paths in the regions")
    rows.extend(np.append(p, j_g * width) for p in inside(route[-1], here, goal[:2]))
    rows.append(goal)
    path = drop_repeats(rows)
    path[0], path[-1] = start, goal
    t2 = time.perf_counter()
    debug = None
    if problem.debug:
        classes = classify_headings(cspace)
        debug = {
            "regions": [
                {"class": name, **_drawing(p)}
                for name, geometry in classes.items()
                for p in polygons_of(geometry)
            ],
            "slice_regions": [
                {
                    "slice": k,
                    "theta": slices[k].theta,
                    **_drawing(p),
                }
                for k in range(n)
                for p in lifted.components[k]
            ],
            "network": [
                [*lifted.decode(int(u)), *lifted.decode(int(v))]
                for u, v in zip(lifted.heads, lifted.tails, strict=True)
            ],
            "route": [list(lifted.decode(v)) for v in route],
        }
    return PlannedPath(
        path=path,
        formulation="heading-slice regions (free / semi-free / obstacle classes), network of "
        "overlapping regions of neighbouring slices, visibility paths inside each region with "
        "turns in place",
        solver=solver,
        iterations=len(route),
        notes=[
            f"{total} slice regions in the lifted network ({n} heading slices), topological "
            f"path through {len(route)} regions",
        ],
        timings={"decompose": t1 - t0, "search": t2 - t1},
        debug=debug,
    )


@PATH_METHODS.register(
    "topological",
    fields={"theta_slices"},
    flags={TURNING_ROBOTS},
    summary="regions of the free space, their connectivity network, then a path in each",
)
def plan_topological(
    problem: PathProblem, cspace: ConfigurationSpace, budget: Budget
) -> PlannedPath:
    """Regions, network, topological path, geometric path (see the module docstring)."""
    if cspace.turning:
        return _turning(problem, cspace, budget)
    return _translating(problem, cspace, budget)
