"""Compiled A* on a (slices x rows x cols) lattice (numba).

Nodes are ``k * rows * cols + i * cols + j``: slice ``k`` (a heading of a
turning robot, else the only one), row ``i``, column ``j``. Moves: the 4 or 8
planar neighbours within a slice (cost 1 or sqrt 2 in cells), and for more
than one slice the two neighbouring slices at the same cell (cost
``turn_cost``, slices wrap around). Without corner cutting a diagonal move needs
both side cells free. Several source nodes (each with a start cost) and
target nodes (each with an exit cost to a virtual goal node) let a start or
goal off the lattice join it by the best of its nearby cells. The heuristic
is the octile distance in the plane to the first target less ``slack`` (the
largest octile distance from it to another target), clipped at 0: it never
overestimates (turns cost >= 0) and is consistent, so the first time the
virtual goal leaves the heap its cost is optimal.

Speed: the allowed planar moves of every node are precomputed as a bit mask
(bounds, free target and the corner rule, vectorized in numpy), and the heap
holds one float key per entry, ``g + h (1 + 2^-30)``: the tiny weight breaks
ties in f towards larger g. It makes the heuristic inadmissible by at most
``2^-30 h`` (< 4e-6 cells on a 2048-cell map), far below the smallest gap
between two different lattice costs ``a + b sqrt 2`` of that size (~1e-4),
so the lattice cost found is still the optimum. Stale heap entries are
skipped by the closed flag (lazy deletion).
"""

from __future__ import annotations

import math
import threading
from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

from solvers._numba import numba

__all__ = ["TIE_WEIGHT", "Lattice", "Workspace", "astar", "move_mask", "warm_up"]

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


@numba.njit(cache=True, error_model="numpy")
def _search(
    mask: np.ndarray,
    free: np.ndarray,
    slices: int,
    rows: int,
    cols: int,
    g: np.ndarray,
    parent: np.ndarray,
    seen: np.ndarray,
    done: np.ndarray,
    mark: np.ndarray,
    generation: int,
    sources: np.ndarray,
    source_cost: np.ndarray,
    targets: np.ndarray,
    target_cost: np.ndarray,
    gi: int,
    gj: int,
    slack: float,
    turn_cost: float,
) -> tuple[np.ndarray, int, float]:  # pragma: no cover - jitted
    plane = rows * cols
    virtual = slices * plane  # the goal: reached from a target node at its target cost
    offsets = np.array([-cols, cols, -1, 1, -cols - 1, -cols + 1, cols - 1, cols + 1])
    di = np.array([-1, 1, 0, 0, -1, -1, 1, 1])
    dj = np.array([0, 0, -1, 1, -1, 1, -1, 1])
    cost = np.array([1.0, 1.0, 1.0, 1.0, SQRT2, SQRT2, SQRT2, SQRT2])
    h_of = np.empty(len(sources))
    for s in range(len(sources)):
        rem = sources[s] % plane
        h_of[s] = _octile(rem // cols - gi, rem % cols - gj, slack)
    keys, nodes, size = _seed(
        g, parent, seen, mark, generation, sources, source_cost, targets, h_of
    )
    expanded = 0
    while True:
        node, size = _next_open(keys, nodes, size, done, generation)
        if node < 0 or node == virtual:
            break
        expanded += 1
        k = node // plane
        rem = node - k * plane
        i = rem // cols
        j = rem - i * cols
        bits = mask[node]
        m = 0
        while bits:
            nxt = node + offsets[m]
            if bits & 1 and done[nxt] != generation:
                ng = g[node] + cost[m]
                h = _octile(i + di[m] - gi, j + dj[m] - gj, slack)
                keys, nodes, size = _relax(
                    g, parent, seen, generation, node, nxt, ng, h, keys, nodes, size
                )
            bits >>= 1
            m += 1
        if slices > 1:
            h_here = _octile(i - gi, j - gj, slack)
            for turn in (1, slices - 1):
                nxt = ((k + turn) % slices) * plane + rem
                if free[nxt] and done[nxt] != generation:
                    ng = g[node] + turn_cost
                    keys, nodes, size = _relax(
                        g, parent, seen, generation, node, nxt, ng, h_here, keys, nodes, size
                    )
        keys, nodes, size = _exit(
            g,
            parent,
            seen,
            mark,
            generation,
            node,
            virtual,
            targets,
            target_cost,
            keys,
            nodes,
            size,
        )
    return _finish(g, parent, done, generation, virtual, expanded)


def move_mask(free: NDArray[np.bool_], diagonal: bool, corner_cutting: bool) -> NDArray[np.uint8]:
    """Bit ``m`` of a node is set when planar move ``m`` from it is allowed.

    Moves 0-3: up, down, left, right (rows, columns); 4-7: the diagonals,
    which without corner cutting need both side cells free.
    """
    _, rows, cols = free.shape
    mask = np.zeros(free.shape, dtype=np.uint8)
    moves = [(-1, 0), (1, 0), (0, -1), (0, 1), (-1, -1), (-1, 1), (1, -1), (1, 1)]
    for m, (di, dj) in enumerate(moves[: 8 if diagonal else 4]):
        i0, i1 = max(0, -di), rows - max(0, di)
        j0, j1 = max(0, -dj), cols - max(0, dj)
        ok = free[:, i0:i1, j0:j1] & free[:, i0 + di : i1 + di, j0 + dj : j1 + dj]
        if di and dj and not corner_cutting:
            ok = ok & free[:, i0 + di : i1 + di, j0:j1] & free[:, i0:i1, j0 + dj : j1 + dj]
        mask[:, i0:i1, j0:j1] |= ok.astype(np.uint8) << m
    return mask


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


Node = tuple[int, int, int]
"""``(slice, row, col)``."""


class Lattice:
    """A prepared search lattice: free cells, move rules, and reusable work arrays.

    ``free`` has shape ``(slices, rows, cols)``. With one slice, 8-connected
    moves and no corner cutting, :meth:`search` runs jump point search
    (:mod:`solvers.paths._jps`); otherwise A* over the precomputed move mask.
    Both are optimal and return every cell of the path.
    """

    def __init__(
        self,
        free: NDArray[np.bool_],
        *,
        diagonal: bool = True,
        corner_cutting: bool = False,
        jump_points: bool | None = None,
    ) -> None:
        slices, rows, cols = free.shape
        if (slices * rows * cols) >= 2**31 - 2:
            raise ValueError("lattice too large for 32-bit node indices")
        self.shape = (int(slices), int(rows), int(cols))
        if jump_points is None:
            jump_points = slices == 1 and diagonal and not corner_cutting
        if jump_points and not (slices == 1 and diagonal and not corner_cutting):
            raise ValueError("jump point search needs one slice, 8 moves and no corner cutting")
        self.jump_points = jump_points
        if jump_points:
            self.padded = np.zeros((rows + 2, cols + 2), dtype=np.uint8)
            self.padded[1:-1, 1:-1] = free[0]
            from solvers.paths._jps import straight_tables

            self.tables = straight_tables(self.padded)
            self.work = Workspace(self.padded.size + 1)
        else:
            self.flat_free = np.ascontiguousarray(free.reshape(-1), dtype=np.uint8)
            self.flat_mask = np.ascontiguousarray(
                move_mask(free, diagonal, corner_cutting).reshape(-1)
            )
            self.work = Workspace(self.flat_free.size + 1)

    def search(
        self,
        sources: Sequence[tuple[Node, float]],
        targets: Sequence[tuple[Node, float]],
        turn_cost: float = 1.0,
    ) -> tuple[NDArray[np.int64], int, float]:
        """Cheapest path from any source (at its cost) to any target (paying its cost).

        Costs are in cells. The heuristic aims at the first target, less the
        farthest other target (octile distance), so it stays admissible.
        Returns the ``(N, 3)`` nodes ``(slice, row, col)`` from a source to a
        target (empty when there is none), the expanded count and the cost.
        """
        slices, rows, cols = self.shape
        (_, gi, gj), _ = targets[0]
        slack = 0.0
        for (_, ti, tj), _ in targets:
            a, b = abs(ti - gi), abs(tj - gj)
            slack = max(slack, (a + b) + (SQRT2 - 2.0) * min(a, b))
        w = self.work
        generation = w.next_generation()
        src_cost = np.array([c for _, c in sources], dtype=float)
        tgt_cost = np.array([c for _, c in targets], dtype=float)
        if self.jump_points:
            from solvers.paths._jps import jps_search

            width = cols + 2
            src = np.array([(n[1] + 1) * width + n[2] + 1 for n, _ in sources], dtype=np.int64)
            tgt = np.array([(n[1] + 1) * width + n[2] + 1 for n, _ in targets], dtype=np.int64)
            jumps, expanded, cost = jps_search(
                self.padded, self.tables, w.g, w.parent, w.seen, w.done, w.mark, generation,
                src, src_cost, tgt, tgt_cost, gi + 1, gj + 1, slack,
            )  # fmt: skip
            if len(jumps) == 0:
                return np.zeros((0, 3), dtype=np.int64), int(expanded), float(cost)
            cells = np.column_stack([jumps // width - 1, jumps % width - 1])
            d = np.diff(cells, axis=0)
            moves = np.repeat(np.sign(d), np.abs(d).max(axis=1), axis=0)
            start = np.zeros((1, 2), dtype=np.int64)
            walk = cells[0] + np.vstack([start, np.cumsum(moves, axis=0)])
            out = np.column_stack([np.zeros(len(walk), dtype=np.int64), walk])
            return out.astype(np.int64), int(expanded), float(cost)
        plane = rows * cols
        src = np.array([(n[0] * rows + n[1]) * cols + n[2] for n, _ in sources], dtype=np.int64)
        tgt = np.array([(n[0] * rows + n[1]) * cols + n[2] for n, _ in targets], dtype=np.int64)
        nodes, expanded, cost = _search(
            self.flat_mask, self.flat_free, slices, rows, cols,
            w.g, w.parent, w.seen, w.done, w.mark, generation,
            src, src_cost, tgt, tgt_cost, gi, gj, slack, float(turn_cost),
        )  # fmt: skip
        out = np.column_stack([nodes // plane, (nodes % plane) // cols, nodes % cols])
        return out.astype(np.int64), int(expanded), float(cost)


def astar(
    free: NDArray[np.bool_],
    sources: Sequence[tuple[Node, float]],
    targets: Sequence[tuple[Node, float]],
    *,
    diagonal: bool = True,
    corner_cutting: bool = False,
    turn_cost: float = 1.0,
    jump_points: bool | None = None,
) -> tuple[NDArray[np.int64], int, float]:
    """One search on a fresh :class:`Lattice` (see :meth:`Lattice.search`)."""
    lattice = Lattice(
        free, diagonal=diagonal, corner_cutting=corner_cutting, jump_points=jump_points
    )
    return lattice.search(sources, targets, turn_cost)


_WARM = threading.Event()


def warm_up() -> None:
    """Compile (or load from numba's cache) both search kernels once per process.

    A cold compile takes several seconds; the dispatcher calls this before a
    request's time budget starts, and the service calls it in a background
    thread at start-up, so no request is charged for it.
    """
    if _WARM.is_set():
        return
    free = np.ones((2, 3, 3), dtype=bool)
    Lattice(free[:1]).search([((0, 0, 0), 0.0)], [((0, 2, 2), 0.0)])
    Lattice(free, jump_points=False).search([((0, 0, 0), 0.0)], [((1, 2, 2), 0.0)])
    _WARM.set()
