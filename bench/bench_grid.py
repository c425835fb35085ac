"""Grid path planning on the Moving AI maps: ours against tcod, scipy and pyastar2d.

For every 512 x 512 map in ``../shared/data/movingai`` (and arena2 for
agreement): the median query time of

* ours: the compiled search (``solvers.paths.Lattice``: jump point
  search here, exact octile costs) on the map's prepared lattice, and the whole
  ``plan_path`` call (lattice, search, path and certificate);
* tcod ``CustomGraph`` with 8 edges, diagonal edges conditioned on both side
  cells being free (no corner cutting), integer costs 10000 / 14142 and the
  matching octile heuristic, one ``Pathfinder`` per query;
* scipy ``csgraph.dijkstra`` on the same no-corner-cutting graph (single source);
* pyastar2d (corner cutting allowed: a speed reference, not an exact peer).

Agreement: the share of scenarios whose path length equals the ``.scen``
optimal length (relative 1e-6). A ``.scen`` file lists its scenarios in
buckets of 10 of about equal optimal length (bucket ``b``: lengths in
``[4b, 4b + 4)``); ours is checked on one scenario of every bucket (the
``b % 10``-th of bucket ``b``, so every length the file has; every 4th bucket
in quick mode), the peers on the timed sample, from the timed calls' own
answers. The timed sample is spread evenly over the file; every peer runs on
the same timed scenarios, except scipy (a single-source search over the whole
map, its time nearly independent of the scenario): every 3rd of them. Peers
are imported here only, so the tests never need them (``pip install -e .[bench]``).
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from bench._report import target
from solvers.paths import (
    Lattice,
    PathProblem,
    Robot,
    World,
    grid_astar,
    occupancy_from_rows,
    plan_path,
)

DATA = Path(__file__).resolve().parents[1].parent / "shared" / "data" / "movingai"
MAPS_512 = ["maze512-1-0.map", "random512-10-0.map", "8room_000.map", "Berlin_0_512.map"]
SQRT2 = math.sqrt(2.0)
#: Peers timed on every ``n``-th timed scenario only (their time barely depends on it).
SPARSE = {"scipy": 3}

Query = Callable[[tuple[int, int], tuple[int, int]], float]
Scenario = tuple[int, int, int, int, float]


def _load(name: str) -> tuple[list[str], list[Scenario], list[int]]:
    """The map's rows, its scenarios ``(sx, sy, gx, gy, optimal)`` and each one's bucket."""
    lines = (DATA / name).read_bytes().decode("ascii").split("\n")
    height = int(lines[1].split()[1])
    rows = lines[4 : 4 + height]
    scen, buckets = [], []
    for line in (DATA / f"{name}.scen").read_text().splitlines()[1:]:
        f = line.split("\t")
        if len(f) >= 9:
            scen.append((int(f[4]), int(f[5]), int(f[6]), int(f[7]), float(f[8])))
            buckets.append(int(f[0]))
    return rows, scen, buckets


def _one_per_bucket(scen: list[Scenario], buckets: list[int], every: int) -> list[Scenario]:
    """One scenario of every ``every``-th bucket: the ``b % size``-th of bucket ``b``.

    The position turns with the bucket, so the sample is not always the first
    scenario of a bucket; every bucket (``every == 1``) covers every length
    range of the file.
    """
    members: dict[int, list[Scenario]] = {}
    for s, b in zip(scen, buckets, strict=True):
        members.setdefault(b, []).append(s)
    return [m[b % len(m)] for b, m in sorted(members.items()) if b % every == 0]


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


def _interleaved(
    queries: dict[str, Query], sample: list[Scenario], repeats: int
) -> dict[str, tuple[NDArray[np.float64], int]]:
    """Per peer: the best of ``repeats`` times [ms] of its scenarios, and how many matched.

    For each scenario the peers run back to back (``repeats`` rounds), so a
    burst of load on the shared machine hits all of them alike; the best of
    the rounds drops such bursts. A peer in :data:`SPARSE` runs on every n-th
    scenario only (its array holds those). The length of the first round's
    answer is the one checked against the optimum.
    """
    every = {name: SPARSE.get(name, 1) for name in queries}
    times = {name: [math.inf] * len(sample[:: every[name]]) for name in queries}
    matched = dict.fromkeys(queries, 0)
    for k, (sx, sy, gx, gy, optimal) in enumerate(sample):
        active = [(n, q) for n, q in queries.items() if k % every[n] == 0]
        for round_ in range(repeats):
            for name, query in active:
                t = time.perf_counter()
                length = query((sy, sx), (gy, gx))
                elapsed = 1000.0 * (time.perf_counter() - t)
                slot = k // every[name]
                times[name][slot] = min(times[name][slot], elapsed)
                if round_ == 0:
                    matched[name] += _match(length, optimal)
    return {name: (np.asarray(times[name]), matched[name]) for name in queries}


def _agreement(query: Query, scenarios: list[Scenario]) -> int:
    return sum(_match(query((sy, sx), (gy, gx)), opt) for sx, sy, gx, gy, opt in scenarios)


def _peers(free: NDArray[np.bool_], world: World, scipy_too: bool) -> dict[str, Query]:
    queries: dict[str, Query] = {"ours": _ours_query(free), "ours plan_path": _ours_full(world)}
    makers: list[tuple[str, Callable[[NDArray[np.bool_]], Query]]] = [
        ("tcod", _tcod_query),
        ("pyastar2d", _pyastar_query),
    ]
    if scipy_too:
        makers.append(("scipy", _scipy_query))
    for name, make in makers:
        try:
            queries[name] = make(free)
        except ImportError:
            continue
    return queries


def main(quick: bool) -> str:
    """Run the benchmark; return the Markdown table."""
    if not DATA.is_dir():
        return f"(skipped: {DATA} is absent)"
    timed_per_map = 20 if quick else 60
    repeats = 2 if quick else 3
    agree_every = 4 if quick else 1  # one scenario of every (4th) bucket
    grid_astar(np.ones((1, 2, 2), bool), [((0, 0, 0), 0.0)], [((0, 1, 1), 0.0)])  # compile / load
    lines = [
        "| map | timed | ours [ms] | ours plan_path [ms] | tcod CustomGraph [ms] "
        f"| scipy dijkstra [ms] (every {SPARSE['scipy']}rd timed) | pyastar2d [ms] "
        "| tcod / ours (median of ratios) | tcod / ours plan_path (median of ratios) "
        "| ours agreement (one per bucket) | ours plan_path agreement | tcod agreement "
        "| pyastar2d agreement |",
        "| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: "
        "| ---: |",
    ]
    exact = checked = 0
    for name in [*MAPS_512, "arena2.map"]:
        rows, scen, buckets = _load(name)
        grid = occupancy_from_rows(rows, 1.0, (0.0, 0.0), 4_000_000)
        free = ~grid.blocked
        world = World.build(grid.bounds, grid.obstacles(), grid)
        sample = scen[:: max(1, len(scen) // timed_per_map)][:timed_per_map]
        agree = _one_per_bucket(scen, buckets, agree_every)
        queries = _peers(free, world, scipy_too=True)
        results = _interleaved(queries, sample, repeats)
        ours_ok = _agreement(queries["ours"], agree)
        full_ok = results["ours plan_path"][1]
        exact += ours_ok + full_ok
        checked += len(agree) + len(sample)

        cell = {p: f"{float(np.median(r[0])):.2f}" for p, r in results.items()}
        share = {p: f"{r[1]}/{len(r[0])}" for p, r in results.items()}

        ratio = certified = "n/a"
        if "tcod" in results:
            search = float(np.median(results["tcod"][0] / results["ours"][0]))
            whole = float(np.median(results["tcod"][0] / results["ours plan_path"][0]))
            ratio, certified = f"{search:.2f}x", f"{whole:.2f}x"
            if name in MAPS_512:
                target(
                    "grid",
                    f"{name}: tcod CustomGraph / our search",
                    value=search,
                    limit=2.0,
                    unit="x",
                    better="higher",
                )
            target(
                "grid",
                f"{name}: tcod CustomGraph / plan_path with certificate",
                value=whole,
                limit=1.0,
                unit="x",
                better="higher",
            )
        lines.append(
            f"| {name} | {len(sample)} | {cell['ours']} | {cell['ours plan_path']} "
            f"| {cell.get('tcod', 'n/a')} | {cell.get('scipy', 'n/a')} "
            f"| {cell.get('pyastar2d', 'n/a')} | {ratio} | {certified} | {ours_ok}/{len(agree)} "
            f"| {full_ok}/{len(sample)} | {share.get('tcod', 'n/a')} "
            f"| {share.get('pyastar2d', 'n/a')} |"
        )
    target(
        "grid",
        "exact lengths: our search (one per bucket) and plan_path (timed), all maps",
        value=exact / checked,
        limit=1.0,
        unit="share",
        better="higher",
    )
    lines.append("")
    lines.append(
        f"Per scenario the peers run back to back, best of {repeats} rounds; the table gives "
        f"medians over the {timed_per_map} timed scenarios (spread evenly over each file; "
        f"scipy on every {SPARSE['scipy']}rd of them). 'ours': a query on the map's prepared "
        "lattice (jump point search); 'ours plan_path': the whole planner call with its "
        "certificate. Agreement: length equal to the .scen optimum (relative 1e-6), the peers' "
        "and plan_path's on the timed scenarios; our search's on one scenario of "
        + ("every 4th bucket" if quick else "every bucket (every length range)")
        + " of each file."
    )
    return "\n".join(lines)
