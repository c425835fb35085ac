"""Visibility graph (the contour-space method): exact shortest paths among polygons.

In a polygonal free region the shortest path from ``start`` to ``goal`` is a
polyline whose interior vertices are reflex vertices of the free region (convex
corners of the grown obstacles) and whose pieces see each other. Only *tangent*
("outer visible") pairs matter: a piece leaving a corner must support the
obstacle there, i.e. both ring neighbours of the corner lie on one side of the
line through the piece (see :meth:`solvers.paths._boundary.Boundary.tangent`).

Build (:func:`build_visibility_graph`, independent of start and goal):

1. the rings of the free region, oriented with the free side on the left;
2. nodes: reflex vertices (interior angle above pi); collinear and concave
   vertices are dropped, they never carry a bend;
3. candidate pairs: all node pairs tangent at both ends (vectorized);
4. visibility of the candidates: one vectorized
   :meth:`~solvers.paths._boundary.Boundary.segments_free` call (an STRtree
   bounding-box query, then exact orientation predicates in numpy);
5. points where rings touch (grown obstacles meeting at a corner, a pocket of
   free space attached at one point) are nodes whatever their angle, exempt
   from the tangency filter, and their occurrences are joined by zero-length
   edges: the free region is closed, so a path may pass such a point.

Query (:meth:`VisibilityGraph.shortest_path`): the start and the goal join the
nodes they see along pieces tangent at the node; A* with the straight-line
heuristic finds the shortest polyline. Lengths are sums of exact Euclidean
distances between the returned points.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray
from shapely.geometry.base import BaseGeometry

from solvers.errors import TooLarge
from solvers.paths._boundary import Boundary
from solvers.paths._freespace import PlanarSetup, no_path_between, prepare_planar
from solvers.paths._graph import Adjacency, astar
from solvers.paths.cspace import ConfigurationSpace
from solvers.paths.problem import Budget, PathProblem, PlannedPath
from solvers.paths.registry import PATH_METHODS, TURNING_AS_DISC

__all__ = [
    "MAX_NODES",
    "VisibilityGraph",
    "VisibilityPath",
    "build_visibility_graph",
    "plan_visibility",
]

#: Candidate node pairs tested per batch when building (bounds memory).
_PAIR_BATCH = 200_000
#: Most graph nodes (reflex vertices): the candidate pairs grow with their square.
MAX_NODES = 6000


@dataclass(frozen=True)
class VisibilityPath:
    """A shortest path: ``points`` (``k x 2``) from exactly start to goal, ``length`` [m]."""

    points: NDArray[np.float64]
    length: float
    expanded: int
    nodes: list[int]


@dataclass
class VisibilityGraph:
    """Reduced visibility graph of one free region.

    ``nodes`` (``n x 2``) are the reflex vertices, ``edges`` (``m x 2``) node
    index pairs that see each other along a bitangent line, ``lengths`` (``m``)
    their Euclidean lengths [m]. ``build_time`` [s] is the time spent building.
    """

    boundary: Boundary
    vertex: NDArray[np.int64]
    nodes: NDArray[np.float64]
    edges: NDArray[np.int64]
    lengths: NDArray[np.float64]
    free_turn: NDArray[np.bool_]
    build_time: float = 0.0
    candidates: int = 0
    _adjacency: Adjacency | None = field(default=None, repr=False)

    @property
    def node_count(self) -> int:
        """Number of nodes (reflex vertices)."""
        return int(self.nodes.shape[0])

    def visible_from(
        self, point: NDArray[np.float64]
    ) -> tuple[NDArray[np.int64], NDArray[np.float64]]:
        """Nodes that ``point`` (in the free region) sees along a piece tangent at the node."""
        n = self.node_count
        if n == 0:
            return np.zeros(0, dtype=np.int64), np.zeros(0)
        others = np.broadcast_to(point, (n, 2))
        dist = np.hypot(self.nodes[:, 0] - point[0], self.nodes[:, 1] - point[1])
        keep = dist > self.boundary.tol
        keep &= self.free_turn | self.boundary.tangent(self.vertex, np.ascontiguousarray(others))
        idx = np.nonzero(keep)[0]
        if idx.size:
            seen = self.boundary.segments_free(np.ascontiguousarray(others[idx]), self.nodes[idx])
            idx = idx[seen]
        coincident = np.nonzero(~(dist > self.boundary.tol))[0]
        idx = np.concatenate([idx, coincident]).astype(np.int64)
        return idx, dist[idx]

    def shortest_path(
        self, start: NDArray[np.float64], goal: NDArray[np.float64]
    ) -> VisibilityPath | None:
        """Shortest polyline from ``start`` to ``goal`` (both in the closed free region).

        Returns ``None`` when the goal cannot be reached.
        """
        start = np.asarray(start, dtype=float)
        goal = np.asarray(goal, dtype=float)
        direct = math.hypot(goal[0] - start[0], goal[1] - start[1])
        if direct == 0.0 or self.boundary.segments_free(start[None, :], goal[None, :])[0]:
            return VisibilityPath(np.stack([start, goal]), direct, 0, [])
        n = self.node_count
        s_idx, s_len = self.visible_from(start)
        g_idx, g_len = self.visible_from(goal)
        heads = np.concatenate(
            [self.edges[:, 0], np.full(s_idx.size, n), np.full(g_idx.size, n + 1)]
        )
        tails = np.concatenate([self.edges[:, 1], s_idx, g_idx])
        weights = np.concatenate([self.lengths, s_len, g_len])
        graph = Adjacency.from_edges(n + 2, heads, tails, weights)
        coords = np.concatenate([self.nodes, start[None, :], goal[None, :]])
        found = astar(graph, coords, n, n + 1)
        if found is None:
            return None
        route, _, expanded = found
        points = coords[route]
        points[0], points[-1] = start, goal
        keep = np.ones(points.shape[0], dtype=bool)
        keep[1:] = np.any(points[1:] != points[:-1], axis=1)
        keep[-1] = True
        points = points[keep]
        steps = np.diff(points, axis=0)
        length = float(np.sum(np.hypot(steps[:, 0], steps[:, 1])))
        return VisibilityPath(points, length, expanded, route[1:-1])


def build_visibility_graph(
    free: BaseGeometry, budget: Budget | None = None, max_nodes: int = MAX_NODES
) -> VisibilityGraph:
    """Reduced visibility graph of a closed polygonal free region (polygon or multipolygon).

    Raises :class:`TooLarge` above ``max_nodes`` reflex vertices; ``budget`` is
    checked between batches of candidate pairs.
    """
    began = time.perf_counter()
    boundary = Boundary(free)
    pinch = boundary.pinches()
    vertex = np.nonzero(boundary.reflex() | pinch)[0].astype(np.int64)
    if vertex.shape[0] > max_nodes:
        raise TooLarge(
            f"the visibility graph would have {vertex.shape[0]} nodes (reflex C-obstacle "
            f"vertices); the limit is {max_nodes} (max_visibility_nodes): use the "
            "triangulation or grid method for a map this detailed",
            loc=("obstacles",),
            extras={"limit": max_nodes, "nodes": int(vertex.shape[0])},
        )
    nodes = boundary.points[vertex]
    free_turn = pinch[vertex]
    n = vertex.shape[0]
    heads_out: list[NDArray[np.int64]] = []
    tails_out: list[NDArray[np.int64]] = []
    candidates = 0
    if n >= 2:
        iu, ju = np.triu_indices(n, k=1)
        for lo in range(0, iu.shape[0], _PAIR_BATCH):
            if budget is not None:
                budget.check("visibility: building the graph")
            i, j = iu[lo : lo + _PAIR_BATCH], ju[lo : lo + _PAIR_BATCH]
            pi, pj = nodes[i], nodes[j]
            apart = np.hypot(pi[:, 0] - pj[:, 0], pi[:, 1] - pj[:, 1]) > boundary.tol
            keep = (
                apart
                & (free_turn[i] | boundary.tangent(vertex[i], pj))
                & (free_turn[j] | boundary.tangent(vertex[j], pi))
            )
            i, j = i[keep], j[keep]
            candidates += int(i.shape[0])
            seen = boundary.segments_free(nodes[i], nodes[j])
            heads_out.append(i[seen])
            tails_out.append(j[seen])
            same = ~apart
            heads_out.append(iu[lo : lo + _PAIR_BATCH][same])
            tails_out.append(ju[lo : lo + _PAIR_BATCH][same])
    if heads_out:
        edges = np.stack([np.concatenate(heads_out), np.concatenate(tails_out)], axis=1)
    else:
        edges = np.zeros((0, 2), dtype=np.int64)
    diff = nodes[edges[:, 1]] - nodes[edges[:, 0]]
    lengths = np.hypot(diff[:, 0], diff[:, 1])
    return VisibilityGraph(
        boundary=boundary,
        vertex=vertex,
        nodes=nodes,
        edges=edges.astype(np.int64),
        lengths=lengths,
        free_turn=free_turn,
        build_time=time.perf_counter() - began,
        candidates=candidates,
    )


def _through_corridors(
    graph: VisibilityGraph, setup: PlanarSetup, budget: Budget
) -> VisibilityPath | None:
    """The shortest chain of visibility paths and zero-width corridors (``_freespace``)."""

    def leg(a: NDArray[np.float64], b: NDArray[np.float64]) -> NDArray[np.float64] | None:
        found = graph.shortest_path(a, b)
        return None if found is None else found.points

    chain = setup.through_corridors(leg, budget)
    if chain is None:
        return None
    points = np.asarray(chain, dtype=float)
    length = float(np.sum(np.hypot(*np.diff(points, axis=0).T)))
    return VisibilityPath(points, length, 0, [])


@PATH_METHODS.register(
    "visibility",
    flags={TURNING_AS_DISC},
    summary="shortest path through the grown obstacles' vertices (visibility graph)",
)
def plan_visibility(
    problem: PathProblem, cspace: ConfigurationSpace, budget: Budget
) -> PlannedPath:
    """Shortest path by the reduced visibility graph (see the module docstring)."""
    setup = prepare_planar(problem, cspace, budget, "visibility")
    t1 = time.perf_counter()
    graph = build_visibility_graph(setup.free, budget)
    budget.check("visibility: building the graph")
    t2 = time.perf_counter()
    found = graph.shortest_path(setup.start, setup.goal)
    if found is None:
        found = _through_corridors(graph, setup, budget)
    t3 = time.perf_counter()
    if found is None:
        raise no_path_between(setup.free, setup.start, setup.goal, problem, "visibility graph")
    notes = [
        f"{graph.node_count} reflex C-obstacle vertices, {graph.edges.shape[0]} bitangent "
        f"edges of {graph.candidates} tangent candidate pairs",
        *setup.notes(),
    ]
    debug = None
    if problem.debug:
        debug = {
            "nodes": graph.nodes.tolist(),
            "edges": graph.edges.tolist(),
            "route": found.nodes,
        }
    return PlannedPath(
        path=setup.finish(list(found.points)),
        formulation="reduced visibility graph: bitangent edges between reflex C-obstacle "
        "vertices, exact lengths",
        solver="waypath A* (straight-line heuristic)",
        iterations=found.expanded,
        notes=notes,
        timings={"free_space": setup.seconds, "build": t2 - t1, "query": t3 - t2},
        debug=debug,
    )
