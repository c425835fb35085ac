"""The ``quadtree`` method: the course's grid method with recursive refinement.

The bounds are covered by one square of ``2^k`` finest cells (``r =
resolution``). A square is classified by exact geometry against the C-space
obstacles (:func:`solvers.paths.raster.classify_squares`): *free* (its open
interior misses every C-obstacle), *obstacle* (inside one) or *mixed*; mixed
squares split into four until they are one finest cell, where a mixed cell
counts as blocked. Free leaves of different sizes are adjacent when they share
a piece of edge of positive length. The graph joins the centres of adjacent
free leaves through the midpoint ``m`` of their shared piece of edge, with
weight ``|c_A - m| + |m - c_B|``; Dijkstra (scipy ``csgraph``) finds the
shortest such chain. Every piece lies inside a free leaf (convex), so the path
keeps the clearance.

Free space is closed: a one-cell mixed leaf whose centre lies in no
C-obstacle's interior (the robot keeps at least the clearance there, equality
included) is free too, and its two pieces to each neighbour are kept only when
they meet no C-obstacle's interior (:func:`solvers.paths.raster.pieces_clear`),
so a passage exactly ``2 (r + clearance)`` wide whose centreline runs through a
row of finest-cell centres is found.

A start or goal joins the centre of a free leaf it touches (its own leaf, or
one of those around its finest cell) by a straight piece checked with the
robot's real shape. With ``debug`` the answer carries every leaf (``x``,
``y``, ``size`` [m], ``state``) and the graph's edges.
"""

from __future__ import annotations

import itertools
import math
import time
from collections.abc import Callable

import numpy as np
from numpy.typing import NDArray
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import dijkstra

from solvers.errors import InvalidInput, NoPath
from solvers.paths.cspace import ConfigurationSpace
from solvers.paths.problem import Budget, PathProblem, PlannedPath, empty_motion
from solvers.paths.raster import (
    FREE,
    FULL,
    MIXED,
    Parts,
    boundary_centres,
    pieces_clear,
    quadtree_leaves,
)
from solvers.paths.registry import PATH_METHODS, USES_RESOLUTION
from solvers.paths.verify import segment_clearances

__all__ = ["QuadtreeGraph", "build_quadtree", "plan_quadtree"]

#: Finest cells per side of the bounds when no resolution is given.
DEFAULT_CELLS = 128
#: Most leaves listed in a debug answer.
MAX_DEBUG_LEAVES = 20_000
_STATE_NAMES = {FREE: "free", FULL: "obstacle"}


class QuadtreeGraph:
    """Leaves of the decomposition, their label map and the free leaves' adjacency."""

    def __init__(
        self,
        origin: tuple[float, float],
        unit: float,
        rows0: NDArray[np.int64],
        cols0: NDArray[np.int64],
        sizes: NDArray[np.int64],
        states: NDArray[np.int8],
        shape: tuple[int, int],
        parts: Parts | None = None,
    ) -> None:
        self.origin = origin
        self.unit = unit
        self.rows0, self.cols0, self.sizes, self.states = rows0, cols0, sizes, states
        self.shape = shape
        self.labels = np.empty(shape, dtype=np.int64)
        unit_leaves = np.nonzero(sizes == 1)[0]
        self.labels[rows0[unit_leaves], cols0[unit_leaves]] = unit_leaves
        for leaf in np.nonzero(sizes > 1)[0]:
            i, j, size = rows0[leaf], cols0[leaf], sizes[leaf]
            self.labels[i : i + size, j : j + size] = leaf
        self.free = states == FREE
        #: one-cell mixed leaves whose centre is a closed-free configuration
        self.boundary = np.zeros(len(states), dtype=bool)
        if parts is not None:
            mixed = np.flatnonzero((states == MIXED) & (sizes == 1))
            closed = boundary_centres(parts, origin, unit, rows0[mixed], cols0[mixed])
            self.boundary[mixed[closed]] = True
            self.free |= self.boundary
        self.centres = np.column_stack(
            [
                origin[0] + (cols0 + sizes / 2) * unit,
                origin[1] + (rows0 + sizes / 2) * unit,
            ]
        )
        self.edges, self.midpoints = self._adjacency()
        if parts is not None and self.boundary.any():
            self._drop_entering_edges(parts)

    def _drop_entering_edges(self, parts: Parts) -> None:
        """Remove the edges of boundary leaves whose pieces enter a C-obstacle's interior."""
        edges, mids = self.edges, self.midpoints
        check = np.flatnonzero(self.boundary[edges[:, 0]] | self.boundary[edges[:, 1]])
        a, b = self.centres[edges[check, 0]], self.centres[edges[check, 1]]
        clear = pieces_clear(parts, a, mids[check]) & pieces_clear(parts, mids[check], b)
        keep = np.ones(edges.shape[0], dtype=bool)
        keep[check[~clear]] = False
        self.edges, self.midpoints = edges[keep], mids[keep]

    def _pairs(
        self, a: NDArray[np.int64], b: NDArray[np.int64], along: NDArray[np.int64]
    ) -> tuple[NDArray[np.int64], NDArray[np.float64], NDArray[np.float64]]:
        """Distinct free (a, b) label pairs with the first and last unit of their shared edge."""
        mask = (a != b) & self.free[a] & self.free[b]
        a, b, along = a[mask], b[mask], along[mask]
        if a.size == 0:
            return np.zeros((0, 2), np.int64), np.zeros(0), np.zeros(0)
        key = a * len(self.states) + b
        order = np.argsort(key, kind="stable")
        key, along = key[order], along[order]
        _, first = np.unique(key, return_index=True)
        low = np.minimum.reduceat(along, first)
        high = np.maximum.reduceat(along, first)
        pairs = np.column_stack([key[first] // len(self.states), key[first] % len(self.states)])
        return pairs, low.astype(float), high.astype(float) + 1.0

    def _adjacency(self) -> tuple[NDArray[np.int64], NDArray[np.float64]]:
        rows, cols = self.shape
        ii, jj = np.mgrid[0:rows, 0:cols]
        ox, oy = self.origin
        u = self.unit
        # left | right neighbours share a vertical edge at x = origin + (j + 1) u
        lr, lo, hi = self._pairs(
            self.labels[:, :-1].ravel(), self.labels[:, 1:].ravel(), ii[:, :-1].ravel()
        )
        x_lr = ox + (self.cols0[lr[:, 1]] if len(lr) else np.zeros(0)) * u
        mid_lr = np.column_stack([x_lr, oy + (lo + hi) / 2 * u])
        # below / above neighbours share a horizontal edge at y = origin + (i + 1) u
        ud, lo, hi = self._pairs(
            self.labels[:-1, :].ravel(), self.labels[1:, :].ravel(), jj[:-1, :].ravel()
        )
        y_ud = oy + (self.rows0[ud[:, 1]] if len(ud) else np.zeros(0)) * u
        mid_ud = np.column_stack([ox + (lo + hi) / 2 * u, y_ud])
        return np.vstack([lr, ud]), np.vstack([mid_lr, mid_ud])

    def leaf_of_cell(self, i: int, j: int) -> int:
        """Leaf containing finest cell ``(i, j)``."""
        return int(self.labels[i, j])

    def debug(self) -> dict[str, object]:
        """Leaves and graph edges for drawing (capped at ``MAX_DEBUG_LEAVES`` leaves)."""
        u = self.unit
        leaves = [
            {
                "x": float(self.origin[0] + j * u),
                "y": float(self.origin[1] + i * u),
                "size": float(size * u),
                "state": _STATE_NAMES.get(int(state), "mixed"),
            }
            for i, j, size, state in zip(
                self.rows0, self.cols0, self.sizes, self.states, strict=True
            )
        ][:MAX_DEBUG_LEAVES]
        edges = [
            [self.centres[a].tolist(), self.midpoints[k].tolist(), self.centres[b].tolist()]
            for k, (a, b) in enumerate(self.edges[:MAX_DEBUG_LEAVES])
        ]
        return {"cells": leaves, "edges": edges, "resolution": u}


def _resolution(problem: PathProblem) -> float:
    if problem.resolution is not None:
        return float(problem.resolution)
    x0, y0, x1, y1 = problem.world.bounds
    return max(x1 - x0, y1 - y0) / DEFAULT_CELLS


def build_quadtree(
    problem: PathProblem, cspace: ConfigurationSpace, check: Callable[[str], None] | None = None
) -> QuadtreeGraph:
    """Decompose the bounds against the C-obstacles down to the problem's resolution."""
    if cspace.turning:
        raise InvalidInput(
            "method 'quadtree' plans for a translating robot; for a turning rod or rectangle "
            "use 'grid' (x, y, theta slices) or 'topological'",
            loc=("method",),
        )
    r = _resolution(problem)
    x0, y0, x1, y1 = problem.world.bounds
    rows = max(1, math.ceil((y1 - y0) / r - 1e-9))
    cols = max(1, math.ceil((x1 - x0) / r - 1e-9))
    problem.limits.check_cells(
        rows * cols,
        f"quadtree at resolution {r:g} m ({rows} x {cols} finest cells)",
        ("resolution",),
    )
    problem.limits.check_shapes(len(problem.world.all_obstacles), 1)
    parts = Parts(cspace.obstacles)
    leaves = quadtree_leaves(parts, (x0, y0), r, (rows, cols), check)
    return QuadtreeGraph((x0, y0), r, *leaves, (rows, cols), parts)


def _joins(
    problem: PathProblem, tree: QuadtreeGraph, point: NDArray[np.float64], which: str
) -> list[tuple[int, float]]:
    """Free leaves that ``point`` reaches by a clear straight piece to their centre, with costs."""
    rows, cols = tree.shape
    ci = min(rows - 1, max(0, math.floor((point[1] - tree.origin[1]) / tree.unit)))
    cj = min(cols - 1, max(0, math.floor((point[0] - tree.origin[0]) / tree.unit)))
    around = {
        tree.leaf_of_cell(i, j)
        for i in range(max(0, ci - 1), min(rows, ci + 2))
        for j in range(max(0, cj - 1), min(cols, cj + 2))
    }
    joins = []
    for leaf in sorted(around):
        if not tree.free[leaf]:
            continue
        centre = tree.centres[leaf]
        piece = np.array([point, centre])
        if np.all(segment_clearances(piece, problem.world, problem.robot) >= problem.clearance):
            joins.append((leaf, float(math.dist(point, centre))))
    if not joins:
        where = ", ".join(f"{float(v):g}" for v in point)
        raise NoPath(
            f"{which} = [{where}] is clear, but no free quadtree cell around it at resolution "
            f"{tree.unit:g} m is reachable in a straight line; use a finer resolution",
            loc=(which,),
        )
    return joins


@PATH_METHODS.register(
    "quadtree",
    fields={"resolution"},
    flags={USES_RESOLUTION},
    summary="free / mixed / obstacle cells refined down to the resolution, Dijkstra on free leaves",
)
def plan_quadtree(problem: PathProblem, cspace: ConfigurationSpace, budget: Budget) -> PlannedPath:
    """Plan over the quadtree's free cells (see the module docstring)."""
    if (empty := empty_motion(problem)) is not None:
        return empty
    t0 = time.perf_counter()
    tree = build_quadtree(problem, cspace, budget.check)
    budget.check("building the quadtree")
    t1 = time.perf_counter()
    starts = _joins(problem, tree, problem.start, "start")
    goals = _joins(problem, tree, problem.goal, "goal")
    n = len(tree.states)
    source, target = n, n + 1
    a, b = tree.edges[:, 0], tree.edges[:, 1]
    via = tree.midpoints
    weight = np.hypot(*(tree.centres[a] - via).T) + np.hypot(*(via - tree.centres[b]).T)
    heads = [a, b, np.full(len(starts), source), np.array([leaf for leaf, _ in goals])]
    tails = [b, a, np.array([leaf for leaf, _ in starts]), np.full(len(goals), target)]
    costs = [weight, weight, np.array([c for _, c in starts]), np.array([c for _, c in goals])]
    # zero weights would vanish from a sparse matrix: a point at a centre costs a hair
    graph = coo_matrix(
        (np.maximum(np.concatenate(costs), 1e-300), (np.concatenate(heads), np.concatenate(tails))),
        shape=(n + 2, n + 2),
    ).tocsr()
    dist, pred = dijkstra(graph, indices=source, return_predecessors=True)
    t2 = time.perf_counter()
    free_count = int(tree.free.sum())
    if not math.isfinite(dist[target]):
        raise NoPath(
            f"no path through the {free_count} free quadtree cells at resolution {tree.unit:g} m: "
            "the start's free region does not reach the goal",
            loc=("goal",),
        )
    chain = []
    node = int(pred[target])
    while node != source:
        chain.append(node)
        node = int(pred[node])
    chain.reverse()
    edge_of = {(int(p), int(q)): k for k, (p, q) in enumerate(tree.edges)}
    rows_out: list[NDArray[np.float64]] = [problem.start, tree.centres[chain[0]]]
    for p, q in itertools.pairwise(chain):
        k = edge_of.get((p, q), edge_of.get((q, p)))
        assert k is not None
        rows_out += [tree.midpoints[k], tree.centres[q]]
    rows_out.append(problem.goal)
    path = np.array(rows_out, dtype=float)
    keep = np.ones(len(path), dtype=bool)
    keep[1:] = np.any(np.diff(path, axis=0) != 0.0, axis=1)
    path = path[keep] if keep.sum() >= 2 else np.array([problem.start, problem.goal])
    path[0], path[-1] = problem.start, problem.goal
    counts = {
        name: int(np.sum(tree.states == s)) for s, name in ((FREE, "free"), (FULL, "obstacle"))
    }
    counts["mixed"] = len(tree.states) - counts["free"] - counts["obstacle"]
    return PlannedPath(
        path=path,
        formulation="quadtree decomposition (free / mixed / obstacle), Dijkstra over free cells "
        "through shared-edge midpoints",
        solver="scipy.sparse.csgraph.dijkstra",
        iterations=len(chain),
        notes=[
            f"{counts['free']} free, {counts['mixed']} mixed, {counts['obstacle']} obstacle "
            f"leaves; finest cell {tree.unit:g} m",
            f"{len(tree.edges)} adjacencies between free leaves; {len(chain)} cells on the path",
        ],
        timings={"decompose": t1 - t0, "search": t2 - t1},
        debug=tree.debug() if problem.debug else None,
    )
