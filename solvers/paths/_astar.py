"""Compiled A* on a (slices x rows x cols) lattice (numba).

Nodes are ``k * rows * cols + i * cols + j``: slice ``k`` (a heading of a
turning robot, else the only one), row ``i``, column ``j``. Moves: the 4 or 8
planar neighbours within a slice (cost 1 or sqrt 2 in cells), and for more
than one slice the two neighbouring slices at the same cell (cost
``turn_cost``, slices wrap around); per-cell ``weights`` multiply a planar
move's cost by the mean weight of its two cells. Without corner cutting a diagonal move needs
both side cells free. Several source nodes (each with a start cost) and
target nodes (each with an exit cost to a virtual goal node) let a start or
goal off the lattice join it by the best of its nearby cells. The heuristic
is the octile distance in the plane to the first target less ``slack`` (the
largest octile distance from it to another target), clipped at 0: it never
overestimates (turns cost >= 0) and is consistent, so the first time the
virtual goal leaves the heap its cost is optimal.

Speed: the allowed planar moves of every node are precomputed as a bit mask
(bounds, free target and the corner rule, vectorized in numpy). The heap, its
tie-breaking key and the work arrays are shared with jump point search in
:mod:`solvers.paths._search_kernel`; :class:`Lattice` picks the kernel.
"""

from __future__ import annotations

import threading
from collections import OrderedDict
from collections.abc import Iterator, Sequence
from contextlib import contextmanager

import numpy as np
from numpy.typing import NDArray

from solvers._numba import numba
from solvers.paths._cell_kernel import warm_up as warm_up_cells
from solvers.paths._jps import jps_search, straight_tables
from solvers.paths._search_kernel import (
    SQRT2,
    TIE_WEIGHT,
    Workspace,
    _exit,
    _finish,
    _next_open,
    _octile,
    _relax,
    _seed,
)

__all__ = [
    "TIE_WEIGHT",
    "Lattice",
    "Workspace",
    "astar",
    "move_mask",
    "prepared_lattice",
    "warm_up",
]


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
    weight: np.ndarray,
    h_scale: float,
) -> tuple[np.ndarray, int, float]:  # pragma: no cover - jitted
    plane = rows * cols
    weighted = len(weight) > 0  # per-cell costs (rows * cols), else every cell costs 1
    virtual = slices * plane  # the goal: reached from a target node at its target cost
    offsets = np.array([-cols, cols, -1, 1, -cols - 1, -cols + 1, cols - 1, cols + 1])
    di = np.array([-1, 1, 0, 0, -1, -1, 1, 1])
    dj = np.array([0, 0, -1, 1, -1, 1, -1, 1])
    cost = np.array([1.0, 1.0, 1.0, 1.0, SQRT2, SQRT2, SQRT2, SQRT2])
    h_of = np.empty(len(sources))
    for s in range(len(sources)):
        rem = sources[s] % plane
        h_of[s] = h_scale * _octile(rem // cols - gi, rem % cols - gj, slack)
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
                step = cost[m]
                if weighted:
                    step *= 0.5 * (weight[rem] + weight[rem + offsets[m]])
                ng = g[node] + step
                h = h_scale * _octile(i + di[m] - gi, j + dj[m] - gj, slack)
                keys, nodes, size = _relax(
                    g, parent, seen, generation, node, nxt, ng, h, keys, nodes, size
                )
            bits >>= 1
            m += 1
        if slices > 1:
            h_here = h_scale * _octile(i - gi, j - gj, slack)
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


Node = tuple[int, int, int]
"""``(slice, row, col)``."""


class Lattice:
    """A prepared search lattice: free cells, move rules, and reusable work arrays.

    ``free`` has shape ``(slices, rows, cols)``; ``weights`` (``(rows, cols)``,
    finite, > 0; default uniform 1) are per-cell cost multipliers: a planar move
    from cell ``a`` to ``b`` costs its length times ``(w[a] + w[b]) / 2`` and the
    heuristic is the octile distance times ``min(w)`` (admissible and consistent).
    With one slice, 8-connected moves, no corner cutting and uniform costs,
    :meth:`search` runs jump point search
    (:mod:`solvers.paths._jps`); otherwise A* over the precomputed move mask
    (:func:`move_mask`, or ``moves`` when the caller allows fewer moves than
    the free cells would: a move bit is then set only for a move known clear).
    Both are optimal and return every cell of the path.
    """

    def __init__(
        self,
        free: NDArray[np.bool_],
        *,
        diagonal: bool = True,
        corner_cutting: bool = False,
        jump_points: bool | None = None,
        moves: NDArray[np.uint8] | None = None,
        weights: NDArray[np.float64] | None = None,
    ) -> None:
        slices, rows, cols = free.shape
        if (slices * rows * cols) >= 2**31 - 2:
            raise ValueError("lattice too large for 32-bit node indices")
        self.shape = (int(slices), int(rows), int(cols))
        self.weight = np.empty(0)
        self.h_scale = 1.0
        if weights is not None:
            weights = np.asarray(weights, dtype=float)
            if weights.shape != (rows, cols) or not np.all(np.isfinite(weights)):
                raise ValueError(f"weights must be finite, of shape {(rows, cols)}")
            if not weights.size or weights.min() <= 0.0:
                raise ValueError("weights must be > 0")
            self.weight = np.ascontiguousarray(weights.reshape(-1))
            # octile distance x the cheapest cell, admissible and consistent; scaled by
            # (1 - 2^-29) so the heap's tie-break (1 + 2^-30) keeps the key below g + h:
            # the total found is the optimum (no slack from tie-breaking, as there is no
            # gap between real-valued costs for it to hide in)
            self.h_scale = float(weights.min()) * (1.0 - 2.0**-29)
        uniform = weights is None
        if jump_points is None:
            jump_points = (
                slices == 1 and diagonal and not corner_cutting and moves is None and uniform
            )
        if jump_points and not (slices == 1 and diagonal and not corner_cutting and uniform):
            raise ValueError(
                "jump point search needs one slice, 8 moves, no corner cutting and uniform costs"
            )
        self.jump_points = jump_points
        if jump_points:
            self.padded = np.zeros((rows + 2, cols + 2), dtype=np.uint8)
            self.padded[1:-1, 1:-1] = free[0]
            self.tables = straight_tables(self.padded)
            self.work = Workspace(self.padded.size + 1)
        else:
            self.flat_free = np.ascontiguousarray(free.reshape(-1), dtype=np.uint8)
            mask = move_mask(free, diagonal, corner_cutting) if moves is None else moves
            self.flat_mask = np.ascontiguousarray(mask.reshape(-1), dtype=np.uint8)
            self.work = Workspace(self.flat_free.size + 1)

    def search(
        self,
        sources: Sequence[tuple[Node, float]],
        targets: Sequence[tuple[Node, float]],
        turn_cost: float = 1.0,
    ) -> tuple[NDArray[np.int64], int, float]:
        """Cheapest path from any source (at its cost) to any target (paying its cost).

        Costs are in cells (times the cell weights, if any). The heuristic aims
        at the first target, less the farthest other target (octile distance,
        times the smallest weight), so it stays admissible.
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
            self.weight, self.h_scale,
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
    weights: NDArray[np.float64] | None = None,
) -> tuple[NDArray[np.int64], int, float]:
    """One search on a fresh :class:`Lattice` (see :meth:`Lattice.search`)."""
    lattice = Lattice(
        free,
        diagonal=diagonal,
        corner_cutting=corner_cutting,
        jump_points=jump_points,
        weights=weights,
    )
    return lattice.search(sources, targets, turn_cost)


#: Most lattice nodes the prepared lattices kept by :func:`prepared_lattice` hold in all.
PREPARED_NODES = 2_000_000
_PREPARED: OrderedDict[tuple[object, ...], tuple[threading.Lock, Lattice]] = OrderedDict()
_PREPARED_LOCK = threading.Lock()


@contextmanager
def prepared_lattice(
    free: NDArray[np.bool_], *, diagonal: bool = True, corner_cutting: bool = False
) -> Iterator[Lattice]:
    """A :class:`Lattice` for ``free``, prepared once and reused while its map comes back.

    Preparing a lattice (jump tables, move masks, work arrays) costs more than
    many searches on it; like a peer's prepared graph it is kept (least
    recently used first out, at most :data:`PREPARED_NODES` nodes in all; a
    larger map is never kept),
    keyed by the free cells themselves and the move rules, so a later request
    on the same map, from any world, searches at once. The work arrays are not
    thread-safe: a lattice in use by another thread is not shared, a private
    one is built instead.
    """
    free = np.ascontiguousarray(free, dtype=bool)
    if free.size > PREPARED_NODES:
        yield Lattice(free, diagonal=diagonal, corner_cutting=corner_cutting)
        return
    key = (free.shape, np.packbits(free).tobytes(), bool(diagonal), bool(corner_cutting))
    with _PREPARED_LOCK:
        entry = _PREPARED.get(key)
        if entry is not None:
            _PREPARED.move_to_end(key)
    if entry is None:
        entry = (threading.Lock(), Lattice(free, diagonal=diagonal, corner_cutting=corner_cutting))
        with _PREPARED_LOCK:
            entry = _PREPARED.setdefault(key, entry)
            total = sum(lattice.work.g.size for _, lattice in _PREPARED.values())
            while total > PREPARED_NODES:
                _, (_, dropped) = _PREPARED.popitem(last=False)
                total -= dropped.work.g.size
    lock, lattice = entry
    if not lock.acquire(blocking=False):
        yield Lattice(free, diagonal=diagonal, corner_cutting=corner_cutting)
        return
    try:
        yield lattice
    finally:
        lock.release()


_WARM = threading.Event()


def warm_up() -> None:
    """Compile (or load from numba's cache) both search kernels once per process.

    The certificate's kernel over occupancy cells (:mod:`solvers.paths._cell_kernel`)
    is compiled here too.

    A cold compile takes several seconds; the dispatcher calls this before a
    request's time budget starts, and the service calls it in a background
    thread at start-up, so no request is charged for it.
    """
    if _WARM.is_set():
        return
    warm_up_cells()  # the certificate's loop over occupancy cells
    free = np.ones((2, 3, 3), dtype=bool)
    Lattice(free[:1]).search([((0, 0, 0), 0.0)], [((0, 2, 2), 0.0)])
    Lattice(free, jump_points=False).search([((0, 0, 0), 0.0)], [((1, 2, 2), 0.0)])
    weights = np.ones((3, 3))
    Lattice(free[:1], weights=weights).search([((0, 0, 0), 0.0)], [((0, 2, 2), 0.0)])
    _WARM.set()
