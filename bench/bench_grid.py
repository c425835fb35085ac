"""Grid path planning on the Moving AI maps: ours against tcod, scipy and pyastar2d.

For every 512 x 512 map in ``../shared/data/movingai`` (and arena2 for
agreement): the median query time of

* ours: the compiled search (``solvers.paths._astar.Lattice``: jump point
  search here, exact octile costs) on the map's prepared lattice, and the whole
  ``plan_path`` call (lattice, search, path and certificate);
* tcod ``CustomGraph`` with 8 edges, diagonal edges conditioned on both side
  cells being free (no corner cutting), integer costs 10000 / 14142 and the
  matching octile heuristic, one ``Pathfinder`` per query;
* scipy ``csgraph.dijkstra`` on the same no-corner-cutting graph (single source);
* pyastar2d (corner cutting allowed: a speed reference, not an exact peer).

Agreement: the share of scenarios whose path length equals the ``.scen``
optimal length (relative 1e-6); ours on every scenario of every file (a
sample in quick mode), the peers on the timed sample. Peers are imported here
only, so the tests never need them (``pip install -e .[bench]``).
"""

from __future__ import annotations

import math
import statistics
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from solvers.paths import PathProblem, Robot, World, occupancy_from_rows, plan_path
from solvers.paths._astar import Lattice, astar

DATA = Path(__file__).resolve().parents[1].parent / "shared" / "data" / "movingai"
MAPS_512 = ["maze512-1-0.map", "random512-10-0.map", "8room_000.map", "Berlin_0_512.map"]
SQRT2 = math.sqrt(2.0)


def _load(name: str) -> tuple[list[str], list[tuple[int, int, int, int, float]]]:
    lines = (DATA / name).read_bytes().decode("ascii").split("\n")
    height = int(lines[1].split()[1])
    rows = lines[4 : 4 + height]
    scen = []
    for line in (DATA / f"{name}.scen").read_text().splitlines()[1:]:
        f = line.split("\t")
        if len(f) >= 9:
            scen.append((int(f[4]), int(f[5]), int(f[6]), int(f[7]), float(f[8])))
    return rows, scen


def _length(cells: NDArray[np.int64]) -> float:
    """Octile length of a cell sequence ``(row, col)``."""
    if len(cells) < 2:
        return 0.0
    steps = np.abs(np.diff(cells, axis=0))
    diagonal = (steps[:, 0] == 1) & (steps[:, 1] == 1)
    return float(np.sum(np.where(diagonal, SQRT2, 1.0)))


def _match(length: float, optimal: float) -> bool:
    return abs(length - optimal) <= 1e-6 * max(1.0, optimal)


def _side_free(free: NDArray[np.bool_], di: int, dj: int) -> NDArray[np.bool_]:
    """Cells whose two side cells of the diagonal step (di, dj) are both free."""
    rows, cols = free.shape
    out = np.zeros_like(free)
    i0, i1 = max(0, -di), rows - max(0, di)
    j0, j1 = max(0, -dj), cols - max(0, dj)
    out[i0:i1, j0:j1] = free[i0 + di : i1 + di, j0:j1] & free[i0:i1, j0 + dj : j1 + dj]
    return out


def _tcod_query(free: NDArray[np.bool_]) -> Callable[[tuple[int, int], tuple[int, int]], float]:
    import tcod.path

    cost = free.astype(np.int32)
    graph = tcod.path.CustomGraph(free.shape)
    for di, dj in ((0, 1), (0, -1), (1, 0), (-1, 0)):
        graph.add_edge((di, dj), 10000, cost=cost)
    for di in (-1, 1):
        for dj in (-1, 1):
            graph.add_edge((di, dj), 14142, cost=cost, condition=_side_free(free, di, dj))
    graph.set_heuristic(cardinal=10000, diagonal=14142)

    def query(start: tuple[int, int], goal: tuple[int, int]) -> float:
        finder = tcod.path.Pathfinder(graph)
        finder.add_root(start)
        path = finder.path_to(goal)
        if len(path) == 0 or tuple(path[-1]) != goal:
            return math.inf
        return _length(np.asarray(path))

    return query


def _scipy_query(free: NDArray[np.bool_]) -> Callable[[tuple[int, int], tuple[int, int]], float]:
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import dijkstra

    rows, cols = free.shape
    index = np.arange(rows * cols).reshape(rows, cols)
    heads, tails, weights = [], [], []
    for di in (-1, 0, 1):
        for dj in (-1, 0, 1):
            if di == 0 and dj == 0:
                continue
            ok = np.zeros_like(free)
            i0, i1 = max(0, -di), rows - max(0, di)
            j0, j1 = max(0, -dj), cols - max(0, dj)
            ok[i0:i1, j0:j1] = free[i0:i1, j0:j1] & free[i0 + di : i1 + di, j0 + dj : j1 + dj]
            if di and dj:
                ok &= _side_free(free, di, dj)
            src = index[ok]
            heads.append(src)
            tails.append(src + di * cols + dj)
            weights.append(np.full(src.size, SQRT2 if di and dj else 1.0))
    graph = coo_matrix(
        (np.concatenate(weights), (np.concatenate(heads), np.concatenate(tails))),
        shape=(rows * cols, rows * cols),
    ).tocsr()

    def query(start: tuple[int, int], goal: tuple[int, int]) -> float:
        dist = dijkstra(graph, indices=index[start])
        return float(dist[index[goal]])

    return query


def _pyastar_query(free: NDArray[np.bool_]) -> Callable[[tuple[int, int], tuple[int, int]], float]:
    import pyastar2d

    weights = np.where(free, 1.0, np.inf).astype(np.float32)

    def query(start: tuple[int, int], goal: tuple[int, int]) -> float:
        path = pyastar2d.astar_path(weights, start, goal, allow_diagonal=True)
        return math.inf if path is None else _length(np.asarray(path))

    return query


def _ours_query(free: NDArray[np.bool_]) -> Callable[[tuple[int, int], tuple[int, int]], float]:
    lattice = Lattice(free[None])  # prepared once per map, like tcod's graph

    def query(start: tuple[int, int], goal: tuple[int, int]) -> float:
        nodes, _, _ = lattice.search([((0, *start), 0.0)], [((0, *goal), 0.0)])
        return _length(nodes[:, 1:]) if len(nodes) else math.inf

    return query


def _ours_full(world: World) -> Callable[[tuple[int, int], tuple[int, int]], float]:
    def query(start: tuple[int, int], goal: tuple[int, int]) -> float:
        s = np.array([start[1] + 0.5, start[0] + 0.5])
        g = np.array([goal[1] + 0.5, goal[0] + 0.5])
        return plan_path(PathProblem("grid", world, Robot("point"), s, g)).length

    return query


def _timed(
    query: Callable[[tuple[int, int], tuple[int, int]], float],
    sample: list[tuple[int, int, int, int, float]],
) -> tuple[float, int]:
    """Median time [ms] and number of scenarios whose length matched."""
    times, matched = [], 0
    for sx, sy, gx, gy, optimal in sample:
        t = time.perf_counter()
        length = query((sy, sx), (gy, gx))
        times.append(time.perf_counter() - t)
        matched += _match(length, optimal)
    return 1000.0 * statistics.median(times), matched


def _peer(
    make: Callable[[NDArray[np.bool_]], Callable[[tuple[int, int], tuple[int, int]], float]],
    free: NDArray[np.bool_],
    sample: list[tuple[int, int, int, int, float]],
) -> tuple[float, int] | None:
    try:
        query = make(free)
    except ImportError:
        return None
    return _timed(query, sample)


def main(quick: bool) -> str:
    """Run the benchmark; return the Markdown table."""
    if not DATA.is_dir():
        return f"(skipped: {DATA} is absent)"
    timed_per_map = 25 if quick else 100
    agree_per_map = 300 if quick else None
    astar(np.ones((1, 2, 2), bool), [((0, 0, 0), 0.0)], [((0, 1, 1), 0.0)])  # compile / load
    lines = [
        "| map | timed | ours A* [ms] | ours plan_path [ms] | tcod CustomGraph [ms] "
        "| scipy dijkstra [ms] | pyastar2d [ms] | tcod / ours A* | ours agreement "
        "| tcod agreement | pyastar2d agreement |",
        "| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |",
    ]
    for name in [*MAPS_512, "arena2.map"]:
        rows, scen = _load(name)
        grid = occupancy_from_rows(rows, 1.0, (0.0, 0.0), 4_000_000)
        free = ~grid.blocked
        world = World.build(grid.bounds, grid.obstacles(), grid)
        step = max(1, len(scen) // timed_per_map)
        sample = scen[::step][:timed_per_map]
        agree = scen if agree_per_map is None else scen[:: max(1, len(scen) // agree_per_map)]
        ours_ms, _ = _timed(_ours_query(free), sample)
        full_ms, _ = _timed(_ours_full(world), sample[: max(5, len(sample) // 4)])
        _, ours_ok = _timed(_ours_query(free), agree)
        tcod = _peer(_tcod_query, free, sample)
        scipy_ = _peer(_scipy_query, free, sample[: max(5, len(sample) // 4)])
        pyastar = _peer(_pyastar_query, free, sample)

        def cell(result: tuple[float, int] | None) -> str:
            return "n/a" if result is None else f"{result[0]:.2f}"

        def share(result: tuple[float, int] | None, n: int) -> str:
            return "n/a" if result is None else f"{result[1]}/{n}"

        ratio = "n/a" if tcod is None else f"{tcod[0] / ours_ms:.2f}x"
        lines.append(
            f"| {name} | {len(sample)} | {ours_ms:.2f} | {full_ms:.2f} | {cell(tcod)} "
            f"| {cell(scipy_)} | {cell(pyastar)} | {ratio} | {ours_ok}/{len(agree)} "
            f"| {share(tcod, len(sample))} | {share(pyastar, len(sample))} |"
        )
    lines.append("")
    lines.append(
        "Medians per query on this machine (noisy, shared); plan_path and scipy on a quarter "
        "of the timed sample. Agreement: length equal to the .scen optimum (rel 1e-6)."
    )
    return "\n".join(lines)
