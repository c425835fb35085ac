"""Shared pieces of the compiled lattice searches (A* and jump point search, numba).

The heap holds one float key per entry, ``g + h (1 + 2^-30)``: the tiny weight
breaks ties in f towards larger g. It makes the heuristic inadmissible by at
most ``2^-30 h`` (< 4e-6 cells on a 2048-cell map), far below the smallest gap
between two different lattice costs ``a + b sqrt 2`` of that size (~1e-4), so
the lattice cost found is still the optimum. Stale heap entries are skipped by
the closed flag (lazy deletion). Several source nodes (each with a start cost)
and target nodes (each with an exit cost to a virtual goal node) let a start
or goal off the lattice join it by the best of its nearby cells; the work
arrays of :class:`Workspace` carry a generation stamp instead of being cleared.
:mod:`solvers.paths._astar` and :mod:`solvers.paths._jps` both build on this
module (and neither imports the other's internals).
"""

from __future__ import annotations

import math

import numpy as np

from solvers._numba import numba

__all__ = ["SQRT2", "TIE_WEIGHT", "Workspace"]

SQRT2 = math.sqrt(2.0)
#: Heap key ``g + h * TIE_WEIGHT``: ties in f go to the larger g (see the module docstring).
TIE_WEIGHT = 1.0 + 2.0**-30


@numba.njit(cache=True, error_model="numpy", inline="always")
def _push(
    keys: np.ndarray, nodes: np.ndarray, size: int, key: float, node: int
) -> tuple[np.ndarray, np.ndarray, int]:  # pragma: no cover - jitted
    """Insert (key, node) into the binary min-heap, doubling the arrays when full."""
    if size == len(keys):
        grown_keys = np.empty(2 * size)
        grown_nodes = np.empty(2 * size, dtype=np.int32)
        grown_keys[:size] = keys[:size]
        grown_nodes[:size] = nodes[:size]
        keys, nodes = grown_keys, grown_nodes
    pos = size
    while pos > 0:
        up = (pos - 1) >> 1
        if keys[up] <= key:
            break
        keys[pos] = keys[up]
        nodes[pos] = nodes[up]
        pos = up
    keys[pos] = key
    nodes[pos] = node
    return keys, nodes, size + 1


@numba.njit(cache=True, error_model="numpy", inline="always")
def _pop(keys: np.ndarray, nodes: np.ndarray, size: int) -> tuple[int, int]:  # pragma: no cover
    """Remove the root; return it and the new size."""
    root = nodes[0]
    size -= 1
    if size > 0:
        key = keys[size]
        node = nodes[size]
        pos = 0
        while True:
            child = 2 * pos + 1
            if child >= size:
                break
            if child + 1 < size and keys[child + 1] < keys[child]:
                child += 1
            if keys[child] >= key:
                break
            keys[pos] = keys[child]
            nodes[pos] = nodes[child]
            pos = child
        keys[pos] = key
        nodes[pos] = node
    return root, size


@numba.njit(cache=True, error_model="numpy", inline="always")
def _octile(ax: int, ay: int, slack: float) -> float:  # pragma: no cover - jitted
    if ax < 0:
        ax = -ax
    if ay < 0:
        ay = -ay
    h = (ax + ay) + (SQRT2 - 2.0) * min(ax, ay) - slack
    return h if h > 0.0 else 0.0


@numba.njit(cache=True, error_model="numpy")
def _seed(
    g: np.ndarray,
    parent: np.ndarray,
    seen: np.ndarray,
    mark: np.ndarray,
    generation: int,
    sources: np.ndarray,
    source_cost: np.ndarray,
    targets: np.ndarray,
    h_of: np.ndarray,
) -> tuple[np.ndarray, np.ndarray, int]:  # pragma: no cover - jitted
    """Mark the targets, make the heap and push the sources (``h_of[s]``: their heuristic)."""
    for t in range(len(targets)):
        mark[targets[t]] = generation
    keys = np.empty(4096)
    nodes = np.empty(4096, dtype=np.int32)
    size = 0
    for s in range(len(sources)):
        node = sources[s]
        if seen[node] == generation and source_cost[s] >= g[node]:
            continue
        seen[node] = generation
        g[node] = source_cost[s]
        parent[node] = -1
        keys, nodes, size = _push(keys, nodes, size, source_cost[s] + h_of[s] * TIE_WEIGHT, node)
    return keys, nodes, size


@numba.njit(cache=True, error_model="numpy", inline="always")
def _next_open(
    keys: np.ndarray, nodes: np.ndarray, size: int, done: np.ndarray, generation: int
) -> tuple[int, int]:  # pragma: no cover - jitted
    """Pop until a node that is not closed yet; close it. Returns (node or -1, size)."""
    while size > 0:
        node, size = _pop(keys, nodes, size)
        if done[node] != generation:
            done[node] = generation
            return node, size
    return -1, size


@numba.njit(cache=True, error_model="numpy", inline="always")
def _relax(
    g: np.ndarray,
    parent: np.ndarray,
    seen: np.ndarray,
    generation: int,
    node: int,
    nxt: int,
    ng: float,
    h: float,
    keys: np.ndarray,
    nodes: np.ndarray,
    size: int,
) -> tuple[np.ndarray, np.ndarray, int]:  # pragma: no cover - jitted
    """Lower ``g[nxt]`` to ``ng`` through ``node`` if that is better, and push it."""
    if seen[nxt] != generation or ng < g[nxt]:
        seen[nxt] = generation
        g[nxt] = ng
        parent[nxt] = node
        keys, nodes, size = _push(keys, nodes, size, ng + h * TIE_WEIGHT, nxt)
    return keys, nodes, size


@numba.njit(cache=True, error_model="numpy")
def _exit(
    g: np.ndarray,
    parent: np.ndarray,
    seen: np.ndarray,
    mark: np.ndarray,
    generation: int,
    node: int,
    virtual: int,
    targets: np.ndarray,
    target_cost: np.ndarray,
    keys: np.ndarray,
    nodes: np.ndarray,
    size: int,
) -> tuple[np.ndarray, np.ndarray, int]:  # pragma: no cover - jitted
    """If ``node`` is a target, offer the virtual goal through it at its cheapest exit cost."""
    if mark[node] != generation:
        return keys, nodes, size
    best = np.inf
    for t in range(len(targets)):
        if targets[t] == node and target_cost[t] < best:
            best = target_cost[t]
    return _relax(
        g, parent, seen, generation, node, virtual, g[node] + best, 0.0, keys, nodes, size
    )


@numba.njit(cache=True, error_model="numpy")
def _finish(
    g: np.ndarray,
    parent: np.ndarray,
    done: np.ndarray,
    generation: int,
    virtual: int,
    expanded: int,
) -> tuple[np.ndarray, int, float]:  # pragma: no cover - jitted
    """Path from a source to the target that reached the virtual goal (empty: none)."""
    if done[virtual] != generation:
        return np.empty(0, dtype=np.int64), expanded, np.inf
    count = 0
    walk = parent[virtual]
    while walk != -1:
        walk = parent[walk]
        count += 1
    out = np.empty(count, dtype=np.int64)
    walk = parent[virtual]
    for idx in range(count - 1, -1, -1):
        out[idx] = walk
        walk = parent[walk]
    return out, expanded, g[virtual]


class Workspace:
    """Per-node arrays reused across searches; a generation stamp replaces clearing them.

    ``seen[v] == generation`` means ``g[v]`` and ``parent[v]`` are valid in the
    current search, ``done[v] == generation`` that ``v`` is closed and
    ``mark[v] == generation`` that ``v`` is a target. Not thread-safe: one per
    lattice, and a lattice belongs to one request.
    """

    def __init__(self, size: int) -> None:
        self.g = np.empty(size)
        self.parent = np.empty(size, dtype=np.int32)
        self.seen = np.zeros(size, dtype=np.uint32)
        self.done = np.zeros(size, dtype=np.uint32)
        self.mark = np.zeros(size, dtype=np.uint32)
        self.generation = 0

    def next_generation(self) -> int:
        """Start a search: a fresh stamp (the arrays are cleared once every 2^32 - 2)."""
        self.generation += 1
        if self.generation >= 2**32 - 1:
            self.seen[:] = 0
            self.done[:] = 0
            self.mark[:] = 0
            self.generation = 1
        return self.generation
