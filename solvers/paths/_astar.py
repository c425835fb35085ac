"""Compiled A* on a (slices x rows x cols) lattice (numba).

Nodes are ``k * rows * cols + i * cols + j``: slice ``k`` (a heading of a
turning robot, else the only one), row ``i``, column ``j``. Moves: the 4 or 8
planar neighbours within a slice (cost 1 or sqrt 2 in cells), and for more
than one slice the two neighbouring slices at the same cell (cost
``turn_cost``, slices wrap around). Without corner cutting a diagonal move needs
both side cells free. The heuristic is the octile distance in the plane, which
never overestimates (turns cost >= 0), so the first time the goal is taken
from the heap its cost is optimal. Ties in f are broken towards larger g.
The heap holds (f, -g, node) triples with lazy deletion.
"""

from __future__ import annotations

import math

import numba
import numpy as np
from numpy.typing import NDArray

__all__ = ["astar"]

SQRT2 = math.sqrt(2.0)


@numba.njit(cache=True)
def _search(
    free: np.ndarray,
    slices: int,
    rows: int,
    cols: int,
    start: int,
    goal: int,
    diagonal: bool,
    corner_cutting: bool,
    turn_cost: float,
) -> tuple[np.ndarray, int, float]:  # pragma: no cover - jitted
    n = slices * rows * cols
    plane = rows * cols
    g = np.full(n, np.inf)
    parent = np.full(n, -1, dtype=np.int64)
    closed = np.zeros(n, dtype=np.uint8)
    capacity = 1024
    heap_f = np.empty(capacity)
    heap_g = np.empty(capacity)
    heap_node = np.empty(capacity, dtype=np.int64)
    size = 0
    gi = (goal % plane) // cols
    gj = goal % cols
    # neighbour offsets: straight first, then diagonal
    di = np.array([-1, 1, 0, 0, -1, -1, 1, 1])
    dj = np.array([0, 0, -1, 1, -1, 1, -1, 1])
    cost = np.array([1.0, 1.0, 1.0, 1.0, SQRT2, SQRT2, SQRT2, SQRT2])
    moves = 8 if diagonal else 4

    g[start] = 0.0
    si = (start % plane) // cols
    sj = start % cols
    ddx = abs(si - gi)
    ddy = abs(sj - gj)
    heap_f[0] = (ddx + ddy) + (SQRT2 - 2.0) * min(ddx, ddy)
    heap_g[0] = 0.0
    heap_node[0] = start
    size = 1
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
        if node == goal:
            break
        k = node // plane
        i = (node % plane) // cols
        j = node % cols
        base = k * plane
        n_moves = moves + (2 if slices > 1 else 0)
        for m in range(n_moves):
            if m < moves:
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
                nf = ng + (ax + ay) + (SQRT2 - 2.0) * min(ax, ay)
                if size == capacity:
                    capacity *= 2
                    nf_arr = np.empty(capacity)
                    ng_arr = np.empty(capacity)
                    nn_arr = np.empty(capacity, dtype=np.int64)
                    nf_arr[:size] = heap_f[:size]
                    ng_arr[:size] = heap_g[:size]
                    nn_arr[:size] = heap_node[:size]
                    heap_f = nf_arr
                    heap_g = ng_arr
                    heap_node = nn_arr
                # sift up
                pos = size
                size += 1
                while pos > 0:
                    up = (pos - 1) // 2
                    if heap_f[up] > nf or (heap_f[up] == nf and heap_g[up] < ng):
                        heap_f[pos] = heap_f[up]
                        heap_g[pos] = heap_g[up]
                        heap_node[pos] = heap_node[up]
                        pos = up
                    else:
                        break
                heap_f[pos] = nf
                heap_g[pos] = ng
                heap_node[pos] = nxt
    if not closed[goal]:
        return np.empty(0, dtype=np.int64), expanded, np.inf
    count = 1
    walk = goal
    while walk != start:
        walk = parent[walk]
        count += 1
    out = np.empty(count, dtype=np.int64)
    walk = goal
    for idx in range(count - 1, -1, -1):
        out[idx] = walk
        walk = parent[walk]
    return out, expanded, g[goal]


def astar(
    free: NDArray[np.bool_],
    start: tuple[int, int, int],
    goal: tuple[int, int, int],
    *,
    diagonal: bool = True,
    corner_cutting: bool = False,
    turn_cost: float = 1.0,
) -> tuple[NDArray[np.int64], int, float]:
    """Shortest lattice path on ``free`` (shape ``(slices, rows, cols)``).

    ``start`` and ``goal`` are ``(slice, row, col)``. Returns the nodes as an
    ``(N, 3)`` array of ``(slice, row, col)`` (empty when there is no path),
    the number of expanded nodes, and the path's cost in cells (``inf`` when
    none).
    """
    slices, rows, cols = free.shape
    flat = np.ascontiguousarray(free.reshape(-1), dtype=np.uint8)
    s = (start[0] * rows + start[1]) * cols + start[2]
    t = (goal[0] * rows + goal[1]) * cols + goal[2]
    nodes, expanded, cost = _search(
        flat, slices, rows, cols, s, t, diagonal, corner_cutting, float(turn_cost)
    )
    plane = rows * cols
    out = np.column_stack([nodes // plane, (nodes % plane) // cols, nodes % cols])
    return out.astype(np.int64), int(expanded), float(cost)
