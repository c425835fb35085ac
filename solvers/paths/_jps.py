"""Jump point search (numba) for 8-connected grids without corner cutting.

Harabor and Grastien's jump point search prunes the neighbours of a node to
those an optimal path could need, given the direction it arrived from, and
"jumps" along straight and diagonal lines until a node with a *forced*
neighbour (or a target) appears; only those jump points enter the heap. It
returns the same optimal cost as A* on a uniform-cost grid with octile moves.
The rules here are the variant where a diagonal step needs both side cells
free (no corner cutting):

* a straight jump stops at a cell where a side cell is free but the cell
  behind it (against the direction of travel) is blocked;
* a diagonal jump stops where a straight jump along either of its two
  components finds a jump point, and ends when a side cell ahead is blocked;
* from a node reached straight, the successors are straight ahead, the two
  sides, and the two diagonals ahead whose sides are free; from a node
  reached diagonally, the two components and the diagonal.

The grid is padded with one blocked cell on every side, so no bounds checks.
Straight jumps are table lookups (JPS+): :func:`straight_tables` stores, for
every cell and cardinal direction, the distance to the next straight jump
point or to the wall, computed once per lattice in one backward sweep per
direction; a jump then only checks whether a target lies on the line first.
Heap, key, work arrays and multi-source/target conventions are those of
:mod:`solvers.paths._search_kernel` (one key ``g + h (1 + 2^-30)``, generation
stamps instead of cleared arrays, a virtual goal reached from each target at
its exit cost).
"""

from __future__ import annotations

import numpy as np

from solvers._numba import numba
from solvers.paths._search_kernel import SQRT2, _exit, _finish, _next_open, _octile, _relax, _seed

__all__ = ["jps_search", "straight_tables"]


@numba.njit(cache=True, error_model="numpy", inline="always")
def _forced(free: np.ndarray, i: int, j: int, di: int, dj: int) -> bool:  # pragma: no cover
    """Whether (i, j), entered along the cardinal direction (di, dj), has a forced neighbour."""
    if di != 0:
        return (free[i, j - 1] and not free[i - di, j - 1]) or (
            free[i, j + 1] and not free[i - di, j + 1]
        )
    return (free[i - 1, j] and not free[i - 1, j - dj]) or (
        free[i + 1, j] and not free[i + 1, j - dj]
    )


@numba.njit(cache=True, error_model="numpy")
def straight_tables(free: np.ndarray) -> np.ndarray:  # pragma: no cover - jitted
    """Jump distances along the 4 cardinal directions (JPS+), ``(4, rows, cols)`` int32.

    Direction ``d`` is ``(-1, 0), (1, 0), (0, -1), (0, 1)``. ``t = table[d, i, j]``:
    ``t > 0``: the first jump point is ``t`` cells away; ``t <= 0``: there is
    none, and ``-t`` free cells lie ahead before a blocked one. Computed from
    the far end backwards: ``t(x) = 0`` if the next cell is blocked, ``1`` if it
    has a forced neighbour, else ``t(next) +- 1``.
    """
    rows, cols = free.shape
    table = np.zeros((4, rows, cols), dtype=np.int32)
    steps = ((-1, 0), (1, 0), (0, -1), (0, 1))
    for d in range(4):
        di, dj = steps[d]
        for a in range(1, rows - 1):
            i = a if di <= 0 else rows - 1 - a
            for b in range(1, cols - 1):
                j = b if dj <= 0 else cols - 1 - b
                ni, nj = i + di, j + dj
                if not free[ni, nj]:
                    table[d, i, j] = 0
                elif _forced(free, ni, nj, di, dj):
                    table[d, i, j] = 1
                else:
                    t = table[d, ni, nj]
                    table[d, i, j] = t + 1 if t > 0 else t - 1
    return table


@numba.njit(cache=True, error_model="numpy", inline="always")
def _jump_straight(
    tables: np.ndarray, cells: np.ndarray, i: int, j: int, di: int, dj: int
) -> tuple[int, int]:  # pragma: no cover - jitted
    """First jump point (or target in ``cells``) from (i, j) along a cardinal direction."""
    d = (0 if di < 0 else 1) if di != 0 else (2 if dj < 0 else 3)
    t = tables[d, i, j]
    reach = t if t > 0 else -t
    best = reach + 1
    for k in range(len(cells)):
        ti, tj = cells[k, 0], cells[k, 1]
        if di != 0 and tj == j:
            ahead = (ti - i) * di
        elif dj != 0 and ti == i:
            ahead = (tj - j) * dj
        else:
            continue
        if 1 <= ahead < best:
            best = ahead
    if best <= reach:
        return i + di * best, j + dj * best
    if t > 0:
        return i + di * t, j + dj * t
    return -1, -1


@numba.njit(cache=True, error_model="numpy")
def _jump(
    free: np.ndarray,
    tables: np.ndarray,
    cells: np.ndarray,
    target: np.ndarray,
    generation: int,
    i: int,
    j: int,
    di: int,
    dj: int,
) -> tuple[int, int]:  # pragma: no cover - jitted
    """First jump point from (i, j) in direction (di, dj), or (-1, -1)."""
    if di == 0 or dj == 0:
        return _jump_straight(tables, cells, i, j, di, dj)
    while True:
        i += di
        j += dj
        if not free[i, j]:
            return -1, -1
        if target[i, j] == generation:
            return i, j
        if _jump_straight(tables, cells, i, j, di, 0)[0] >= 0:
            return i, j
        if _jump_straight(tables, cells, i, j, 0, dj)[0] >= 0:
            return i, j
        if not (free[i + di, j] and free[i, j + dj]):
            return -1, -1


@numba.njit(cache=True, error_model="numpy")
def _successors(
    free: np.ndarray, i: int, j: int, pi: int, pj: int, out: np.ndarray
) -> int:  # pragma: no cover - jitted
    """Pruned directions from (i, j) arrived at from (pi, pj) (none: pi < 0) into ``out``."""
    count = 0
    if pi < 0:
        for di in (-1, 0, 1):
            for dj in (-1, 0, 1):
                if di == 0 and dj == 0:
                    continue
                if not free[i + di, j + dj]:
                    continue
                if di != 0 and dj != 0 and not (free[i + di, j] and free[i, j + dj]):
                    continue
                out[count, 0] = di
                out[count, 1] = dj
                count += 1
        return count
    di = (i > pi) - (i < pi)
    dj = (j > pj) - (j < pj)
    if di != 0 and dj != 0:
        side_i = free[i + di, j]
        side_j = free[i, j + dj]
        if side_i:
            out[count, 0], out[count, 1] = di, 0
            count += 1
        if side_j:
            out[count, 0], out[count, 1] = 0, dj
            count += 1
        if side_i and side_j and free[i + di, j + dj]:
            out[count, 0], out[count, 1] = di, dj
            count += 1
        return count
    if di != 0:  # moving along rows; the sides are the columns j -/+ 1
        ahead = free[i + di, j]
        left = free[i, j - 1]
        right = free[i, j + 1]
        if ahead:
            out[count, 0], out[count, 1] = di, 0
            count += 1
            if left and free[i + di, j - 1]:
                out[count, 0], out[count, 1] = di, -1
                count += 1
            if right and free[i + di, j + 1]:
                out[count, 0], out[count, 1] = di, 1
                count += 1
        if left:
            out[count, 0], out[count, 1] = 0, -1
            count += 1
        if right:
            out[count, 0], out[count, 1] = 0, 1
            count += 1
        return count
    ahead = free[i, j + dj]
    down = free[i - 1, j]
    up = free[i + 1, j]
    if ahead:
        out[count, 0], out[count, 1] = 0, dj
        count += 1
        if down and free[i - 1, j + dj]:
            out[count, 0], out[count, 1] = -1, dj
            count += 1
        if up and free[i + 1, j + dj]:
            out[count, 0], out[count, 1] = 1, dj
            count += 1
    if down:
        out[count, 0], out[count, 1] = -1, 0
        count += 1
    if up:
        out[count, 0], out[count, 1] = 1, 0
        count += 1
    return count


@numba.njit(cache=True, error_model="numpy")
def jps_search(
    free: np.ndarray,
    tables: np.ndarray,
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
) -> tuple[np.ndarray, int, float]:  # pragma: no cover - jitted
    """Jump point search on a padded grid (cells ``(i, j)`` with a blocked border).

    Nodes are ``i * cols + j`` in padded coordinates; the work arrays follow
    :class:`solvers.paths._search_kernel.Workspace`. Returns the jump points from a
    source to a target, the number of expanded nodes and the cost.
    """
    rows, cols = free.shape
    virtual = rows * cols
    target = mark[: rows * cols].reshape(rows, cols)
    cells = np.empty((len(targets), 2), dtype=np.int64)
    for t in range(len(targets)):
        cells[t, 0] = targets[t] // cols
        cells[t, 1] = targets[t] % cols
    h_of = np.empty(len(sources))
    for s in range(len(sources)):
        h_of[s] = _octile(sources[s] // cols - gi, sources[s] % cols - gj, slack)
    keys, nodes, size = _seed(
        g, parent, seen, mark, generation, sources, source_cost, targets, h_of
    )
    directions = np.empty((8, 2), dtype=np.int64)
    arrival = np.empty(rows * cols, dtype=np.uint8)
    expanded = 0
    while True:
        node, size = _next_open(keys, nodes, size, done, generation)
        if node < 0 or node == virtual:
            break
        expanded += 1
        i = node // cols
        j = node - i * cols
        p = parent[node]
        if p < 0:
            pi, pj = -1, -1
        else:
            step = arrival[node]  # direction of arrival, coded (di + 1) * 3 + (dj + 1)
            pi, pj = i - (step // 3 - 1), j - (step % 3 - 1)
        count = _successors(free, i, j, pi, pj, directions)
        for d in range(count):
            di, dj = directions[d, 0], directions[d, 1]
            ji, jj = _jump(free, tables, cells, target, generation, i, j, di, dj)
            nxt = ji * cols + jj
            if ji < 0 or done[nxt] == generation:
                continue
            steps = max(abs(ji - i), abs(jj - j))
            ng = g[node] + (steps * SQRT2 if ji != i and jj != j else float(steps))
            if seen[nxt] != generation or ng < g[nxt]:
                arrival[nxt] = (di + 1) * 3 + (dj + 1)
                h = _octile(ji - gi, jj - gj, slack)
                keys, nodes, size = _relax(
                    g, parent, seen, generation, node, nxt, ng, h, keys, nodes, size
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
