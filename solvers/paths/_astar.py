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
virtual goal leaves the heap its cost is optimal. Ties in f are broken
towards larger g. The heap holds (f, g, node) triples with lazy deletion.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numba
import numpy as np
from numpy.typing import NDArray

__all__ = ["astar"]

SQRT2 = math.sqrt(2.0)


@numba.njit(cache=True)
def _push(
    heap_f: np.ndarray,
    heap_g: np.ndarray,
    heap_node: np.ndarray,
    size: int,
    f: float,
    g: float,
    node: int,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, int]:  # pragma: no cover - jitted
    """Insert (f, g, node), doubling the arrays when full; ties in f prefer larger g."""
    if size == len(heap_f):
        grown_f = np.empty(2 * size)
        grown_g = np.empty(2 * size)
        grown_node = np.empty(2 * size, dtype=np.int64)
        grown_f[:size] = heap_f[:size]
        grown_g[:size] = heap_g[:size]
        grown_node[:size] = heap_node[:size]
        heap_f, heap_g, heap_node = grown_f, grown_g, grown_node
    pos = size
    while pos > 0:
        up = (pos - 1) // 2
        if heap_f[up] > f or (heap_f[up] == f and heap_g[up] < g):
            heap_f[pos] = heap_f[up]
            heap_g[pos] = heap_g[up]
            heap_node[pos] = heap_node[up]
            pos = up
        else:
            break
    heap_f[pos] = f
    heap_g[pos] = g
    heap_node[pos] = node
    return heap_f, heap_g, heap_node, size + 1


@numba.njit(cache=True)
def _search(
    free: np.ndarray,
    slices: int,
    rows: int,
    cols: int,
    sources: np.ndarray,
    source_cost: np.ndarray,
    targets: np.ndarray,
    target_cost: np.ndarray,
    gi: int,
    gj: int,
    slack: float,
    diagonal: bool,
    corner_cutting: bool,
    turn_cost: float,
) -> tuple[np.ndarray, int, float]:  # pragma: no cover - jitted
    n = slices * rows * cols
    plane = rows * cols
    virtual = n  # the goal: reached from a target node at its target cost
    g = np.full(n + 1, np.inf)
    parent = np.full(n + 1, -1, dtype=np.int64)
    closed = np.zeros(n + 1, dtype=np.uint8)
    exit_cost = np.full(n, np.inf)
    for t in range(len(targets)):
        exit_cost[targets[t]] = min(exit_cost[targets[t]], target_cost[t])
    heap_f = np.empty(1024)
    heap_g = np.empty(1024)
    heap_node = np.empty(1024, dtype=np.int64)
    size = 0
    # neighbour offsets: straight first, then diagonal
    di = np.array([-1, 1, 0, 0, -1, -1, 1, 1])
    dj = np.array([0, 0, -1, 1, -1, 1, -1, 1])
    cost = np.array([1.0, 1.0, 1.0, 1.0, SQRT2, SQRT2, SQRT2, SQRT2])
    moves = 8 if diagonal else 4

    for src in range(len(sources)):
        node = sources[src]
        cost0 = source_cost[src]
        if cost0 >= g[node]:
            continue
        g[node] = cost0
        ax = abs((node % plane) // cols - gi)
        ay = abs(node % cols - gj)
        nf = cost0 + max(0.0, (ax + ay) + (SQRT2 - 2.0) * min(ax, ay) - slack)
        heap_f, heap_g, heap_node, size = _push(heap_f, heap_g, heap_node, size, nf, cost0, node)
    expanded = 0
    while size > 0:
        # pop the root
        node = heap_node[0]
        node_g = heap_g[0]
        size -= 1
        if size > 0:
            lf = heap_f[size]
            lg = heap_g[size]
            ln = heap_node[size]
            pos = 0
            while True:
                child = 2 * pos + 1
                if child >= size:
                    break
                right = child + 1
                if right < size and (
                    heap_f[right] < heap_f[child]
                    or (heap_f[right] == heap_f[child] and heap_g[right] > heap_g[child])
                ):
                    child = right
                if heap_f[child] < lf or (heap_f[child] == lf and heap_g[child] > lg):
                    heap_f[pos] = heap_f[child]
                    heap_g[pos] = heap_g[child]
                    heap_node[pos] = heap_node[child]
                    pos = child
                else:
                    break
            heap_f[pos] = lf
            heap_g[pos] = lg
            heap_node[pos] = ln
        if closed[node]:
            continue
        if node_g > g[node]:
            continue
        closed[node] = 1
        expanded += 1
        if node == virtual:
            break
        n_moves = moves + (2 if slices > 1 else 0)
        if exit_cost[node] < np.inf:
            n_moves += 1  # one more "move": to the virtual goal
        k = node // plane
        i = (node % plane) // cols
        j = node % cols
        base = k * plane
        for m in range(n_moves):
            if m == moves + (2 if slices > 1 else 0):
                nxt = virtual
                step = exit_cost[node]
                ni = gi
                nj = gj
            elif m < moves:
                ni = i + di[m]
                nj = j + dj[m]
                if ni < 0 or ni >= rows or nj < 0 or nj >= cols:
                    continue
                nxt = base + ni * cols + nj
                if not free[nxt]:
                    continue
                if (
                    m >= 4
                    and not corner_cutting
                    and (not free[base + ni * cols + j] or not free[base + i * cols + nj])
                ):
                    continue
                step = cost[m]
            else:
                nk = (k + (1 if m == moves else slices - 1)) % slices
                nxt = nk * plane + i * cols + j
                if not free[nxt]:
                    continue
                step = turn_cost
                ni = i
                nj = j
            if closed[nxt]:
                continue
            ng = node_g + step
            if ng < g[nxt]:
                g[nxt] = ng
                parent[nxt] = node
                ax = abs(ni - gi)
                ay = abs(nj - gj)
                nf = ng + max(0.0, (ax + ay) + (SQRT2 - 2.0) * min(ax, ay) - slack)
                if nxt == virtual:
                    nf = ng
                heap_f, heap_g, heap_node, size = _push(
                    heap_f, heap_g, heap_node, size, nf, ng, nxt
                )
    if not closed[virtual]:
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


def astar(
    free: NDArray[np.bool_],
    sources: Sequence[tuple[tuple[int, int, int], float]],
    targets: Sequence[tuple[tuple[int, int, int], float]],
    *,
    diagonal: bool = True,
    corner_cutting: bool = False,
    turn_cost: float = 1.0,
) -> tuple[NDArray[np.int64], int, float]:
    """Shortest lattice path on ``free`` (shape ``(slices, rows, cols)``).

    ``sources`` and ``targets`` are ``((slice, row, col), cost)`` pairs: the
    search may start at any source at its cost and end at any target paying
    its cost (in cells), which is how a start or goal off the lattice joins it.
    The heuristic aims at the first target, less the farthest other target
    (octile distance), so it stays admissible. Returns the nodes as an
    ``(N, 3)`` array of ``(slice, row, col)`` from a source to a target (empty
    when there is no path), the number of expanded nodes, and the total cost
    (``inf`` when none).
    """
    slices, rows, cols = free.shape
    flat = np.ascontiguousarray(free.reshape(-1), dtype=np.uint8)

    def index(node: tuple[int, int, int]) -> int:
        return (node[0] * rows + node[1]) * cols + node[2]

    src = np.array([index(n) for n, _ in sources], dtype=np.int64)
    src_cost = np.array([c for _, c in sources], dtype=float)
    tgt = np.array([index(n) for n, _ in targets], dtype=np.int64)
    tgt_cost = np.array([c for _, c in targets], dtype=float)
    (_, gi, gj), _ = targets[0]
    slack = 0.0
    for (_, ti, tj), _ in targets:
        a, b = abs(ti - gi), abs(tj - gj)
        slack = max(slack, (a + b) + (SQRT2 - 2.0) * min(a, b))
    nodes, expanded, cost = _search(
        flat,
        slices,
        rows,
        cols,
        src,
        src_cost,
        tgt,
        tgt_cost,
        gi,
        gj,
        slack,
        diagonal,
        corner_cutting,
        float(turn_cost),
    )
    plane = rows * cols
    out = np.column_stack([nodes // plane, (nodes % plane) // cols, nodes % cols])
    return out.astype(np.int64), int(expanded), float(cost)
