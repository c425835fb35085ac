"""Graph search shared by the geometric path methods: CSR adjacency, A*, BFS.

The graphs here are small (a few thousand nodes: visibility nodes, triangle
edges, regions), built once per request; a binary heap over a compressed
sparse row (CSR) adjacency is fast enough and, unlike ``scipy.sparse.csgraph``,
keeps zero-length edges (two obstacle corners that coincide) as edges.
"""

from __future__ import annotations

import heapq
import math
from collections import deque
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

__all__ = ["Adjacency", "astar", "bfs", "reconstruct"]


@dataclass(frozen=True)
class Adjacency:
    """An undirected weighted graph in CSR form.

    The neighbours of ``u`` are ``indices[indptr[u]:indptr[u + 1]]``, at ``weights[...]``.
    """

    indptr: NDArray[np.int64]
    indices: NDArray[np.int64]
    weights: NDArray[np.float64]

    @property
    def size(self) -> int:
        """Number of nodes."""
        return int(self.indptr.shape[0] - 1)

    @property
    def edge_count(self) -> int:
        """Number of undirected edges."""
        return int(self.indices.shape[0] // 2)

    @classmethod
    def from_edges(
        cls,
        size: int,
        heads: NDArray[np.int64],
        tails: NDArray[np.int64],
        weights: NDArray[np.float64],
    ) -> Adjacency:
        """Build from undirected edges ``heads[k] -- tails[k]`` of length ``weights[k]``."""
        src = np.concatenate([heads, tails]).astype(np.int64)
        dst = np.concatenate([tails, heads]).astype(np.int64)
        w = np.concatenate([weights, weights]).astype(np.float64)
        order = np.argsort(src, kind="stable")
        counts = np.bincount(src, minlength=size)
        indptr = np.zeros(size + 1, dtype=np.int64)
        np.cumsum(counts, out=indptr[1:])
        return cls(indptr, dst[order], w[order])

    def neighbours(self, node: int) -> NDArray[np.int64]:
        """Neighbour indices of ``node``."""
        return self.indices[self.indptr[node] : self.indptr[node + 1]]


def reconstruct(parent: Sequence[int], target: int) -> list[int]:
    """Follow ``parent`` links (``-1`` at the root) from ``target`` back; return root-first."""
    out = [target]
    while parent[out[-1]] >= 0:
        out.append(parent[out[-1]])
    out.reverse()
    return out


def astar(
    graph: Adjacency,
    coords: NDArray[np.float64],
    source: int,
    target: int,
) -> tuple[list[int], float, int] | None:
    """Shortest path by A* with the straight-line heuristic.

    ``coords`` (``size x 2``) are the nodes' positions [m]; every edge weight must
    be at least the straight distance between its ends (true for polylines), so
    the heuristic is admissible and consistent and the first pop of ``target``
    is optimal. Returns ``(nodes, length, expanded)`` or ``None`` if ``target``
    is unreachable.
    """
    gx, gy = float(coords[target, 0]), float(coords[target, 1])
    xs = coords[:, 0].tolist()
    ys = coords[:, 1].tolist()
    indptr = graph.indptr.tolist()
    indices = graph.indices.tolist()
    weights = graph.weights.tolist()
    best = [math.inf] * graph.size
    parent = [-1] * graph.size
    closed = [False] * graph.size
    best[source] = 0.0
    heap: list[tuple[float, float, int]] = [
        (math.hypot(xs[source] - gx, ys[source] - gy), 0.0, source)
    ]
    expanded = 0
    while heap:
        _, cost, node = heapq.heappop(heap)
        if closed[node]:
            continue
        closed[node] = True
        expanded += 1
        if node == target:
            return reconstruct(parent, target), cost, expanded
        for k in range(indptr[node], indptr[node + 1]):
            nxt = indices[k]
            if closed[nxt]:
                continue
            new = cost + weights[k]
            if new < best[nxt]:
                best[nxt] = new
                parent[nxt] = node
                h = math.hypot(xs[nxt] - gx, ys[nxt] - gy)
                heapq.heappush(heap, (new + h, new, nxt))
    return None


def bfs(graph: Adjacency, source: int, target: int) -> list[int] | None:
    """Fewest-edges path from ``source`` to ``target`` (``None`` if unreachable)."""
    parent = [-2] * graph.size
    parent[source] = -1
    queue = deque([source])
    while queue:
        node = queue.popleft()
        if node == target:
            return reconstruct(parent, target)
        for nxt in graph.neighbours(node).tolist():
            if parent[nxt] == -2:
                parent[nxt] = node
                queue.append(nxt)
    return None
