"""Compiled D* Lite (Koenig and Likhachev 2002, the optimized version with ``km``).

Nodes are ``i * cols + j``. The search runs from the goal towards the robot:
``g[s]`` and ``rhs[s]`` estimate the cost [cells] from ``s`` to the goal;
``key(s) = [min(g, rhs) + h(start, s) + km, k2(s)]`` with the octile
heuristic and the tie rule ``k2`` below. Moves are the 8 planar neighbours
(cost 1 or sqrt 2) between free cells; without corner cutting a diagonal
needs both side cells free (the rule of ``/v1/paths`` ``grid``,
:func:`solvers.paths.move_mask`). Moves are symmetric, so successors and
predecessors are the same cells.

The open list is an indexed binary heap (``pos[s]`` is ``s``'s place, -1 when
absent) with lexicographic keys, so ``U.Update`` and ``U.Remove`` are
``O(log n)``. An edge change is handled by recomputing ``rhs`` of every cell
whose outgoing moves changed (the 3 x 3 block around each changed cell,
which holds every diagonal whose corner rule the cell takes part in) and
``UpdateVertex``; this is the paper's treatment of increases and decreases
alike.

Keys compare with a tolerance ``TIE``: ties in the first component are
common (the octile heuristic is exact in open space) and the second
component must decide them, which it cannot if rounding has already split
two equal first components by an ulp (the search then stops early with a
too short path). Lattice costs are ``a + b sqrt 2``, so two different ones
are far apart and the tolerant order is the exact order of the true values.

Ties in the first component go to the locally underconsistent cells
(``g < rhs``) first, smallest ``g`` first as in the paper, and then to the
overconsistent ones **largest** ``rhs`` first: the cell nearest the robot, as
A* breaks its ties towards larger ``g``. The paper's rule (smallest
``min(g, rhs)`` first for every cell) expands the whole band of cells whose
first component equals the optimum before the robot's own key is reached; in
open space under the octile heuristic that band is a parallelogram between
the two ends. The order stays correct because what the paper's rule must
guarantee is kept: an underconsistent cell whose stale ``g`` the robot's value
might rest on has a first component at most the robot's and is expanded before
it (a cell's ``rhs`` taken from a stale ``g[v]`` has a first component at least
``v``'s), and an overconsistent cell is only expanded with its ``rhs`` exact
(a better one would give some open cell a strictly smaller first component).
``k2`` codes the rule in one number: ``g`` for an underconsistent cell,
``SPAN - min(g, rhs)`` otherwise, with ``SPAN`` above any two path costs.
"""

from __future__ import annotations

import math

import numpy as np

from solvers._numba import numba

__all__ = [
    "DI",
    "DJ",
    "KEY_ORDER",
    "MOVE_COST",
    "compute",
    "extract_path",
    "initialize",
    "rekey",
    "repair",
    "update_cells",
]

SQRT2 = math.sqrt(2.0)
#: Move ``m``: row step, column step, cost [cells] (the order of ``_astar.move_mask``).
DI = np.array([-1, 1, 0, 0, -1, -1, 1, 1], dtype=np.int64)
DJ = np.array([0, 0, -1, 1, -1, 1, -1, 1], dtype=np.int64)
MOVE_COST = np.array([1.0, 1.0, 1.0, 1.0, SQRT2, SQRT2, SQRT2, SQRT2])
#: Keys closer than this [cells] are equal: above the rounding of sums of 1 and sqrt 2
#: along any path (< 1e-8 on a 4096-cell side), below the smallest gap between two
#: different lattice costs ``a + b sqrt 2`` of that size (> 5e-5).
TIE = 1e-7
#: ``k2`` of an overconsistent (or consistent) cell is ``SPAN - min(g, rhs)``: above every
#: underconsistent cell's ``g`` (a path cost: < 1.5e6 cells on the navigation cap of 2^20
#: cells, < 2.4e7 on a 4096-cell side), with rounding there (3e-8) below ``TIE``.
SPAN = float(2**27)
#: Stored search states carry this: 1 was the paper's tie rule (``k2 = min(g, rhs)``).
KEY_ORDER = 2


@numba.njit(cache=True, inline="always")
def _octile(a: int, b: int, cols: int) -> float:  # pragma: no cover - jitted
    di = abs(a // cols - b // cols)
    dj = abs(a % cols - b % cols)
    return (di + dj) + (SQRT2 - 2.0) * min(di, dj)


@numba.njit(cache=True, inline="always")
def _less(a1: float, a2: float, b1: float, b2: float) -> bool:  # pragma: no cover - jitted
    """Key ``a`` before key ``b``: lexicographic, values within ``TIE`` equal."""
    if a1 < b1 - TIE:
        return True
    if a1 > b1 + TIE:
        return False
    return a2 < b2 - TIE


@numba.njit(cache=True, inline="always")
def _second(g: float, rhs: float) -> float:  # pragma: no cover - jitted
    """``k2``: ties to underconsistent cells (smallest ``g``), then to the largest ``rhs``."""
    if g < rhs - TIE:
        return g
    return SPAN - rhs


@numba.njit(cache=True)
def _sift_up(heap, k1, k2, pos, at):  # type: ignore[no-untyped-def]  # pragma: no cover
    node = heap[at]
    a1, a2 = k1[at], k2[at]
    while at > 0:
        up = (at - 1) >> 1
        if not _less(a1, a2, k1[up], k2[up]):
            break
        heap[at], k1[at], k2[at] = heap[up], k1[up], k2[up]
        pos[heap[at]] = at
        at = up
    heap[at], k1[at], k2[at] = node, a1, a2
    pos[node] = at


@numba.njit(cache=True)
def _sift_down(heap, k1, k2, pos, at, size):  # type: ignore[no-untyped-def]  # pragma: no cover
    node = heap[at]
    a1, a2 = k1[at], k2[at]
    while True:
        child = 2 * at + 1
        if child >= size:
            break
        if child + 1 < size and _less(k1[child + 1], k2[child + 1], k1[child], k2[child]):
            child += 1
        if not _less(k1[child], k2[child], a1, a2):
            break
        heap[at], k1[at], k2[at] = heap[child], k1[child], k2[child]
        pos[heap[at]] = at
        at = child
    heap[at], k1[at], k2[at] = node, a1, a2
    pos[node] = at


@numba.njit(cache=True)
def _heap_set(heap, k1, k2, pos, size, node, a1, a2):  # type: ignore[no-untyped-def]  # pragma: no cover
    """Insert ``node`` or change its key; return the new size."""
    at = pos[node]
    if at < 0:
        at = size
        size += 1
        heap[at] = node
        pos[node] = at
        k1[at], k2[at] = a1, a2
        _sift_up(heap, k1, k2, pos, at)
        return size
    old1, old2 = k1[at], k2[at]
    k1[at], k2[at] = a1, a2
    if _less(a1, a2, old1, old2):
        _sift_up(heap, k1, k2, pos, at)
    else:
        _sift_down(heap, k1, k2, pos, at, size)
    return size


@numba.njit(cache=True)
def _heap_remove(heap, k1, k2, pos, size, node):  # type: ignore[no-untyped-def]  # pragma: no cover
    """Remove ``node`` (present); return the new size."""
    at = pos[node]
    pos[node] = -1
    size -= 1
    if at == size:
        return size
    moved = heap[size]
    heap[at], k1[at], k2[at] = moved, k1[size], k2[size]
    pos[moved] = at
    _sift_up(heap, k1, k2, pos, at)
    _sift_down(heap, k1, k2, pos, pos[moved], size)
    return size


@numba.njit(cache=True, inline="always")
def _cost(free, rows, cols, corner_cutting, u, ui, uj, m):  # type: ignore[no-untyped-def]  # pragma: no cover
    """Cost of move ``m`` from ``u`` = ``(ui, uj)`` (inf when not allowed).

    Cells travel with their row and column: the search divides by ``cols``
    once per expansion, not once per move.
    """
    i = ui + DI[m]
    j = uj + DJ[m]
    if i < 0 or i >= rows or j < 0 or j >= cols:
        return np.inf
    if not free[u] or not free[u + DI[m] * cols + DJ[m]]:
        return np.inf
    if m >= 4 and not corner_cutting and not (free[u + DI[m] * cols] and free[u + DJ[m]]):
        return np.inf
    return MOVE_COST[m]


@numba.njit(cache=True)
def _best_rhs(free, g, rows, cols, corner_cutting, u, ui, uj):  # type: ignore[no-untyped-def]  # pragma: no cover
    best = np.inf
    for m in range(8):
        c = _cost(free, rows, cols, corner_cutting, u, ui, uj, m)
        if c < np.inf:
            v = u + DI[m] * cols + DJ[m]
            if c + g[v] < best:
                best = c + g[v]
    return best


@numba.njit(cache=True, inline="always")
def _octile_ij(ai, aj, bi, bj):  # type: ignore[no-untyped-def]  # pragma: no cover - jitted
    di = abs(ai - bi)
    dj = abs(aj - bj)
    return (di + dj) + (SQRT2 - 2.0) * min(di, dj)


@numba.njit(cache=True)
def _update_vertex(g, rhs, heap, k1, k2, pos, size, u, ui, uj, si, sj, km):  # type: ignore[no-untyped-def]  # pragma: no cover
    """UpdateVertex of ``u`` = ``(ui, uj)``; the robot is at ``(si, sj)``.

    ``u`` is consistent when ``g`` and ``rhs`` agree within ``TIE``: two sums of
    the same lattice cost in another order differ by an ulp, and that is no
    change (queued, it would be expanded again and pass its ulp on to every
    cell beyond it).
    """
    if g[u] != rhs[u] and not abs(g[u] - rhs[u]) <= TIE:
        low = min(g[u], rhs[u])
        return _heap_set(
            heap, k1, k2, pos, size, u, low + _octile_ij(si, sj, ui, uj) + km, _second(g[u], rhs[u])
        )
    if pos[u] >= 0:
        return _heap_remove(heap, k1, k2, pos, size, u)
    return size


@numba.njit(cache=True)
def initialize(g, rhs, heap, k1, k2, pos, goal, start, cols):  # type: ignore[no-untyped-def]  # pragma: no cover
    """Reset every value; the goal alone is open. Returns the heap size (1)."""
    g[:] = np.inf
    rhs[:] = np.inf
    pos[:] = -1
    rhs[goal] = 0.0
    return _heap_set(heap, k1, k2, pos, 0, goal, _octile(start, goal, cols), _second(g[goal], 0.0))


@numba.njit(cache=True)
def rekey(g, rhs, heap, k1, k2, pos, size):  # type: ignore[no-untyped-def]  # pragma: no cover
    """Give every open cell this order's ``k2`` and restore the heap (a state of order 1).

    The first components stay (a stale one is re-keyed when it comes up, as
    always); ``k2`` is a function of the cell's current ``g`` and ``rhs``.
    """
    for at in range(size):
        k2[at] = _second(g[heap[at]], rhs[heap[at]])
    for at in range(size // 2 - 1, -1, -1):
        _sift_down(heap, k1, k2, pos, at, size)


@numba.njit(cache=True)
def update_cells(  # type: ignore[no-untyped-def]
    free, g, rhs, heap, k1, k2, pos, size, changed, goal, start, km, rows, cols, corner_cutting
):  # pragma: no cover
    """Recompute ``rhs`` of every cell whose moves changed with the ``changed`` cells.

    Each cell once, in flat order: the 3 x 3 blocks of neighbouring changed
    cells overlap (a wall seen along its length shares two thirds of each
    block), and ``rhs`` only reads ``g``, which does not change here, so one
    recomputation per cell gives the same values.
    """
    si, sj = start // cols, start % cols
    block = np.empty(9 * len(changed), dtype=np.int64)
    count = 0
    for c in range(len(changed)):
        ci = changed[c] // cols
        cj = changed[c] % cols
        for i in range(max(0, ci - 1), min(rows, ci + 2)):
            for j in range(max(0, cj - 1), min(cols, cj + 2)):
                block[count] = i * cols + j
                count += 1
    block = np.sort(block[:count])
    last = -1
    for k in range(count):
        u = block[k]
        if u == last:
            continue
        last = u
        i, j = u // cols, u % cols
        if u != goal:
            rhs[u] = _best_rhs(free, g, rows, cols, corner_cutting, u, i, j)
        size = _update_vertex(g, rhs, heap, k1, k2, pos, size, u, i, j, si, sj, km)
    return size


@numba.njit(cache=True)
def compute(  # type: ignore[no-untyped-def]
    free, g, rhs, heap, k1, k2, pos, size, goal, start, km, rows, cols, corner_cutting, work
):  # pragma: no cover
    """ComputeShortestPath (optimized version). Returns ``(heap size, expansions, done)``.

    At most ``work`` queue pops (expansions and re-keyed entries): ``done`` is
    False when it stopped there, with every value and the queue consistent, so
    calling it again continues the same search (the caller checks its clock
    between the chunks).

    A neighbour is re-keyed only when its ``rhs`` changed: one whose values
    did not change keeps its place (an open cell's key from an earlier ``km``
    is a lower bound of its key now, and is re-keyed when it comes up, as
    the paper's optimized version does for every key).
    """
    si, sj = start // cols, start % cols
    expanded = 0
    pops = 0
    while size > 0:
        if pops >= work:
            return size, expanded, False
        pops += 1
        s1 = min(g[start], rhs[start]) + km  # h(start, start) = 0
        s2 = _second(g[start], rhs[start])
        top = heap[0]
        if not (_less(k1[0], k2[0], s1, s2) or rhs[start] > g[start] + TIE):
            break
        ti, tj = top // cols, top % cols
        old1, old2 = k1[0], k2[0]
        u_low = min(g[top], rhs[top])
        new1 = u_low + _octile_ij(si, sj, ti, tj) + km
        new2 = _second(g[top], rhs[top])
        if _less(old1, old2, new1, new2):
            size = _heap_set(heap, k1, k2, pos, size, top, new1, new2)
            continue
        expanded += 1
        if g[top] > rhs[top]:
            g[top] = rhs[top]
            size = _heap_remove(heap, k1, k2, pos, size, top)
            for m in range(8):
                c = _cost(free, rows, cols, corner_cutting, top, ti, tj, m)
                if c < np.inf:
                    s = top + DI[m] * cols + DJ[m]
                    if s != goal and c + g[top] < rhs[s] - TIE:  # a better cost, not an ulp
                        rhs[s] = c + g[top]
                        size = _update_vertex(
                            g, rhs, heap, k1, k2, pos, size, s, ti + DI[m], tj + DJ[m], si, sj, km
                        )
        else:
            g_old = g[top]
            g[top] = np.inf
            for m in range(9):
                if m == 8:
                    s, i, j = top, ti, tj
                    c = 0.0
                else:
                    c = _cost(free, rows, cols, corner_cutting, top, ti, tj, m)
                    if c == np.inf:
                        continue
                    s, i, j = top + DI[m] * cols + DJ[m], ti + DI[m], tj + DJ[m]
                if m == 8 or abs(rhs[s] - (c + g_old)) <= TIE:
                    if s != goal:
                        rhs[s] = _best_rhs(free, g, rows, cols, corner_cutting, s, i, j)
                    size = _update_vertex(g, rhs, heap, k1, k2, pos, size, s, i, j, si, sj, km)
    return size, expanded, True


@numba.njit(cache=True)
def extract_path(free, g, rhs, start, goal, rows, cols, corner_cutting, limit):  # type: ignore[no-untyped-def]  # pragma: no cover
    """Cells from ``start`` to ``goal`` by the first move minimising ``c + g`` (empty: none).

    At most ``limit`` cells: a prefix that stops short of the goal when the
    path is longer (extracting again from its last cell continues it exactly).

    Ties (within ``TIE`` of the smallest ``c + g``, far below the gap between
    two different lattice costs) go to the first move in the fixed order, so
    the path is a function of the known map alone.
    """
    out = np.empty(min(rows * cols, limit, 1024), dtype=np.int64)  # grown by doubling: a path is
    if rhs[start] == np.inf:  # far shorter than the map, and a map-sized buffer per replan
        return out[:0]  # costs more than the search
    out[0] = start
    count = 1
    here = start
    hi, hj = start // cols, start % cols
    value = np.empty(8)  # c + g of each move from here
    while here != goal and count < rows * cols:
        if count == limit:
            return out[:count]
        if count == out.size:
            grown = np.empty(min(rows * cols, 2 * out.size), dtype=np.int64)
            grown[:count] = out
            out = grown
        best = np.inf
        for m in range(8):
            value[m] = _cost(free, rows, cols, corner_cutting, here, hi, hj, m)
            if value[m] < np.inf:
                value[m] += g[here + DI[m] * cols + DJ[m]]
                best = min(best, value[m])
        if best == np.inf:
            return out[:0]
        for m in range(8):
            if value[m] <= best + TIE:
                here += DI[m] * cols + DJ[m]
                hi += DI[m]
                hj += DJ[m]
                break
        out[count] = here
        count += 1
    if here != goal:
        return out[:0]
    return out[:count]


@numba.njit(cache=True)
def repair(  # type: ignore[no-untyped-def]
    free, g, rhs, heap, k1, k2, pos, size, changed, goal, start, km, rows, cols, corner_cutting,
    work, limit,
):  # pragma: no cover - jitted  # fmt: skip
    """One repair in one call: ``(size, expansions, done, cells)``.

    :func:`update_cells`, :func:`compute` (at most ``work`` pops) and, when it
    is done, :func:`extract_path` (``limit`` cells).
    """
    if len(changed):
        size = update_cells(
            free, g, rhs, heap, k1, k2, pos, size, changed, goal, start, km, rows, cols,
            corner_cutting,
        )  # fmt: skip
    size, expanded, done = compute(
        free, g, rhs, heap, k1, k2, pos, size, goal, start, km, rows, cols, corner_cutting, work
    )
    if not done:
        return size, expanded, False, np.empty(0, dtype=np.int64)
    cells = extract_path(free, g, rhs, start, goal, rows, cols, corner_cutting, limit)
    return size, expanded, True, cells
