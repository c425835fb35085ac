"""Compiled MPGAA* (Hernandez, Baier and Asin 2014: Multipath Generalized Adaptive A*).

A forward A* from the robot to the goal that keeps two things between
searches: a heuristic ``h[s]`` of the cost [cells] from ``s`` to the goal, and
``nxt[s]``, the cell after ``s`` on a path found earlier (-1: none).

* **Adaptive heuristic.** After a search that ends at ``s`` with ``f* = g(s) +
  h(s)``, every expanded cell ``u`` gets ``h[u] = f* - g(u)``: its distance
  to the goal through the path found is at least that, because the search
  expanded ``u`` before any cell with a larger ``f``. The heuristic starts as
  the octile distance and only grows; it stays consistent (``h[u] <= c(u, v)
  + h[v]`` for every move) and so admissible. Blocking cells raises costs and
  keeps it consistent; freeing cells lowers costs, and the consistency is
  re-established by a Dijkstra pass that lowers ``h`` from the freed moves
  outward (:func:`lower`, the procedure of Generalized Adaptive A*).
* **Path reuse.** A search stops at the first popped cell ``s`` from which the
  stored pointers lead to the goal over moves that are still allowed, with
  ``h`` exact along them (``h[t] == c(t, nxt[t]) + h[nxt[t]]`` at every step):
  then ``h(s)`` is the cost of a real path, ``f(s) = g(s) + h(s)`` is that of a
  real path through ``s``, and since no open cell has a smaller ``f`` under an
  admissible heuristic, it is optimal. The path is the search's parents up to
  ``s`` and the stored pointers from there (:func:`search` writes the
  parents' pointers).
* **Free octile lines** (our addition). A popped cell whose ``h`` is still the
  octile distance and from which one of two octile lines (diagonal moves
  first, or straight moves first) is free on the known lattice ends the
  search the same way: that line is a real path of cost ``h(s)``. Under the
  freespace assumption (unknown cells free) it often is, and the search then
  stops where its detour around a newly seen obstacle has cleared it, rather
  than where it meets an earlier path.

A chain that fails is marked for the rest of the search (``bad[t] ==
counter``), so each cell's chain is walked once per search. The open list is
the indexed heap of :mod:`._dstar` (ties in ``f`` to the larger ``g``, as A*
breaks them); values within ``TIE`` are equal, as there.
"""

from __future__ import annotations

import numpy as np

from solvers._numba import numba
from solvers.navigation._dstar import (
    DI,
    DJ,
    SQRT2,
    TIE,
    _cost,
    _heap_remove,
    _heap_set,
    _octile,
)

__all__ = ["extract", "lower", "search"]


@numba.njit(cache=True, inline="always")
def _hop(free, cols, corner_cutting, t, n):  # type: ignore[no-untyped-def]  # pragma: no cover
    """Cost of the move from ``t`` to its neighbour ``n`` on the lattice (inf: not allowed).

    Stored pointers and lines only join neighbours, so the offset ``n - t`` is
    one of the eight moves and no division is needed (a chain is walked at
    every search: this is its inner loop). Below 3 columns two moves share an
    offset, and the move is found from the coordinates.
    """
    if cols < 3:
        di, dj = n // cols - t // cols, n % cols - t % cols
        for m in range(8):
            if DI[m] == di and DJ[m] == dj:
                rows = len(free) // cols
                return _cost(free, rows, cols, corner_cutting, t, t // cols, t % cols, m)
        return np.inf
    if not free[t] or not free[n]:
        return np.inf
    d = n - t
    if d == 1 or d == -1 or d == cols or d == -cols:
        return 1.0
    dv = cols if d > 0 else -cols
    if not corner_cutting and not (free[t + dv] and free[t + d - dv]):
        return np.inf
    return SQRT2


@numba.njit(cache=True)
def _reusable(free, h, nxt, bad, counter, s, goal, cols, corner_cutting):  # type: ignore[no-untyped-def]  # pragma: no cover
    """Whether the stored pointers lead from ``s`` to the goal, allowed and with ``h`` exact.

    A failed walk marks every cell it passed as failed for this search.
    """
    t = s
    ok = True
    while t != goal:
        if bad[t] == counter:
            ok = False
            break
        n = nxt[t]
        if n < 0:
            ok = False
            break
        c = _hop(free, cols, corner_cutting, t, n)
        if c == np.inf or abs(h[t] - (h[n] + c)) > TIE:
            ok = False
            break
        t = n
    if ok:
        return True
    stop = t
    t = s
    while t != stop:
        bad[t] = counter
        t = nxt[t]
    bad[stop] = counter
    return False


@numba.njit(cache=True)
def _line_free(free, h, nxt, bad, counter, s, goal, cols, corner_cutting, diagonal_first):  # type: ignore[no-untyped-def]  # pragma: no cover
    """Whether an octile line from ``s`` is free to the goal on the lattice.

    ``diagonal_first``: diagonal moves while both coordinates differ, then
    straight; else straight along the longer difference until both are
    equal, then diagonal. Free, its cost is the octile distance, so ``h[s]``
    (never below that, and admissible) equals it and ``s`` is as good as a
    cell with an intact stored path: under the freespace assumption this is
    common (unknown cells count as free). Either line is suffix-closed (a cell
    on it has the rest of it as its own line), so a failed walk marks every
    cell it passed; a free one is stored as the cells' pointers.
    """
    if abs(h[s] - _octile(s, goal, cols)) > TIE:
        return False
    di = goal // cols - s // cols
    dj = goal % cols - s % cols
    si = (di > 0) - (di < 0)
    sj = (dj > 0) - (dj < 0)
    diagonal = si * cols + sj
    straight = si * cols if abs(di) > abs(dj) else sj
    n_diagonal = min(abs(di), abs(dj))
    n_straight = max(abs(di), abs(dj)) - n_diagonal
    first, n_first, second = diagonal, n_diagonal, straight
    if not diagonal_first:
        first, n_first, second = straight, n_straight, diagonal
    t = s
    ok = True
    k = 0
    while t != goal:
        if bad[t] == counter:
            ok = False
            break
        n = t + (first if k < n_first else second)
        if _hop(free, cols, corner_cutting, t, n) == np.inf:
            ok = False
            break
        t = n
        k += 1
    stop = t
    t = s
    k = 0
    while t != stop:
        n = t + (first if k < n_first else second)
        if ok:
            nxt[t] = n
        else:
            bad[t] = counter
        t = n
        k += 1
    if not ok:
        bad[stop] = counter
    return ok


@numba.njit(cache=True)
def search(  # type: ignore[no-untyped-def]
    free, h, nxt, g, seen, closed, parent, heap, k1, k2, pos, bad, bad_line, bad_bend, order,
    counter, size, n_closed, start, goal, rows, cols, corner_cutting, work,
):  # pragma: no cover - jitted  # fmt: skip
    """One search (or its continuation): ``(size, n_closed, pops, reached, done)``.

    ``size == -1`` starts search ``counter`` (a number no earlier search used)
    at ``start``. At most ``work`` pops: ``done`` is False when it stopped
    there, and calling again with the returned ``size`` and ``n_closed``
    continues it. ``reached`` is the cell whose stored path or free octile
    line was taken (the goal, at worst), -1 when the known map has no path. When done, the
    heuristic of every expanded cell is updated, the pointers along the new
    path are written and the open list is emptied.
    """
    if size < 0:
        size = 0
        n_closed = 0
        seen[start] = counter
        g[start] = 0.0
        parent[start] = -1
        if free[start]:
            size = _heap_set(heap, k1, k2, pos, size, start, h[start], -0.0)
    pops = 0
    reached = -1
    while size > 0:
        if pops >= work:
            return size, n_closed, pops, -1, False
        s = heap[0]
        size = _heap_remove(heap, k1, k2, pos, size, s)
        pops += 1
        if (
            _reusable(free, h, nxt, bad, counter, s, goal, cols, corner_cutting)
            or _line_free(free, h, nxt, bad_line, counter, s, goal, cols, corner_cutting, True)
            or _line_free(free, h, nxt, bad_bend, counter, s, goal, cols, corner_cutting, False)
        ):
            reached = s
            break
        closed[s] = counter
        order[n_closed] = s
        n_closed += 1
        si, sj = s // cols, s % cols
        for m in range(8):
            c = _cost(free, rows, cols, corner_cutting, s, si, sj, m)
            if c == np.inf:
                continue
            v = s + DI[m] * cols + DJ[m]
            if closed[v] == counter:
                continue
            if seen[v] != counter:
                seen[v] = counter
                g[v] = np.inf
            ng = g[s] + c
            if ng < g[v] - TIE:
                g[v] = ng
                parent[v] = s
                size = _heap_set(heap, k1, k2, pos, size, v, ng + h[v], -ng)
    for at in range(size):
        pos[heap[at]] = -1
    if reached >= 0:
        best = g[reached] + h[reached]
        for k in range(n_closed):
            u = order[k]
            h[u] = best - g[u]
        t = reached
        while t != start:
            p = parent[t]
            nxt[p] = t
            t = p
    return 0, n_closed, pops, reached, True


@numba.njit(cache=True)
def lower(free, h, nxt, heap, k1, k2, pos, changed, goal, rows, cols, corner_cutting):  # type: ignore[no-untyped-def]  # pragma: no cover
    """Re-establish ``h[u] <= c(u, v) + h[v]`` after the ``changed`` cells were freed.

    Every move whose cost can have dropped has both ends in the 3 x 3 block of
    a freed cell (a diagonal's corner rule included). Those blocks' free cells
    seed a Dijkstra pass, smallest ``h`` first: each popped cell lowers every
    neighbour that a move to it now makes cheaper, and a lowered cell is
    queued in its turn and points to the neighbour it now rests on. Returns
    the number of times a cell was lowered.
    """
    size = 0
    for c in range(len(changed)):
        x = changed[c]
        if not free[x]:
            continue
        ci, cj = x // cols, x % cols
        for i in range(max(0, ci - 1), min(rows, ci + 2)):
            for j in range(max(0, cj - 1), min(cols, cj + 2)):
                v = i * cols + j
                if free[v] and pos[v] < 0:
                    size = _heap_set(heap, k1, k2, pos, size, v, h[v], 0.0)
    lowered = 0
    while size > 0:
        v = heap[0]
        size = _heap_remove(heap, k1, k2, pos, size, v)
        vi, vj = v // cols, v % cols
        for m in range(8):
            step = _cost(free, rows, cols, corner_cutting, v, vi, vj, m)
            if step == np.inf:
                continue
            u = v + DI[m] * cols + DJ[m]  # moves are symmetric: u -> v costs the same
            if u != goal and h[u] > step + h[v] + TIE:
                h[u] = step + h[v]
                nxt[u] = v
                lowered += 1
                size = _heap_set(heap, k1, k2, pos, size, u, h[u], 0.0)
    return lowered


@numba.njit(cache=True)
def extract(nxt, start, goal, limit):  # type: ignore[no-untyped-def]  # pragma: no cover - jitted
    """Cells from ``start`` along the pointers, at most ``limit`` (a prefix short of the goal)."""
    out = np.empty(min(limit, 1024), dtype=np.int64)
    out[0] = start
    count = 1
    here = start
    while here != goal and count < limit:
        here = nxt[here]
        if here < 0:
            return out[:0]
        if count == out.size:
            grown = np.empty(min(limit, 2 * out.size), dtype=np.int64)
            grown[:count] = out
            out = grown
        out[count] = here
        count += 1
    return out[:count]
